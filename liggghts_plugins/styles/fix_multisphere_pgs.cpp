// fix multisphere/pgs: set-up, per-step contacts and the per-clump force sum (see the header).
// Step order (LIGGGHTS Verlet): initial_integrate (move bodies and place their spheres:
// fix_multisphere_pgs_integrate.cpp) -> post_integrate (the skin check) -> [rebuild steps:
// pre_exchange (store history) -> exchange/borders -> pre_neighbor (stock body comm; lost-body
// check)] -> pre_force (clear body forces; rebuild the PGS grid and pair table on rebuild
// steps, Hertz-Mindlin over the table, FSC gather onto spheres) -> post_force (walls, gravity;
// the primitive walls' contacts on this fix's threads: fix_multisphere_pgs_walls.cpp) ->
// pre_final_integrate (forward sphere forces to ghosts) -> final_integrate (per-clump sum and
// the second half step).
#include "fix_multisphere_pgs.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix_gravity.h"
#include "fix_property_global.h"
#include "fix_template_sphere.h"
#include "force.h"
#include "integrate.h"
#include "keyword_reader.h"
#include "liggghts_access.h"
#include "modify.h"
#include "movbed/clump/counting_sort.h"
#include "movbed/clump/thread_range.h"
#include "movbed/coupler/paired_comm.h"
#include "multisphere.h"
#include "neighbor.h"
#include "output.h"
#include "properties.h"
#include "thread_cores.h"
#include "update.h"

