// fix ID group multisphere/pgs [keyword value ...]: rigid clumps of spheres (stock LIGGGHTS
// fix multisphere: insertion, body table, integration, restart, gravity) with the clump
// contacts computed by movbed: PGS sorted-grid contact detection and an FSC pair table with
// Hertz-Mindlin tangential-history contacts, OpenMP threads inside each MPI rank.
// Use with `pair_style none`. docs/commands/fix_multisphere_pgs.md, docs/theory/clump_contacts.md
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "fix_multisphere.h"
#include "liggghts_access.h"
#include "movbed/clump/candidate_pairs.h"
#include "movbed/clump/contact_history.h"
#include "movbed/clump/pair_table.h"
#include "movbed/clump/rigid_body.h"
#include "movbed/clump/sorted_grid.h"
#include "movbed/clump/sorted_spheres.h"
#include "movbed/clump/spatial_order.h"
#include "movbed/clump/thread_range.h"

namespace LAMMPS_NS {
class FixGravity;
class FixWallGran;
class Integrate;
}  // namespace LAMMPS_NS

namespace movbed::coupler {
class PairedComm;
}  // namespace movbed::coupler

namespace movbed::styles {

class FixMultispherePgs : public LAMMPS_NS::FixMultisphere {
 public:
  enum class LostPolicy { error, remove };
  enum class Integrator { movbed, stock };

