// fix ID group movbed/fluid keyword value ...: owns one movbed fluid solver (LES/VOF on a
// uniform grid over the LIGGGHTS box, decomposed like LIGGGHTS' processor grid) and advances it
// over every interval of `every` DEM steps with its own CFL-limited sub-steps. Initial water from
// a LIGGGHTS region; HDF5/XDMF field output, restart files, a progress line.
// docs/commands/fix_movbed_fluid.md, docs/theory/fluid.md
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fix.h"
#include "movbed/fluid/solver.h"

namespace movbed::styles {

// Everything the input script sets, parsed and checked before the solver exists.
struct FluidFixSettings {
  fluid::Params params;
  fluid::Index3 cells{0, 0, 0};
  double dx = 0;  // cubic cells of edge dx instead of `cells`
  std::array<bool, 6> boundary_set{};
  std::string water_region;  // initial water: cells (fractions) inside this region
  int output_every = 0;      // DEM steps between field files (0: none)
  std::string output_prefix = "fluid";
  int restart_every = 0;  // DEM steps between restart files (0: none)
  std::string restart_prefix = "fluid_restart";
  std::string read_restart;  // continue from this restart file
  int progress_every = 100;  // fluid steps between progress lines (0: none)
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
  void setup(int vflag) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int i) override;

  fluid::Solver& solver() { return *solver_; }

 private:
  void create_solver();
  void fill_water_from_region();
  void advance_interval();
  void write_output();
  void progress_line(const fluid::StepReport& report);
  double relative_balance() const;
  [[noreturn]] void fail(const std::string& message);

  FluidFixSettings settings_;
  std::unique_ptr<fluid::Solver> solver_;
  fluid::StepReport last_{};
  double water_volume_0_ = 0, water_volume_ = 0;  // m^3, at setup and now
  std::vector<std::pair<std::string, double>> outputs_;
  std::chrono::steady_clock::time_point wall_start_{};
  double wall_in_fluid_ = 0;  // s spent in the fluid since the fix was set up
  std::int64_t steps_timed_ = 0;
  double time_timed_ = 0;  // fluid time advanced while timed
};

}  // namespace movbed::styles