namespace movbed::styles {
// Stock's constructor gets the ID, group and style only: it would read its own keywords
// (allow_group_and_set, allow_heatsource) where they lead the line, and LIGGGHTS 3.8.0 there
// rejects 'allow_heatsource no' (an inverted compare). parse_arguments reads them wherever they
// stand, with the same keyword reader as the others.
FixMultispherePgs::FixMultispherePgs(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixMultisphere(instance, std::min(narg, 3), arg) {
  // Checked here, not in init(): LIGGGHTS' own mass check would otherwise fail first.
  if (!atom->sphere_flag)
    error->all(FLERR, "fix multisphere/pgs needs 'atom_style sphere' (radius, rmass, omega)");
  parse_arguments(narg, arg);
  // Continue from restart files of stock fix multisphere (same ID): same body and atom data.
  delete[] accepts_restart_data_from_style;
  accepts_restart_data_from_style = new char[sizeof("multisphere")];
  std::strcpy(accepts_restart_data_from_style, "multisphere");
  check_commands_needing_pair();  // those defined before this fix (init catches the rest)
  vector_flag = 1;
  size_vector = 8;
  global_freq = 1;
  extvector = 0;
  history_.resize(atom->nmax);
}

FixMultispherePgs::~FixMultispherePgs() = default;

void FixMultispherePgs::parse_arguments(int narg, char** arg) {
  KeywordReader r(narg, arg, 3);
  int search = -1;  // keyword search: moved 1, full 0, not given -1
  threads_ = 0;     // not given
  try {
    while (!r.done()) {
      const std::string key = r.word();
      if (key == "history")
        history_mode_ = r.choice<clump::HistoryMode>(
            key,
            {{"reset", clump::HistoryMode::reset}, {"liggghts", clump::HistoryMode::liggghts}});
      else if (key == "lost")
        lost_policy_ = r.choice<LostPolicy>(
            key, {{"error", LostPolicy::error}, {"delete", LostPolicy::remove}});
      else if (key == "lost_limit")
        lost_limit_ = r.number_in(key, 0.0, 1.0, true);
      else if (key == "max_overlap")
        max_overlap_limit_ = r.number_in(key, 0.0, 1.0, true);
      else if (key == "mass_properties")
        exact_mass_properties_ = r.choice<bool>(key, {{"exact", true}, {"template", false}});
      else if (key == "threads")
        threads_ = r.integer(key, 1, kMaxThreads);
      else if (key == "integrator")
        integrator_ = r.choice<Integrator>(
            key, {{"movbed", Integrator::movbed}, {"stock", Integrator::stock}});
      else if (key == "sleep")
        sleep_ = r.yes_no(key);
      else if (key == "sleep_speed")
        sleep_speed_ = r.number_above(key, 0.0, true);
      else if (key == "sleep_time")
        sleep_time_ = r.number_above(key, 0.0, true);
      else if (key == "wake_force")
        wake_force_ = r.number_in(key, 0.0, 1.0, true);
      else if (key == "sort")
        sort_every_ = r.integer(key, 0, 1000000000);
      else if (key == "search")
        search = r.choice<int>(key, {{"moved", 1}, {"full", 0}});
      else if (key == "ghost_update")
        ghost_update_needed_ = r.choice<bool>(key, {{"needed", true}, {"all", false}});
      else if (key == "allow_group_and_set")
        allow_group_and_set_ = r.yes_no(key);
      else if (key == "allow_heatsource")
        allow_heatsource_ = r.yes_no(key);
      else
        throw std::invalid_argument("unknown keyword '" + key +
                                    "' (allowed: history, lost, lost_limit, max_overlap, "
                                    "mass_properties, threads, integrator, sleep, "
                                    "sleep_speed, sleep_time, wake_force, sort, search, "
                                    "ghost_update, allow_group_and_set, allow_heatsource)");
    }
    if (threads_ == 0) threads_ = default_threads();
  } catch (const std::invalid_argument& e) {
    error->all(FLERR, (std::string("Illegal fix multisphere/pgs command: ") + e.what()).c_str());
  }
  // history liggghts is the mode that gives stock's numbers: its pairs come from a full search
  // in the search's order, as stock's neighbour lists give them (NOTE at rebuild_contacts)
  search_moved_ = search < 0 ? history_mode_ != clump::HistoryMode::liggghts : search == 1;
}

// fix_modify ID freeze yes|no: hold every clump present now at rest (its force and torque
// still computed and summed, its velocity, angular momentum and pose left unchanged: stock's
// per-body fflag/tflag off, with the motion zeroed) or release them all again. A fixed bed for
// flow-resistance runs (cases/channel FIXED=1); clumps inserted later move. Stock
// `fflag`/`tflag` keywords pass through to fix multisphere.
int FixMultispherePgs::modify_param(int narg, char** arg) {
  if (narg < 1 || std::strcmp(arg[0], "freeze") != 0)
    return FixMultisphere::modify_param(narg, arg);
  bool freeze = false;
  try {
    if (narg < 2) throw std::invalid_argument("keyword 'freeze' needs a value (allowed: yes, no)");
    KeywordReader r(2, arg, 1);
    freeze = r.yes_no("freeze");
  } catch (const std::invalid_argument& e) {
    error->all(
        FLERR,
        (std::string("Illegal fix_modify command for fix multisphere/pgs: ") + e.what()).c_str());
  }
  bool flags[3] = {!freeze, !freeze, !freeze};
  double zero[3] = {0.0, 0.0, 0.0};
  for (int b = 0; b < multisphere_.n_body(); ++b) {
    multisphere_.set_fflag(b, flags);
    multisphere_.set_tflag(b, flags);
    if (freeze) {
      multisphere_.set_v_body(b, zero);
      multisphere_.set_angmom_body(b, zero);
      multisphere_.set_omega_body(b, zero);
    }
  }
  int mine = multisphere_.n_body(), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_SUM, world);
  if (comm->me == 0) {
    const char* what = freeze ? "frozen (held at rest)" : "released";
    if (screen) fprintf(screen, "fix multisphere/pgs: %d clumps %s\n", all, what);
    if (logfile) fprintf(logfile, "fix multisphere/pgs: %d clumps %s\n", all, what);
  }
  return 2;
}

int FixMultispherePgs::setmask() {
  return FixMultisphere::setmask() | LAMMPS_NS::FixConst::POST_INTEGRATE |
         LAMMPS_NS::FixConst::PRE_EXCHANGE | LAMMPS_NS::FixConst::PRE_NEIGHBOR |
         LAMMPS_NS::FixConst::PRE_FORCE | LAMMPS_NS::FixConst::POST_FORCE;
}

// Called at the end of a run's set-up (Verlet has cleared the forces of the set-up itself and
// built the neighbour lists): from the first step on, the force clearing and the skin check are
// done here where allowed. post_run gives them back, so that between runs (run_style,
// neigh_modify, minimize) LIGGGHTS' own are in place.
void FixMultispherePgs::setup(int vflag) {
  FixMultisphere::setup(vflag);
  take_force_clearing(may_clear_forces());
  take_skin_check(may_check_skin());
  take_walls(true);
}

// Before the set-up's rebuild (stock's setup_pre_force runs pre_force), so that it plans the
// ghost update of the first step already.
void FixMultispherePgs::setup_pre_force(int vflag) {
  take_ghost_update(true);
  FixMultisphere::setup_pre_force(vflag);
}

void FixMultispherePgs::init() {
  FixMultisphere::init();
  find_body_columns();
  stream_ = modify->n_fixes_style("insert/stream") > 0;
  if (integrator_ == Integrator::movbed && atom->quaternion)
    error->all(FLERR,
               "fix multisphere/pgs: 'integrator movbed' does not set per-atom quaternions (an "
               "atom style with them): use 'integrator stock'");
  check_setup();
  if (sleep_ && integrator_ == Integrator::stock)
    error->all(FLERR, "fix multisphere/pgs: keyword 'sleep yes' needs 'integrator movbed'");
  if (sleep_ && !(gravity_magnitude() > 0.0))
    error->all(FLERR,
               "fix multisphere/pgs: keyword 'sleep yes' needs fix gravity (its thresholds "
               "wake_force and sleep's force limit are fractions of a clump's weight)");
  check_commands_needing_pair();  // also those defined after this fix
  read_materials();
  if (exact_mass_properties_) correct_templates();
  check_time_step();
  check_thread_cores();
  if (sort_every_ > 0 && atom->sortfreq > 0 && comm->me == 0 && !warned_sort_)
    error->warning(FLERR,
                   "fix multisphere/pgs: LIGGGHTS' atom sort (atom_modify sort, by default every "
                   "1000 steps) reorders the spheres by bins and undoes the clump order of keyword "
                   "sort: use 'atom_modify sort 0 0'");
  warned_sort_ = true;
}

// More threads than the cores a rank or a node's ranks may run on: warned once per state
// (thread_cores.h).
void FixMultispherePgs::check_thread_cores() {
  const std::string msg = styles::check_thread_cores("fix multisphere/pgs", threads_, world);
  if (!msg.empty() && msg != thread_warning_ && comm->me == 0) error->warning(FLERR, msg.c_str());
  thread_warning_ = msg;
}

// Whether this fix may clear the atoms' forces and torques in its contact pass instead of
// LIGGGHTS' Verlet (force_clear: a memset of every atom's f and torque before pre_force): each
// thread then clears the atoms it adds to, so that with threads these lines are written by the
// core that uses them, not by the master thread's memset before every step.
// Only where nothing else could be lost or left: run_style verlet, all atoms in the force
// computation (neigh_modify include off), no other per-atom force arrays (erforce, de, drho),
// no package omp (it clears them itself), and before this fix's pre_force only fixes that write
// no atom force there (walls and meshes: their pre_force builds neighbour lists). Otherwise
// Verlet clears them as before.
// NOTE: hand runs, bench bed, 2000 steps, 2026-12-23/24, alternating with the code before (which
// left both passes to LIGGGHTS): 2 threads 3.09-3.20 s -> 2.78-2.83 s while the cores were far
// apart (the placement slower on 2 threads than on 1), 2.16-2.18 -> 2.00-2.03 s in a closer
// state of the host; 1 thread 3.11-3.12 s both; 2 ranks 1.91-2.01 s both; the same kinetic
// energy, 14 rebuilds and 0 dangerous builds. Without any skin check or rebuild (neigh_modify
// every 100000 check no, an experiment) 2 threads had taken 1.80-2.10 s against 2.73-2.77 s on
// one, the placement and gather 0.18-0.26 and 0.08-0.11 s against 0.42 and 0.27 s with
// LIGGGHTS' check: what pointed at the master's pass over every x.
bool FixMultispherePgs::may_clear_forces() const {
  if (!update->integrate || std::strcmp(update->integrate_style, "verlet") != 0) return false;
  if (neighbor->includegroup != 0 || !atom->torque_flag || atom->erforce_flag || atom->e_flag ||
      atom->rho_flag)
    return false;
  if (external_force_clear(*update->integrate) && clears_forces_of_ != update->integrate)
    return false;
  for (int k = 0; k < modify->nfix && modify->fix[k] != this; ++k) {
    if (!(modify->fmask[k] & LAMMPS_NS::FixConst::PRE_FORCE)) continue;
    const char* name = modify->fix[k]->style;
    const bool harmless = std::strncmp(name, "wall/gran", 9) == 0 ||
                          std::strncmp(name, "mesh/surface", 12) == 0 ||
                          std::strncmp(name, "neighlist/mesh", 14) == 0 ||
                          std::strncmp(name, "contacthistory/mesh", 19) == 0;
    if (!harmless) return false;
  }
  return true;
}

// Whether this fix may do LIGGGHTS' neighbour skin check (Verlet: Neighbor::decide, then
// check_distance, a serial pass over every owned atom at every step, whose reads pull the
// positions that the threads just wrote over to the master thread's core) in its own
// post_integrate, threaded: the same test on the same positions at the same steps (the user's
// neigh_modify delay and every, check yes), the same global decision and count of dangerous
// builds. Only for runs with run_style verlet and the plain check: no box change (fix deform:
// a shrinking trigger), no radius change, neigh_modify include off, and no fix after this one
// in post_integrate (that could still move atoms before Verlet's check).
bool FixMultispherePgs::may_check_skin() const {
  if (update->whichflag != 1 || std::strcmp(update->integrate_style, "verlet") != 0) return false;
  if (neighbor->dist_check != 1 || neighbor->build_once || neighbor->includegroup != 0 ||
      neighbor->every < 1 || atom->radvary_flag || skin_check_view(*neighbor).box_check)
    return false;
  bool after = false;
  for (int k = 0; k < modify->nfix; ++k) {
    if (after && (modify->fmask[k] & LAMMPS_NS::FixConst::POST_INTEGRATE)) return false;
    after = after || modify->fix[k] == this;
  }
  return true;
}

// Neighbor::decide checks the distances when ago (steps since the build, counted in decide)
// reaches delay and is a multiple of every. With every out of reach it never does, and a
// rebuild happens only when a fix asks for one at the step (next_reneighbor: this fix, as
// stock's fix multisphere already does to drop lost atoms, and the insertion fixes).
void FixMultispherePgs::take_skin_check(bool take) {
  if (checks_skin_) neighbor->every = user_neigh_every_;
  checks_skin_ = false;
  if (!take) return;
  user_neigh_every_ = neighbor->every;
  neighbor->every = std::numeric_limits<int>::max();
  checks_skin_ = true;
}

// LIGGGHTS' check at this step, done here: true if Neighbor::decide would rebuild because an
// owned atom moved more than half the skin. Not evaluated where decide returns before its check
// (a restart is written, or a fix asked for a rebuild at this step), as in decide.
bool FixMultispherePgs::skin_check_fires() {
  const long long step = update->ntimestep;
  if (output->restart_requested(step)) return false;
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k]->force_reneighbor && modify->fix[k]->next_reneighbor == step) return false;
  const int ago = neighbor->ago + 1;  // as decide() will count it
  if (ago < neighbor->delay || ago % user_neigh_every_ != 0) return false;
  const SkinCheckView view = skin_check_view(*neighbor);
  const int nlocal = atom->nlocal;  // none: no positions (x and xhold may be unallocated)
  const double* x = nlocal > 0 ? atom->x[0] : nullptr;
  const double* hold = nlocal > 0 ? view.xhold[0] : nullptr;
  const double trigger_sq = view.trigger_sq;
  int flag = 0;
  // the same arithmetic as check_distance (no fused multiply-add in this build)
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : flag)
  for (int i = 0; i < nlocal; ++i) {
    const double dx = x[3 * i] - hold[3 * i], dy = x[3 * i + 1] - hold[3 * i + 1],
                 dz = x[3 * i + 2] - hold[3 * i + 2];
    if (dx * dx + dy * dy + dz * dz > trigger_sq) flag = 1;
  }
  int any = 0;
  MPI_Allreduce(&flag, &any, 1, MPI_INT, MPI_MAX, world);
  if (any && ago == std::max(user_neigh_every_, neighbor->delay)) ++neighbor->ndanger;
  return any != 0;
}