  FixMultispherePgs(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixMultispherePgs() override;

  int setmask() override;
  void post_create() override;
  void init() override;
  double extend_cut_ghost() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void pre_neighbor() override;
  void setup(int vflag) override;
  void setup_pre_force(int vflag) override;
  void post_integrate() override;
  void pre_force(int vflag) override;
  void post_force(int vflag) override;  // threaded primitive walls, gravity outside the clumps
                                        // (fix_multisphere_pgs_walls.cpp)
  void pre_final_integrate() override;
  void post_run() override;
  // The clump integrator (fix_multisphere_pgs_integrate.cpp): movbed's, or stock's hooks.
  void initial_integrate(int vflag) override;
  void final_integrate() override;
  void calc_force(bool setupflag) override;
  double compute_vector(int i) override;
  int modify_param(int narg, char** arg) override;
  double memory_usage() override;

  // Per-atom contact history travels with the atoms (fix_multisphere_pgs_comm.cpp).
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

  clump::HistoryMode history_mode() const { return history_mode_; }

 private:
  void parse_arguments(int narg, char** arg);
  void check_setup();
  void read_materials();
  double max_sphere_radius();
  void correct_templates();  // fix_multisphere_pgs_templates.cpp
  clump::SphereData atom_data() const;
  int rebuild_contacts();  // returns the ghosts within reach of a pair
  // The spheres within reach of a pair at a rebuild (reachable_spheres): all atoms (atom ==
  // nullptr), or the owned ones and the ghosts within reach, copied (atom: their atom indices).
  struct ReachableSpheres {
    int n, n_owned;
    const double* x;
    const double* radius;
    const int* body;
    const LAMMPS_NS::tagint* tag;
    const int* atom;
  };
  ReachableSpheres reachable_spheres(const clump::SphereData& s);
  const int* previous_spheres(const ReachableSpheres& r);
  void sort_pairs(std::vector<int>& pairs, int n, bool by_both_ends);
  void index_bodies();
  void check_contacts(const clump::ContactStats& stats);
  void check_overlap(const clump::ContactStats& stats);
  void check_time_step();
  void check_thread_cores();
  void check_commands_needing_pair();
  bool may_clear_forces() const;
  void take_force_clearing(bool take);
  bool may_check_skin() const;
  void take_skin_check(bool take);
  bool skin_check_fires();
  bool may_thread_wall(LAMMPS_NS::Fix& fix) const;
  bool may_take_gravity(LAMMPS_NS::Fix& fix) const;
  void take_walls(bool take);
  void build_wall_lists();
  int find_wall_neighbours(const std::vector<char>& which);
  void check_wall_lists();
  void wall_contacts(std::size_t first, std::size_t last);
  void choose_wall_kernels(std::size_t first, std::size_t last);
  bool wall_kernel_agrees(std::size_t wall);
  void reset_body_forces();
  void store_history();
  void sort_clumps();
  void import_stock_history();
  void check_lost_bodies(int nbody_all_before, const std::vector<int>& tags,
                         const std::vector<double>& xcm, const std::vector<double>& speed);
  int lost_in_window(int lost);
  clump::StepConstants step_constants() const;
  // The stock body table's containers, found by name once per run (find_body_columns, in
  // init): CustomValueTracker finds a name by comparing it with every property's, and the
  // hooks of each step read 25 of them. The containers live as long as the table; their rows
  // move when it grows, so the rows are read at each use.
  struct BodyColumns {
    using V3 = LAMMPS_NS::VectorContainer<double, 3>;
    V3 *xcm = nullptr, *vcm = nullptr, *angmom = nullptr, *omega = nullptr, *ex = nullptr,
       *ey = nullptr, *ez = nullptr, *fcm = nullptr, *torque = nullptr, *inertia = nullptr,
       *v_integrate = nullptr, *dragforce = nullptr, *hdtorque = nullptr;
    LAMMPS_NS::VectorContainer<double, 4>* quat = nullptr;
    LAMMPS_NS::ScalarContainer<double>*masstotal = nullptr, *density = nullptr;
    LAMMPS_NS::VectorContainer<bool, 3>*fflag = nullptr, *tflag = nullptr;
    LAMMPS_NS::ScalarContainer<int>* start_step = nullptr;
  };
  BodyColumns columns_;
  void find_body_columns();
  clump::BodySet stock_bodies();
  void index_placement();
  clump::Members placement();
  bool end_state_read() const;
  // The clump exchanges between ranks of every step (fix_multisphere_pgs_comm.cpp).
  void plan_clump_exchanges();
  void check_plan();
  void reverse_sphere_motion();
  void forward_sphere_forces();
  // LIGGGHTS' ghost update of every step restricted to the ghosts this fix reads (keyword
  // ghost_update; fix_multisphere_pgs_comm.cpp).
  std::string ghost_update_blocker() const;
  void take_ghost_update(bool take);
  int plan_ghost_update();
  void count_ghosts(int reachable, int kept);
  void print_ghost_update();
  // Sleeping clumps (keyword sleep; fix_multisphere_pgs_sleep.cpp).
  void index_rest();
  void wake_bodies(const clump::BodySet& bodies);
  void put_to_sleep(const clump::BodySet& bodies);
  void mark_placed_at_rest();
  void index_sphere_bodies();
  const unsigned char* sphere_rest();
  double gravity_magnitude() const;

  clump::HistoryMode history_mode_ = clump::HistoryMode::reset;
  LostPolicy lost_policy_ = LostPolicy::error;
  Integrator integrator_ = Integrator::movbed;  // keyword integrator movbed|stock
  bool exact_mass_properties_ = true;           // keyword mass_properties exact|template
  int threads_ = 1;
  int max_contacts_ = 64;           // per sphere, sizes the exchange and restart buffers
  double max_overlap_limit_ = 0.5;  // keyword max_overlap: larger overlaps stop the run
  double lost_limit_ = 0.1;         // keyword lost_limit: lost delete stops above this fraction
  bool sleep_ = false;              // keyword sleep yes|no
  double sleep_speed_ = 0.005;      // m/s, keyword sleep_speed
  double sleep_time_ = 0.05;        // s, keyword sleep_time
  double wake_force_ = 0.2;         // keyword wake_force: net force / weight that wakes a clump
  int sort_every_ = 1000;           // keyword sort: steps between clump sorts (0: none)
  long next_sort_ = 0;              // the first step at which the next sort is due
  bool warned_sort_ = false;        // about LIGGGHTS' own atom sort
  bool stream_ = false;             // a fix insert/stream exists (found at each init)
  bool search_moved_ = true;        // keyword search moved|full (clump::CandidatePairs; the
                                    // default: moved, full with history liggghts)

  std::vector<double> youngs_, poisson_;  // per atom type (index type - 1)
  double rayleigh_time_ = 0;              // s, smallest of the spheres and templates (0: none)
  double r_min_ = 0;                      // m, smallest sphere radius (spheres and templates)
  double warned_dt_ = -1;                 // the time step last warned about
  std::string thread_warning_;            // the last warning of check_thread_cores (threads)
  bool from_restart_ = false;             // bodies read from a restart file, not yet run
  std::vector<std::pair<long, int>> recent_losses_;  // (step, clumps lost) within the window
  // pre_neighbor: each local clump's tag, centre and speed before stock's pass (for the message
  // on clumps lost in it; reused)
  std::vector<int> before_tags_;
  std::vector<double> before_xcm_, before_speed_;

  clump::CoefficientTable coefficients_;
  clump::SortedGrid grid_;
  clump::CandidatePairs candidate_pairs_;
  // the atoms of the last full candidate search (tags and body tags in order), and each atom's
  // index among them at a later rebuild (previous_spheres; tag_slot_: scratch by tag)
  std::vector<LAMMPS_NS::tagint> searched_tags_;
  std::vector<int> searched_bodies_, previous_, tag_slot_;
  clump::SortedSpheres sorted_;  // spheres in locality (Morton) order, gathered every step
  clump::PairTable pairs_;
  clump::ContactHistory history_;
  std::vector<int> candidates_, pair_scratch_, rank_;
  std::vector<int> pair_key_, pair_start_, pair_order_;  // sort_pairs: scratch
  // the spheres within reach at the last rebuild, when some ghosts are not: their atoms, the
  // copies the search reads, and the atoms of the sorted spheres
  std::vector<int> reach_atom_, reach_body_, sorted_atoms_;
  std::vector<double> reach_x_, reach_radius_;
  std::vector<LAMMPS_NS::tagint> reach_tag_;
  std::vector<int> body_start_, body_members_;  // local body -> its owned/first-ghost spheres
  bool table_valid_ = false;                    // the pair table matches the current atom indices
  // During a run, LIGGGHTS' per-step passes over the atoms that this fix does instead, threaded
  // (taken in setup, given back in post_run): the integrator whose clearing of the atoms'
  // forces and torques is done in the contact pass (may_clear_forces), or nullptr; and whether
  // the neighbour skin check is done here (may_check_skin), with the user's neigh_modify every
  // (Neighbor's is set out of reach meanwhile).
  LAMMPS_NS::Integrate* clears_forces_of_ = nullptr;
  bool checks_skin_ = false;
  int user_neigh_every_ = 1;
  // ... and the primitive walls' contacts (may_thread_wall), in their post_force order, with
  // what their post_force sets (liggghts_access.h), and Modify's post_force list as it was.
  std::vector<LAMMPS_NS::FixWallGran*> walls_;
  std::vector<WallGranView> wall_views_;
  std::vector<std::pair<const int*, int>> wall_lists_;  // each wall's neighbour list, this step
  // per thread: seconds per wall entry (smoothed; 0: not yet timed), and this step's share of
  // the entries (targets: the entries before each thread's range), seconds and entries
  std::vector<double> wall_rate_, wall_seconds_;
  std::vector<long> wall_target_, wall_entries_;
  std::vector<int> wall_bounds_;
  static constexpr int kWallBlock = 256;  // entries
  clump::StealingRanges wall_share_;
  std::vector<int> user_post_force_;
  std::string walls_reported_;  // the walls and gravity named in the log line, last time
  std::vector<std::vector<int>> wall_found_;  // find_wall_neighbours: per wall and thread
  // per wall, whether its pre_neighbor marked its list for a rebuild at this reneighbouring
  // (until post_force checked the lists the walls built: check_wall_lists); checked: true once
  // a checked list held an atom (from then on this fix builds them)
  std::vector<char> wall_marked_;
  bool wall_lists_checked_ = false;
  // per taken wall, what computes its contacts: kWallKernel (clump::hertz_mindlin_wall_force,
  // once it gave the wall's own model's bits on probe contacts: wall_kernel_agrees), kWallModel
  // (the wall's IGranularWall::compute_force), or kWallUnchecked (the model, until a probe)
  enum : signed char { kWallUnchecked = 0, kWallKernel = 1, kWallModel = -1 };
  std::vector<signed char> wall_kernel_;
  std::vector<std::vector<clump::ContactCoefficients>> wall_coefficients_;  // [wall][atom type]
  std::string wall_kernels_reported_;  // the walls named in the kernel log line, last time
  // ... and fix gravity where it is in that run of post_force fixes (may_take_gravity): its
  // pass over the atoms of its group that are in no clump (free_atoms, in index order, as of
  // the last reneighbouring), before the walls from walls_[before_wall] on.
  struct TakenGravity {
    LAMMPS_NS::FixGravity* fix = nullptr;
    std::size_t before_wall = 0;
    std::vector<int> free_atoms;
  };
  std::vector<TakenGravity> gravities_;
  void index_free_atoms();
  void free_atom_gravity(const TakenGravity& gravity);
  std::vector<int> place_start_, place_atom_, place_scratch_;  // body -> all sphere images
  std::vector<int> place_image_;  // per atom: periodic image box counts (3)
  int place_nall_ = -1;           // atoms (owned + ghost) when the placement was indexed
  std::vector<std::string> corrected_templates_;
  clump::MortonOrder clump_morton_;  // keyword sort: scratch
  clump::ClumpOrder clump_order_;

  // Sleeping clumps: per local body its clump::Rest state, the steps in a row it has been calm
  // and its tag (the arrays follow the bodies by tag when the body table changes: migration,
  // insertion, deletion); per sorted sphere its owned local body (-1: a ghost, or a body on
  // another rank) and whether it is held at rest (what the pair table reads).
  std::vector<unsigned char> rest_;
  std::vector<int> calm_steps_, rest_tag_;
  std::vector<int> sphere_body_;
  std::vector<unsigned char> sphere_rest_;
  bool sphere_rest_stale_ = true;
  long sphere_rest_version_ = 0;  // counts the changes of sphere_rest_ (PairTable)

  // Per ghost swap of Comm (liggghts_access.h, GhostSwaps): the atoms whose values stock's
  // reverse x/v/omega and forward f/torque exchanges (fix_multisphere_comm.cpp) use, as
  // pairs of lists: the atoms this rank packs and, in the same order, those the values it
  // receives go to. Stock sends every ghost; only about 1 in 30 carries a value that is kept.
  // Built on every reneighbouring step (plan_clump_exchanges), when the ghosts change.
  std::vector<std::vector<int>> motion_pack_, motion_unpack_;  // reverse: images -> owners
  std::vector<std::vector<int>> force_pack_, force_unpack_;    // forward: owners -> images
  int plan_nall_ = -1;                             // atoms (owned + ghost) when the plan was made
  std::vector<double> send_buf_[2], recv_buf_[2];  // per swap of a pair in flight
  // Keyword ghost_update needed|all; during a run where the restriction is allowed, the Comm
  // that restricts (else nullptr); the log line last printed; summed over this run's rebuilds,
  // the ghosts, those within reach of a pair, those kept current, and the rebuilds (the line
  // at the end of the run).
  bool ghost_update_needed_ = true;
  movbed::coupler::PairedComm* restricts_ghosts_ = nullptr;
  std::string ghost_update_reported_;
  std::vector<unsigned char> ghost_wanted_;
  double ghost_counts_[4] = {};

  // Wall-clock seconds per stage of the step on this rank, since the run's set-up; printed
  // (largest and mean over ranks) at the end of each run. A stage that waits for other ranks
  // (body exchange) includes the wait.
  enum Stage {
    kIntegrate,
    kPlace,
    kBodyExchange,
    kRebuild,
    kGather,
    kContacts,
    kClumpSums,
    kSort,
    kSkinCheck,
    kWalls,
    kStages
  };
  double stage_seconds_[kStages] = {};
  class StageTimer {  // adds the seconds of its own scope to one stage
   public:
    StageTimer(double& slot);
    ~StageTimer();
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;

   private:
    double& slot_;
    double start_;
  };
  void print_stage_times();
  void print_rebuilds();
  void print_sleep_summary();

  // Totals for thermo output (f_ID[1..8]).
  double bodies_removed_ = 0;
  long woken_ = 0, slept_ = 0;  // clumps woken and put to sleep on this rank (the run so far)
  long rebuilds_ = 0;
  long rebuilds_reported_ = 0, full_reported_ = 0;  // at the last run's end
  clump::ContactStats last_stats_;
};

}  // namespace movbed::styles
