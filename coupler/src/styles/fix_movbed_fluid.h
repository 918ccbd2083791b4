// fix ID group movbed/fluid keyword value ...: owns one movbed fluid solver (LES/VOF on a
// uniform grid over the LIGGGHTS box, decomposed like LIGGGHTS' processor grid) and advances it
// over every interval of `every` DEM steps with its own CFL-limited sub-steps. Initial water from
// a LIGGGHTS region; HDF5/XDMF field output, restart files, a progress line. With `couple ID`
// the particles of a LIGGGHTS integrator (fix multisphere, multisphere/pgs, nve/sphere) move
// the water and the water moves them (fix_movbed_fluid_coupling.cpp).
// docs/commands/fix_movbed_fluid.md, docs/theory/fluid.md, docs/theory/coupling.md
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fix.h"
#include "movbed/coupler/covered_faces.h"
#include "movbed/coupler/solid_fraction.h"
#include "movbed/coupler/spheres.h"
#include "movbed/fluid/solver.h"

namespace movbed::styles {

// Everything the input script sets, parsed and checked before the solver exists.
struct FluidFixSettings {
  fluid::Params params;
  fluid::Index3 cells{0, 0, 0};
  double dx = 0;        // cubic cells of edge dx instead of `cells`
  bool zrange = false;  // keyword zrange: the grid spans z_lo..z_hi of the box, not all of it
  double z_lo = 0, z_hi = 0;
  std::array<bool, 6> boundary_set{};
  std::string water_region;  // initial water: cells (fractions) inside this region
  // initial flow 'initial_flow log ustar z0 zbed': a rough-wall log law along x above zbed
  double flow_ustar = 0, flow_z0 = 0, flow_zbed = 0;  // m/s, m, m (ustar 0: water at rest)
  int output_every = 0;                               // DEM steps between field files (0: none)
  std::string output_prefix = "fluid";
  int restart_every = 0;  // DEM steps between restart files (0: none)
  std::string restart_prefix = "fluid_restart";
  std::string read_restart;  // continue from this restart file
  int progress_every = 100;  // fluid steps between progress lines (0: none)
  std::string couple;        // ID of the particle integrator fix to couple ("": none)
};

// Parses the keywords after `fix ID group movbed/fluid`; throws std::invalid_argument with a
// message naming the keyword and its allowed values (fix_movbed_fluid_args.cpp).
FluidFixSettings parse_fluid_fix_arguments(int narg, char** arg, int& every);

class FixMovbedFluid : public LAMMPS_NS::Fix {
 public:
  FixMovbedFluid(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixMovbedFluid() override;

  int setmask() override;
  void init() override;
  void setup_pre_force(int vflag) override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int i) override;

  // The per-sphere fluid force and torque travel with the atoms and into restart files
  // (fix_movbed_fluid_coupling.cpp).
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  int pack_restart(int i, double* buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int size_restart(int nlocal) override;
  int maxsize_restart() override;
  void write_restart(FILE* fp) override;
  void restart(char* buf) override;
  int pack_reverse_comm(int n, int first, double* buf) override;
  void unpack_reverse_comm(int n, int* list, double* buf) override;
  double memory_usage() override;

  fluid::Solver& solver() { return *solver_; }
  bool coupled() const { return !settings_.couple.empty(); }

 private:
  void start();  // set-up of the first run: initial fields
  void check_folders();
  void apply_zrange(fluid::Real3& lo, fluid::Real3& hi);
  void add_buoyancy_below_grid();
  [[noreturn]] void fail_memory(const fluid::Grid& grid);
  void create_solver();
  void fill_water_from_region();
  void fill_initial_flow();
  void warn_substeps(int steps, int interval, double dt);
  void advance_interval();
  double choose_interval();  // returns the fluid's next stable step
  void write_output();
  void progress_line(const fluid::StepReport& report);
  double relative_balance() const;
  [[noreturn]] void fail(const std::string& message);

  // coupling (fix_movbed_fluid_coupling.cpp)
  enum class Integrator { none, multisphere, spheres };
  void init_coupling();
  void check_coupling();  // at set-up: ghost cut-off, resolution, interval
  void gather_spheres();
  void map_particles(bool remap);
  void store_forces(double duration, bool remap_term);
  void sum_onto_owners(const std::vector<double>& per_slot, int first);
  void virtual_momentum(std::vector<double>& per_slot);
  void warn_fast_particles();
  fluid::Real3 fluid_force_total() const;
  std::string covering_particle(const std::string& message);
  fluid::Real3 fluid_momentum();

  FluidFixSettings settings_;
  std::unique_ptr<fluid::Solver> solver_;
  fluid::StepReport last_{};
  double water_volume_0_ = 0, water_volume_ = 0;  // m^3, at setup and now
  std::vector<std::pair<std::string, double>> outputs_;
  std::chrono::steady_clock::time_point wall_start_{};
  double wall_in_fluid_ = 0;  // s spent in the fluid since the fix was set up
  std::int64_t steps_timed_ = 0;
  double time_timed_ = 0;                              // fluid time advanced while timed
  std::chrono::steady_clock::time_point run_start_{};  // this run's set-up (the whole loop's ETA)
  long long run_first_step_ = 0;
  // The coupling schedule: the fluid advances at every multiple of every_max_ (keyword every);
  // coupled, each such block is split into as few equal intervals as the fluid's stable step
  // allows (one fluid step per interval). (LIGGGHTS caches a fix's nevery for end_of_step at
  // init, so the fix asks to be called every step, nevery 1, and keeps its own schedule.)
  int every_max_ = 1, interval_steps_ = 1;  // interval_steps_: the current interval
  long long last_advance_step_ = -1;        // DEM step the fluid was last advanced to
  long long next_advance_step_ = -1;        // and will be next
  long long shortened_ = 0;                 // intervals shorter than every_max_
  int block_intervals_ = 1, changes_printed_ = 0;

  Integrator integrator_ = Integrator::none;
  LAMMPS_NS::Fix* particles_ = nullptr;  // the coupled integrator fix
  int particle_groupbit_ = 0;
  coupler::Spheres spheres_;      // the spheres this rank sees (owned and ghost)
  std::vector<int> slot_atom_;    // sphere slot -> LIGGGHTS atom index
  coupler::SolidFraction solid_;  // alpha_s and the covering sphere per cell
  coupler::CoveredFaces covered_;
  std::vector<double> slot_force_, slot_torque_, slot_momentum_, face_values_, owner_scratch_;
  double** fluid_force_ = nullptr;    // per atom: fx fy fz (N), tx ty tz (N m) for the interval,
                                      // virtual-fluid momentum (N s; fix_movbed_fluid_coupling.cpp)
  int comm_first_ = 0;                // first of the 3 columns a reverse communication carries
  int rows_ = 0;                      // rows of fluid_force_ allocated (and zeroed)
  bool forces_from_restart_ = false;  // the pending forces came with a LIGGGHTS restart
  bool warned_fast_ = false;
  std::string thread_warning_;           // the last warning of check_thread_cores (threads)
  bool warned_substeps_ = false;         // warn_substeps() said it once
  double coupling_wall_[3] = {0, 0, 0};  // s: mapping, faces, forces (cost summary)
  std::int64_t intervals_ = 0;
};

}  // namespace movbed::styles