void FixMultispherePgs::post_integrate() {
  if (!checks_skin_) return;
  StageTimer stage(stage_seconds_[kSkinCheck]);
  if (skin_check_fires()) next_reneighbor = update->ntimestep;
}

void FixMultispherePgs::take_force_clearing(bool take) {
  LAMMPS_NS::Integrate* now = update ? update->integrate : nullptr;
  if (clears_forces_of_ && clears_forces_of_ == now) external_force_clear(*now) = 0;
  clears_forces_of_ = nullptr;
  if (take && now) {
    external_force_clear(*now) = 1;
    clears_forces_of_ = now;
  }
}

// Stock commands that read pair gran, which this fix replaces (pair_style none): stop with
// what to use instead (docs/commands/fix_multisphere_pgs.md, "Stock commands").
void FixMultispherePgs::check_commands_needing_pair() {
  if (modify->find_fix_style("check/timestep/gran", 0) != nullptr)
    error->all(FLERR,
               "fix check/timestep/gran needs pair gran, which fix multisphere/pgs replaces "
               "(pair_style none): use 'fix ID all check/timestep/pgs nevery fraction_r "
               "fraction_h [warn yes|no] [error yes|no] [vmax v]' instead, the same check with "
               "the same arguments, warnings and outputs f_ID[1..3]");
  for (int k = 0; k < modify->ncompute; ++k) {
    const char* name = modify->compute[k]->style;
    if (std::strcmp(name, "contact/atom") == 0)
      error->all(FLERR,
                 "compute contact/atom needs pair gran, which fix multisphere/pgs replaces "
                 "(pair_style none): the number of touching sphere pairs is f_ID[3] of fix "
                 "multisphere/pgs; for contacts per sphere run stock fix multisphere with pair "
                 "gran (same trajectories with 'history liggghts mass_properties template')");
  }
}

// The time step against the Rayleigh time of the smallest sphere (present or in a template
// still to be inserted), as fix check/timestep/gran computes it: warn above 20 % (LIGGGHTS'
// advice), stop above 100 % (contacts cannot be resolved; the run would blow up).
void FixMultispherePgs::check_time_step() {
  struct Smallest {
    double t = 1e300, r = 0, rho = 0, type = 0;
  } mine;
  double r_min = 1e300;
  auto consider = [&](double r, double rho, int type) {
    if (!(r > 0.0) || !(rho > 0.0) || type < 1 || type > atom->ntypes) return;
    r_min = std::min(r_min, r);
    const double t = clump::rayleigh_time(r, rho, youngs_[type - 1], poisson_[type - 1]);
    if (t < mine.t) mine = {t, r, rho, static_cast<double>(type)};
  };
  for (int i = 0; i < atom->nlocal; ++i)
    consider(atom->radius[i], atom->density ? atom->density[i] : 0.0, atom->type[i]);
  for (int k = 0; k < modify->nfix; ++k) {
    if (std::strncmp(modify->fix[k]->style, "particletemplate/", 17) != 0) continue;
    auto* tpl = static_cast<LAMMPS_NS::FixTemplateSphere*>(modify->fix[k]);
    const double rho = tpl->volexpect() > 0 ? tpl->massexpect() / tpl->volexpect() : 0.0;
    for (int type = tpl->mintype(); type <= tpl->maxtype(); ++type)
      consider(tpl->min_rad(), rho, type);
  }
  struct {
    double t;
    int rank;
  } in{mine.t, comm->me}, out{};
  MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  MPI_Allreduce(&r_min, &r_min_, 1, MPI_DOUBLE, MPI_MIN, world);
  double where[3] = {mine.r, mine.rho, mine.type};
  MPI_Bcast(where, 3, MPI_DOUBLE, out.rank, world);
  if (!(out.t < 1e300)) {  // no spheres and no templates yet
    rayleigh_time_ = r_min_ = 0.0;
    return;
  }
  rayleigh_time_ = out.t;
  const double dt = update->dt, fraction = dt / rayleigh_time_;
  char msg[640];
  std::snprintf(msg, sizeof msg,
                "fix multisphere/pgs: the time step %g s is %.0f %% of the Rayleigh time %g s "
                "of the smallest sphere (radius %g m, density %g kg/m^3, atom type %d)",
                dt, 100.0 * fraction, rayleigh_time_, where[0], where[1],
                static_cast<int>(where[2]));
  if (fraction > 1.0) {
    char advice[200];
    std::snprintf(advice, sizeof advice,
                  ": contacts cannot be resolved and the run would blow up; use a time step of at "
                  "most %g s (20 %% of the Rayleigh time), or softer particles (youngsModulus)",
                  0.2 * rayleigh_time_);
    error->all(FLERR, (std::string(msg) + advice).c_str());
  }
  if (fraction > 0.2 && dt != warned_dt_ && comm->me == 0)
    error->warning(FLERR, (std::string(msg) +
                           "; LIGGGHTS advises at most 20 % (fix check/timestep/pgs also checks "
                           "the Hertz time at the particle speeds)")
                              .c_str());
  if (fraction > 0.2) warned_dt_ = dt;
}

// Input checks beyond stock fix multisphere's own (newton off, atom map, rmass/omega).
void FixMultispherePgs::check_setup() {
  if (force->pair != nullptr)
    error->all(FLERR, (std::string("fix multisphere/pgs computes the clump contacts itself: use "
                                   "'pair_style none' (found pair_style ") +
                       force->pair_style + ")")
                          .c_str());
  if (modify->find_fix_style("heat/gran", 0) != nullptr)
    error->all(FLERR, "fix multisphere/pgs does not support fix heat/gran");
  if (std::strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "fix multisphere/pgs needs 'units si'");
  if (!comm->ghost_velocity)
    error->all(FLERR, "fix multisphere/pgs needs 'communicate single vel yes'");
  if (modify->n_fixes_style("multisphere") != 1)
    error->all(FLERR, "fix multisphere/pgs: use exactly one fix multisphere or multisphere/pgs");
}

// Per type pair: Y*, G*, beta(e), mu from the property/global fixes that pair gran reads.
void FixMultispherePgs::read_materials() {
  const int ntypes = atom->ntypes;
  auto property = [&](const char* name, const char* kind, int n1, int n2) {
    auto* fix = static_cast<LAMMPS_NS::FixPropertyGlobal*>(
        modify->find_fix_property(name, "property/global", kind, n1, n2, style, false));
    if (fix == nullptr)
      error->all(FLERR, (std::string("fix multisphere/pgs needs 'fix ID all property/global ") +
                         name + " " + kind + "' with " + std::to_string(n1 * (n2 ? n2 : 1)) +
                         " values (" + std::to_string(ntypes) + " atom types)")
                            .c_str());
    return fix;
  };
  auto* Y = property("youngsModulus", "peratomtype", ntypes, 0);
  auto* nu = property("poissonsRatio", "peratomtype", ntypes, 0);
  auto* e = property("coefficientRestitution", "peratomtypepair", ntypes, ntypes);
  auto* mu = property("coefficientFriction", "peratomtypepair", ntypes, ntypes);
  auto range_error = [&](const std::string& what) {
    error->all(FLERR, ("fix multisphere/pgs: " + what).c_str());
  };
  coefficients_ = clump::CoefficientTable(ntypes);
  youngs_.assign(ntypes, 0.0);
  poisson_.assign(ntypes, 0.0);
  for (int i = 1; i <= ntypes; ++i) {
    const double Yi = Y->compute_vector(i - 1), nui = nu->compute_vector(i - 1);
    youngs_[i - 1] = Yi;
    poisson_[i - 1] = nui;
    // The bounds of stock pair gran (Debian LIGGGHTS 3.8), with its override commands.
    if (!(Yi >= 5e6) && !atom->get_properties()->allow_soft_particles())
      range_error("youngsModulus >= 5e6 Pa required for SI units, got " + std::to_string(Yi) +
                  " (use command 'soft_particles yes' to override)");
    if (!(Yi <= 1e9) && !atom->get_properties()->allow_hard_particles())
      range_error("youngsModulus <= 1e9 Pa required for SI units, got " + std::to_string(Yi) +
                  " (use command 'hard_particles yes' to override)");
    if (!(nui >= 0 && nui <= 0.5))
      range_error("0 <= poissonsRatio <= 0.5 required, got " + std::to_string(nui));
    for (int j = 1; j <= ntypes; ++j) {
      const double Yj = Y->compute_vector(j - 1), nuj = nu->compute_vector(j - 1);
      const double ej = e->compute_array(i - 1, j - 1), muj = mu->compute_array(i - 1, j - 1);
      if (!(ej > 0.05 && ej <= 1.0))
        range_error("0.05 < coefficientRestitution <= 1 required, got " + std::to_string(ej));
      if (!(muj >= 0.0))
        range_error("coefficientFriction >= 0 required, got " + std::to_string(muj));
      clump::ContactCoefficients& c = coefficients_.at(i, j);
      c.Y_eff = clump::effective_youngs_modulus(Yi, nui, Yj, nuj);
      c.G_eff = clump::effective_shear_modulus(Yi, nui, Yj, nuj);
      c.beta = clump::damping_beta(ej);
      c.mu = muj;
    }
  }
}

// Largest sphere radius on all ranks, including templates still to be inserted.
double FixMultispherePgs::max_sphere_radius() {
  double r_max = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) r_max = std::max(r_max, atom->radius[i]);
  for (int k = 0; k < modify->nfix; ++k)
    if (std::strncmp(modify->fix[k]->style, "particletemplate/", 17) == 0)
      r_max =
          std::max(r_max, static_cast<LAMMPS_NS::FixTemplateSphere*>(modify->fix[k])->max_rad());
  double r_all = 0.0;
  MPI_Allreduce(&r_max, &r_all, 1, MPI_DOUBLE, MPI_MAX, world);
  return r_all;
}

// Ghosts must cover every sphere that can touch an owned one (2 r_max + skin) as well as the
// stock requirement for body sums (2 r_bound).
double FixMultispherePgs::extend_cut_ghost() {
  return std::max(FixMultisphere::extend_cut_ghost(), 2.0 * max_sphere_radius() + neighbor->skin);
}

// NOTE: with pair_style none LIGGGHTS sets neighbor->cutneighmax = 0, and fix wall/gran then
// never clears the shear history of a sphere that has left a primitive wall (it does so for
// spheres closer than cutneighmax). Restore the value pair gran would set (2 r_max + skin) so
// walls behave exactly as with stock fix multisphere + pair gran. Runs after Neighbor::init.
void FixMultispherePgs::setup_pre_exchange() {
  neighbor->cutneighmax =
      std::max(neighbor->cutneighmax, 2.0 * max_sphere_radius() + neighbor->skin);
  FixMultisphere::setup_pre_exchange();
}

clump::SphereData FixMultispherePgs::atom_data() const {
  clump::SphereData s;
  s.n_owned = atom->nlocal;
  s.n = atom->nlocal + atom->nghost;
  s.x = s.n ? atom->x[0] : nullptr;
  s.v = s.n ? atom->v[0] : nullptr;
  s.omega = s.n ? atom->omega[0] : nullptr;
  s.radius = atom->radius;
  s.mass = atom->rmass;
  s.type = atom->type;
  s.tag = atom->tag;
  return s;
}

// Each sphere's index among the spheres of the last full candidate search (clump::CandidatePairs
// keeps that search's pairs), or nullptr at the set-up of a run: the same index while LIGGGHTS
// keeps the atoms in order; after a migration, new ghosts, an atom sort or a change in the
// ghosts within reach, the index of the sphere with the same tag and body then (-1: none, or a
// tag with several images then: periodic ghosts; CandidatePairs searches those again).
const int* FixMultispherePgs::previous_spheres(const ReachableSpheres& r) {
  if (update->setupflag) return nullptr;
  const int n = r.n, n_then = static_cast<int>(searched_tags_.size());
  previous_.resize(n);
  if (n == n_then &&
      (n == 0 || std::memcmp(r.tag, searched_tags_.data(), sizeof(LAMMPS_NS::tagint) * n) == 0)) {
    for (int i = 0; i < n; ++i) previous_[i] = i;
    return previous_.data();
  }
  LAMMPS_NS::tagint max_tag = 0;
  for (const LAMMPS_NS::tagint t : searched_tags_) max_tag = std::max(max_tag, t);
  for (int i = 0; i < n; ++i) max_tag = std::max(max_tag, r.tag[i]);
  if (static_cast<LAMMPS_NS::tagint>(tag_slot_.size()) <= max_tag)
    tag_slot_.resize(max_tag + 1, -1);
  for (int k = 0; k < n_then; ++k) {
    int& slot = tag_slot_[searched_tags_[k]];
    slot = slot == -1 ? k : -2;
  }
  for (int i = 0; i < n; ++i) {
    const int k = r.tag[i] >= 0 ? tag_slot_[r.tag[i]] : -1;
    previous_[i] = k >= 0 && searched_bodies_[k] == r.body[i] ? k : -1;
  }
  for (const LAMMPS_NS::tagint t : searched_tags_) tag_slot_[t] = -1;
  return previous_.data();
}

// The spheres that can be in a candidate pair (clump::spheres_within_reach): every owned
// sphere, and the ghosts within r_g + r_max + 2 skin of this rank's subdomain. The ghost cutoff
// holds whole clumps, so on the bench scenes at 2 ranks about a third of the ghosts are out of
// reach; the candidate search, the sorted spheres and the pair table leave them out (and the
// gather of every step). Every ghost with ghost_update all (as LIGGGHTS' own lists: the
// cross-check of this one) and in a triclinic box (its subdomain bounds are in lamda
// coordinates).
FixMultispherePgs::ReachableSpheres FixMultispherePgs::reachable_spheres(
    const clump::SphereData& s) {
  ReachableSpheres r{s.n, s.n_owned, s.x, s.radius, body_, s.tag, nullptr};
  if (!ghost_update_needed_ || domain->triclinic || s.n == s.n_owned) return r;
  clump::SphereSet all;
  all.x = s.x;
  all.radius = s.radius;
  all.body = body_;
  all.n = s.n;
  all.n_owned = s.n_owned;
  clump::spheres_within_reach(all, domain->sublo, domain->subhi, neighbor->skin, reach_atom_);
  const int n = static_cast<int>(reach_atom_.size());
  if (n == s.n) return r;
  reach_x_.resize(3 * static_cast<std::size_t>(n));
  reach_radius_.resize(n);
  reach_body_.resize(n);
  reach_tag_.resize(n);
  for (int k = 0; k < n; ++k) {
    const int i = reach_atom_[k];
    for (int a = 0; a < 3; ++a) reach_x_[3 * static_cast<std::size_t>(k) + a] = s.x[3 * i + a];
    reach_radius_[k] = s.radius[i];
    reach_body_[k] = body_[i];
    reach_tag_[k] = s.tag[i];
  }
  return {n,
          s.n_owned,
          reach_x_.data(),
          reach_radius_.data(),
          reach_body_.data(),
          reach_tag_.data(),
          reach_atom_.data()};
}

// On neighbour-rebuild steps: sort the spheres within reach into the PGS grid, find candidate
// pairs (again only where spheres moved: clump::CandidatePairs, the spheres matched to those of
// its last full search by previous_spheres) and start a new pair table from the per-sphere
// history. Returns the ghosts within reach.
int FixMultispherePgs::rebuild_contacts() {
  const clump::SphereData s = atom_data();
  const ReachableSpheres r = reachable_spheres(s);
  clump::SphereSet set;
  set.x = r.x;
  set.radius = r.radius;
  set.body = r.body;
  set.n = r.n;
  set.n_owned = r.n_owned;
  const int* previous = search_moved_ ? previous_spheres(r) : nullptr;
  candidate_pairs_.find(set, neighbor->skin, previous, grid_, candidates_, threads_,
                        !search_moved_);
  if (search_moved_ && candidate_pairs_.last_full()) {
    searched_tags_.assign(r.tag, r.tag + r.n);
    searched_bodies_.assign(r.body, r.body + r.n);
  }
  // Spheres and pairs in Morton order, so that both ends of a pair sit in nearby memory.
  const std::vector<int>& morton = grid_.locality_order();
  rank_.resize(r.n);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int k = 0; k < r.n; ++k) rank_[morton[k]] = k;
  const int ncand = static_cast<int>(candidates_.size());
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int k = 0; k < ncand; ++k) candidates_[k] = rank_[candidates_[k]];
  // NOTE: in the order of the ranks of both ends, the table (and the order in which a sphere's
  // pair forces are added) follows from the set of pairs alone, so search moved and search full
  // give the same bits. With history liggghts and a full search the pairs keep the search's
  // order within each first end: the order that gives stock's numbers per clump (omega equal to
  // the bit over the 200 steps of styles.multisphere_pgs.bed, where both ends' order gave
  // 4.1e-17, and after 1 s of settling 1500 clumps a bed that differs from stock's by 2.0 % in
  // solid fraction, another realization, where the search's order gives stock's bed).
  sort_pairs(candidates_, r.n, search_moved_ || history_mode_ != clump::HistoryMode::liggghts);
  if (r.atom != nullptr) {  // the sorted spheres' atoms
    sorted_atoms_.resize(r.n);
    for (int k = 0; k < r.n; ++k) sorted_atoms_[k] = r.atom[morton[k]];
  }
  sorted_.reorder(r.atom != nullptr ? sorted_atoms_ : morton, s.radius, s.mass, s.type, s.tag,
                  s.n_owned, s.n, threads_);
  if (r.n > 0) sorted_.gather(s.x, threads_);
  pairs_.rebuild(candidates_, sorted_.view(), history_, history_mode_, threads_);
  index_bodies();
  index_sphere_bodies();
  table_valid_ = true;
  ++rebuilds_;
  return r.n - r.n_owned;
}

// Interleaved pairs (a, b) in the order of min(a, b), stable: by_both_ends, in the order of
// (min(a, b), max(a, b)) (two stable counting sorts, by the larger end, then by the smaller), so
// that the order depends only on the set of pairs, not on how the search found them.
void FixMultispherePgs::sort_pairs(std::vector<int>& pairs, int n, bool by_both_ends) {
  const int npairs = static_cast<int>(pairs.size() / 2);
  pair_key_.resize(npairs);
  pair_scratch_.resize(pairs.size());
  for (const bool by_smaller : {false, true}) {
    if (!by_smaller && !by_both_ends) continue;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int p = 0; p < npairs; ++p) {
      const int a = pairs[2 * static_cast<std::size_t>(p)];
      const int b = pairs[2 * static_cast<std::size_t>(p) + 1];
      pair_key_[p] = by_smaller ? std::min(a, b) : std::max(a, b);
    }
    // on one thread (the NOTE at SortedGrid::build's counting sort of the levels)
    clump::group_by_key(pair_key_.data(), npairs, n, pair_start_, pair_order_, 1);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int k = 0; k < npairs; ++k) {
      const std::size_t from = 2 * static_cast<std::size_t>(pair_order_[k]);
      pair_scratch_[2 * static_cast<std::size_t>(k)] = pairs[from];
      pair_scratch_[2 * static_cast<std::size_t>(k) + 1] = pairs[from + 1];
    }
    pairs.swap(pair_scratch_);
  }
}

// Local body -> its spheres on this rank (owned, or the first ghost image), in atom order: of
// each local body's sphere images (index_placement), those. (Until 2026-12-24 a second
// counting sort of all atoms, on one thread: with it the rain's 155 rebuilds spent 0.069-0.075
// s here on 2 threads, now 0.050-0.060 s; hand runs, history liggghts.)
void FixMultispherePgs::index_bodies() {
  index_placement();
  const int nbody = multisphere_.n_body();
  body_start_.resize(static_cast<std::size_t>(nbody) + 1);
  body_start_[0] = 0;
  // An owned atom is its tag's first image (Atom::map_set keeps the lowest index, and the owned
  // atoms come first): no map lookup for it. Hand runs 2026-12-25 (bench rain, 2000 steps,
  // history liggghts, a probe build timing this and index_placement): 0.063-0.070 s over the 156
  // rebuilds with a lookup for every atom, 0.037-0.041 s without, on one thread and on two.
  const int nlocal = atom->nlocal;
  const auto counted = [&](int i) { return i < nlocal || domain->is_owned_or_first_ghost(i); };
#pragma omp parallel for schedule(static) num_threads(threads_)  // lookups only
  for (int b = 0; b < nbody; ++b) {
    int count = 0;
    for (int k = place_start_[b]; k < place_start_[b + 1]; ++k)
      count += counted(place_atom_[k]) ? 1 : 0;
    body_start_[b + 1] = count;
  }
  for (int b = 0; b < nbody; ++b) body_start_[b + 1] += body_start_[b];
  body_members_.resize(static_cast<std::size_t>(body_start_[nbody]));
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int b = 0; b < nbody; ++b) {
    int m = body_start_[b];
    for (int k = place_start_[b]; k < place_start_[b + 1]; ++k)
      if (counted(place_atom_[k])) body_members_[m++] = place_atom_[k];
  }
}

// Stock's pre_force (Multisphere::reset_forces(false): each clump's force and torque to zero,
// the external ones kept), threaded over the clumps as the integrator and the clump sums are.
void FixMultispherePgs::reset_body_forces() {
  double** fcm = columns_.fcm->begin();
  double** torquecm = columns_.torque->begin();
  const int nbody = multisphere_.n_body();
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int b = 0; b < nbody; ++b)
    for (int a = 0; a < 3; ++a) fcm[b][a] = torquecm[b][a] = 0.0;
}

void FixMultispherePgs::pre_force(int) {
  {
    StageTimer stage(stage_seconds_[kClumpSums]);
    reset_body_forces();
  }
  if (neighbor->ago == 0 || !table_valid_) {
    StageTimer stage(stage_seconds_[kRebuild]);
    // a rebuild without new ghosts (after a restart file was written) searches every ghost:
    // each is brought up to date first, as LIGGGHTS' update at this step would have left it
    if (restricts_ghosts_ != nullptr && restricts_ghosts_->forward_restricted()) {
      restricts_ghosts_->unrestrict_forward();
      comm->forward_comm();
    }
    const int reachable = rebuild_contacts();
    count_ghosts(reachable, plan_ghost_update());
  }
  // Verlet's clearing, done here (may_clear_forces): by the contact pass over the sorted spheres
  // (all atoms, owned and ghost, since the last rebuild), or else here
  bool clear = clears_forces_of_ != nullptr && clears_forces_of_ == update->integrate;
  const int nall = atom->nlocal + atom->nghost;
  if (clear && (sorted_.atoms() != nall || sorted_.size() == 0)) {
    if (nall > 0) {
      std::fill(atom->f[0], atom->f[0] + 3 * static_cast<std::size_t>(nall), 0.0);
      std::fill(atom->torque[0], atom->torque[0] + 3 * static_cast<std::size_t>(nall), 0.0);
    }
    clear = false;
  }
  if (sorted_.size() == 0) return;
  double moved = 0;
  {
    StageTimer stage(stage_seconds_[kGather]);
    moved = sorted_.gather(atom->x[0], threads_);
  }
  clump::SphereData s = sorted_.view(atom->v[0], atom->omega[0]);
  if (sleep_) {
    index_rest();
    s.rest = sphere_rest();
    s.rest_version = sphere_rest_version_;
  }
  const bool update_history = !update->setupflag;
  {
    StageTimer stage(stage_seconds_[kContacts]);
    last_stats_ = pairs_.compute_forces(s, coefficients_, update->dt, update_history, history_mode_,
                                        threads_, {atom->f[0], atom->torque[0], clear}, moved);
  }
  check_contacts(last_stats_);
  check_overlap(last_stats_);
}

// The spheres' forces go to their ghost images on the ranks of their clumps (for the clump
// sums): stock's forward exchange, or (integrator movbed) the same values for flagged atoms only.
void FixMultispherePgs::pre_final_integrate() {
  StageTimer stage(stage_seconds_[kBodyExchange]);
  if (integrator_ == Integrator::stock) {
    FixMultisphere::pre_final_integrate();
    return;
  }
  forward_sphere_forces();
  if (do_modify_body_forces_torques_) modify_body_forces_torques();  // as stock's hook does
}

FixMultispherePgs::StageTimer::StageTimer(double& slot) : slot_(slot), start_(MPI_Wtime()) {}

FixMultispherePgs::StageTimer::~StageTimer() {
  slot_ += MPI_Wtime() - start_;
}

void FixMultispherePgs::post_run() {
  take_force_clearing(false);
  take_skin_check(false);
  take_walls(false);
  take_ghost_update(false);
  FixMultisphere::post_run();
  print_stage_times();
  print_rebuilds();
  print_ghost_update();
  if (sleep_) print_sleep_summary();
}

// One line per run: each stage's seconds, largest over ranks and mean, so that a user sees
// where the fix's time goes and how far the ranks are apart (the body exchange includes the
// wait for the slowest rank).
void FixMultispherePgs::print_stage_times() {
  double largest[kStages], sum[kStages];
  MPI_Allreduce(stage_seconds_, largest, kStages, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(stage_seconds_, sum, kStages, MPI_DOUBLE, MPI_SUM, world);
  for (double& t : stage_seconds_) t = 0;
  if (comm->me != 0) return;
  static const char* const names[kStages] = {
      "integrate", "place spheres", "body exchange", "pair rebuild", "gather",
      "contacts",  "clump sums",    "clump sort",    "skin check",   "walls"};
  std::string line = "fix multisphere/pgs: seconds per stage (largest over ranks / mean):";
  for (int k = 0; k < kStages; ++k) {
    char item[96];
    std::snprintf(item, sizeof item, "%s %s %.3g / %.3g", k == 0 ? "" : ",", names[k], largest[k],
                  sum[k] / comm->nprocs);
    line += item;
  }
  line += "\n";
  if (screen) std::fputs(line.c_str(), screen);
  if (logfile) std::fputs(line.c_str(), logfile);
}

// One line per run: the pair-table rebuilds and how many of them searched every sphere (the
// others only the spheres that moved: clump::CandidatePairs), summed over the ranks.
void FixMultispherePgs::print_rebuilds() {
  double mine[2] = {static_cast<double>(rebuilds_ - rebuilds_reported_),
                    static_cast<double>(candidate_pairs_.full_searches() - full_reported_)};
  rebuilds_reported_ = rebuilds_;
  full_reported_ = candidate_pairs_.full_searches();
  double all[2];
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  char line[200];
  std::snprintf(line, sizeof line,
                "fix multisphere/pgs: %.0f pair-table rebuilds (summed over the ranks), %.0f of "
                "them with a search of every sphere\n",
                all[0], all[1]);
  if (screen) std::fputs(line, screen);
  if (logfile) std::fputs(line, logfile);
}

// keyword sleep: one line per run, how many clumps sleep at its end and how many fell asleep
// and woke during it.
void FixMultispherePgs::print_sleep_summary() {
  double mine[4] = {0, static_cast<double>(multisphere_.n_body()), static_cast<double>(slept_),
                    static_cast<double>(woken_)};
  for (unsigned char r : rest_) mine[0] += r != clump::kAwake;
  double all[4];
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  slept_ = woken_ = 0;
  if (comm->me != 0) return;
  char line[256];
  std::snprintf(line, sizeof line,
                "fix multisphere/pgs: sleep: %.0f of %.0f clumps asleep at the end of the run; "
                "%.0f put to sleep and %.0f woken during it\n",
                all[0], all[1], all[2], all[3]);
  if (screen) std::fputs(line, screen);
  if (logfile) std::fputs(line, logfile);
}

// A NaN or infinite contact force stops the run, naming the spheres and clumps.
void FixMultispherePgs::check_contacts(const clump::ContactStats& stats) {
  if (stats.nonfinite_pair < 0) return;
  const clump::SphereData s = sorted_.view();
  const int i = s.atom_index(pairs_.sphere_i(stats.nonfinite_pair));
  const int j = s.atom_index(pairs_.sphere_j(stats.nonfinite_pair));
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "fix multisphere/pgs: non-finite contact force at step %ld between sphere %d "
                "(clump %d) at (%g %g %g) and sphere %d (clump %d); the time step is probably "
                "too large for the contact stiffness (check with fix check/timestep/gran)",
                static_cast<long>(update->ntimestep), atom->tag[i], body_[i], atom->x[i][0],
                atom->x[i][1], atom->x[i][2], atom->tag[j], body_[j]);
  error->one(FLERR, msg);
}

// An overlap beyond max_overlap of the smaller radius between two clumps is no physical Hertz
// contact: the run blew up (or, at set-up, the clumps were placed overlapping). Stop, naming
// the pair.
void FixMultispherePgs::check_overlap(const clump::ContactStats& stats) {
  if (!(stats.max_overlap > max_overlap_limit_) || stats.max_overlap_pair < 0) return;
  const clump::SphereData s = sorted_.view();
  const int i = s.atom_index(pairs_.sphere_i(stats.max_overlap_pair));
  const int j = s.atom_index(pairs_.sphere_j(stats.max_overlap_pair));
  // Spheres left behind by a clump that 'lost delete' just removed (no body any more) overlap
  // their former neighbours until LIGGGHTS drops them: not a blow-up.
  if (body_[i] < 0 || body_[j] < 0) return;
  double dv = 0.0;
  for (int a = 0; a < 3; ++a) dv += std::pow(atom->v[i][a] - atom->v[j][a], 2);
  char msg[768];
  std::snprintf(msg, sizeof msg,
                "fix multisphere/pgs: at step %ld spheres %d (clump %d) at (%g %g %g) and %d "
                "(clump %d) overlap by %.0f %% of the smaller radius (limit %.0f %%, keyword "
                "max_overlap), relative speed %g m/s: the run blew up, or clumps were placed on "
                "each other (insertion with overlapcheck no, a data file). The time step %g s "
                "is %.0f %% of the Rayleigh time (f_ID[6]; check the Hertz time with fix "
                "check/timestep/pgs)",
                static_cast<long>(update->ntimestep), atom->tag[i], body_[i], atom->x[i][0],
                atom->x[i][1], atom->x[i][2], atom->tag[j], body_[j], 100.0 * stats.max_overlap,
                100.0 * max_overlap_limit_, std::sqrt(dv), update->dt, 100.0 * compute_vector(5));
  error->one(FLERR, msg);
}

// Sum of sphere forces and torques per clump (stock fix multisphere does this in one loop over
// atoms; here one loop over clumps, each adding only its own members, so threads need no locks).
// Sphere forces on ghosts were forwarded in pre_final_integrate.
void FixMultispherePgs::calc_force(bool) {
  double** xcm = columns_.xcm->begin();
  double** fcm = columns_.fcm->begin();
  double** torquecm = columns_.torque->begin();
  double** dragforce_cm = columns_.dragforce->begin();
  double** hdtorque_cm = columns_.hdtorque->begin();
  double* masstotal = columns_.masstotal->begin();
  const int nbody = multisphere_.n_body();
  if (static_cast<int>(body_start_.size()) != nbody + 1)
    error->one(FLERR, "fix multisphere/pgs: internal error: body index out of date");
  const double* x = atom->x[0];
  const double* f = atom->f[0];
  const double* torque = atom->torque[0];
  const LAMMPS_NS::tagint* image = atom->image;
  const int nlocal = atom->nlocal;
  double grav[3] = {0.0, 0.0, 0.0};
  const bool gravity = fix_gravity_ != nullptr, drag = add_dragforce_;
  if (gravity) fix_gravity_->get_gravity(grav);
  // Without periodic axes unmap() is the identity and minimum_image() does nothing.
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  // Each clump's sums in registers, members added in atom order as stock does. The clumps
  // split over threads as in the placement (static, same count), so each thread reads the
  // sphere positions it wrote itself.
  // NOTE: what two threads gain here depends on where the host puts the two virtual cores
  // (bench bed, 1000 steps, hand runs, 2026-12-22). While bench/dem_vs_stock/cross_core.cpp
  // measured a 410-450 ns round trip between them and 3x the cost for reading lines the other
  // core wrote, 2 threads were slower than 1 (the placement 0.169 s on one thread, 0.245 and
  // 0.232 s per thread on two, for half the work each; perf counted 2.5-5x the serial CPU time
  // in every threaded function). Later the same day, at a 150-175 ns round trip and equal read
  // costs, 2 threads took 1.20-1.36 s against 1.75-1.89 s on one (placement 0.176 -> 0.095 s,
  // contacts 0.74 -> 0.49 s). Lines moved between the cores every step then: the placement and
  // these sums split the atom arrays in clump (insertion) order, the gather and the pair loop in
  // Morton order. A one-shot permutation of the atoms alone into the Morton order of their
  // clumps (same bits) was slower: 1.93 against 1.73 s on one thread, 2.31 against 2.00 s on
  // two (the clump table then read out of order). Keyword sort (sort_clumps) now orders the
  // clump table and the atoms together: hand runs 2026-12-23, bench bed, 1000 steps, at a
  // 310-360 ns round trip, 2 threads took 1.50-1.56 s with it against 1.92-1.95 s with sort 0
  // (contacts 0.58-0.61 against 0.88-0.90 s; one thread 1.43 against 1.48 s). dynamic
  // scheduling here was not faster than static. Hand runs 2026-12-24 (bench bed, 2000 steps,
  // history reset, cores about 430 ns apart): per stage, 1 thread -> 2 threads, integrate
  // 0.33 -> 0.18 s and these sums 0.28 -> 0.155 s (the clump table: nearly 2x), but the
  // placement 0.345 -> 0.30, the gather 0.134 -> 0.12, the contacts 1.22 -> 1.02 s, and the
  // loop outside the fix's stages 0.35 -> 0.45 s. A second placement right after the first
  // (an experiment) took 0.18 s on 2 threads and 0.343 s on one, a second gather 0.075 and
  // 0.13 s: what the first pays for on 2 threads is lines last held by the other core (the
  // spheres where the Morton order of the gather and the pair loop and the clump order of the
  // placement split differently: 5.4 % of them; and what LIGGGHTS' walls read on the master).
  // Without the five walls and gravity (an experiment, clumps lost and deleted) the loop outside
  // the stages was 0.05 s of 2.05 s on one thread and 0.07 s on two: the walls and gravity's
  // pass are most of the serial share (gravity's pass only reads: fix gravity leaves the
  // clumps' atoms to the clump fix). The primitive walls are now the fix's, threaded
  // (fix_multisphere_pgs_walls.cpp: the NOTE at wall_contacts): the loop outside the stages
  // 0.08 s of 2.95 s on one thread, 0.09 s of 2.08 s on two. Two serial runs at once, one per core,
  // each took what it takes alone (3.06 / 2.98 against 3.05 / 2.99 s): the cores share no bandwidth
  // limit here.
  // (the clumps' ranges as the placement's, a late thread's last blocks taken by another)
  clump::StealingRanges share;
  share.reset_equal(nbody, threads_, 64);
  const int* start = body_start_.data();
  const int* members = body_members_.data();
#pragma omp parallel num_threads(threads_) firstprivate(grav)
  {
    clump::StealingRanges::Block block;
    while (share.next(clump::thread_index(), block))
      for (int b = block.first; b < block.last; ++b) {
        double F[3] = {fcm[b][0], fcm[b][1], fcm[b][2]};
        double T[3] = {torquecm[b][0], torquecm[b][1], torquecm[b][2]};
        const double centre[3] = {xcm[b][0], xcm[b][1], xcm[b][2]};
        for (int k = start[b]; k < start[b + 1]; ++k) {
          const int i = members[k];
          const double *xi = x + 3 * i, *fi = f + 3 * i, *ti = torque + 3 * i;
          double unwrap[3] = {xi[0], xi[1], xi[2]};
          if (periodic) domain->unmap(atom->x[i], image[i], unwrap);
          double dx = unwrap[0] - centre[0], dy = unwrap[1] - centre[1], dz = unwrap[2] - centre[2];
          if (periodic && i >= nlocal) domain->minimum_image(dx, dy, dz);
          for (int a = 0; a < 3; ++a) F[a] += fi[a];
          T[0] += dy * fi[2] - dz * fi[1] + ti[0];
          T[1] += dz * fi[0] - dx * fi[2] + ti[1];
          T[2] += dx * fi[1] - dy * fi[0] + ti[2];
        }
        // stock adds gravity, then the drag, in loops of their own: the same sums in the same
        // order
        if (gravity)
          for (int a = 0; a < 3; ++a) F[a] += masstotal[b] * grav[a];
        if (drag)
          for (int a = 0; a < 3; ++a) F[a] += dragforce_cm[b][a], T[a] += hdtorque_cm[b][a];
        for (int a = 0; a < 3; ++a) fcm[b][a] = F[a], torquecm[b][a] = T[a];
      }
  }
}

// f_ID[1] clumps removed (lost policy delete), [2] candidate pairs, [3] touching pairs,
// [4] PGS rebuilds, [5] largest overlap / smaller radius (all ranks), [6] time step / Rayleigh
// time of the smallest sphere (0 without spheres), [7] pairs whose distance was tested at the
// last step (the others cannot have closed their gap), [8] sleeping clumps (keyword sleep).
double FixMultispherePgs::compute_vector(int i) {
  double mine = 0.0, all = 0.0;
  switch (i) {
    case 0:
      return bodies_removed_;
    case 1:
      mine = pairs_.size();
      break;
    case 2:
      mine = static_cast<double>(last_stats_.touching);
      break;
    case 3:
      return static_cast<double>(rebuilds_);
    case 4:
      MPI_Allreduce(&last_stats_.max_overlap, &all, 1, MPI_DOUBLE, MPI_MAX, world);
      return all;
    case 5:
      return rayleigh_time_ > 0 ? update->dt / rayleigh_time_ : 0.0;
    case 6:
      mine = static_cast<double>(last_stats_.tested);
      break;
    case 7:
      for (unsigned char r : rest_) mine += r != clump::kAwake;
      break;
    default:
      return 0.0;
  }
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixMultispherePgs::memory_usage() {
  return FixMultisphere::memory_usage() + pairs_.memory_bytes() +
         sizeof(int) *
             static_cast<double>(candidates_.capacity() + pair_scratch_.capacity() +
                                 rank_.capacity() + pair_key_.capacity() + pair_start_.capacity() +
                                 pair_order_.capacity() + body_members_.capacity() +
                                 calm_steps_.capacity() + rest_tag_.capacity() +
                                 sphere_body_.capacity() + searched_bodies_.capacity() +
                                 previous_.capacity() + tag_slot_.capacity()) +
         sizeof(LAMMPS_NS::tagint) * static_cast<double>(searched_tags_.capacity()) +
         static_cast<double>(rest_.capacity() + sphere_rest_.capacity());
}

}  // namespace movbed::styles
