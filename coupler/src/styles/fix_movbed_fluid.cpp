// fix movbed/fluid: the LIGGGHTS driver of the fluid solver (see fix_movbed_fluid.h).
#include "fix_movbed_fluid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include <mpi.h>
#include <unistd.h>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "movbed/fluid/io.h"
#include "region.h"
#include "styles/thread_cores.h"
#include "update.h"

namespace movbed::styles {

using namespace LAMMPS_NS;

FixMovbedFluid::FixMovbedFluid(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  try {
    settings_ = parse_fluid_fix_arguments(narg - 3, arg + 3, nevery);
  } catch (const std::invalid_argument& e) {
    error->all(FLERR, (std::string("Illegal fix movbed/fluid command: ") + e.what()).c_str());
  }
  vector_flag = 1;
  size_vector = 16;
  global_freq = nevery;  // the output steps stay multiples of every (blocks end there)
  every_max_ = interval_steps_ = nevery;
  nevery = 1;
  extvector = 0;
  if (!coupled()) return;
  peratom_flag = 1;  // f_ID[1..6] per atom: the fluid force and torque of the interval
  size_peratom_cols = 6;
  peratom_freq = 1;
  comm_reverse = 3;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;  // inserted atoms start without a fluid force (set_arrays)
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
}

FixMovbedFluid::~FixMovbedFluid() {
  if (!coupled()) return;
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(fluid_force_);
}

int FixMovbedFluid::setmask() {
  // coupled: the pending fluid forces enter at set-up (before the integrator sums them) and
  // after the DEM forces of every step
  if (coupled()) return FixConst::END_OF_STEP | FixConst::PRE_FORCE | FixConst::POST_FORCE;
  return FixConst::END_OF_STEP;
}

void FixMovbedFluid::fail(const std::string& message) {
  error->all(FLERR, ("fix movbed/fluid: " + message).c_str());
  throw std::logic_error("unreachable");  // error->all does not return
}

void FixMovbedFluid::init() {
  if (!solver_) {
    check_folders();
    create_solver();
  }
  if (coupled()) init_coupling();
  // more threads than the cores a rank or a node's ranks may run on: warned once per state
  const std::string msg = check_thread_cores("fix movbed/fluid", settings_.params.threads, world);
  if (!msg.empty() && msg != thread_warning_ && comm->me == 0) error->warning(FLERR, msg.c_str());
  thread_warning_ = msg;
}

// The folders of the output and restart files must exist and be writable before the run, not
// at the first write.
void FixMovbedFluid::check_folders() {
  for (const auto& [key, every, prefix] :
       {std::tuple<const char*, int, std::string>{"output", settings_.output_every,
                                                  settings_.output_prefix},
        std::tuple<const char*, int, std::string>{"restart", settings_.restart_every,
                                                  settings_.restart_prefix}}) {
    if (every <= 0) continue;
    const std::size_t slash = prefix.find_last_of('/');
    const std::string folder = slash == std::string::npos ? "." : prefix.substr(0, slash + 1);
    int bad = access(folder.c_str(), W_OK) != 0 ? 1 : 0, any = 0;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, world);
    if (any)
      fail(std::string("keyword '") + key + "': the folder '" + folder +
           "' does not exist or is not writable");
  }
}

void FixMovbedFluid::create_solver() {
  fluid::Params& p = settings_.params;
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      const int face = fluid::face_id(a, s);
      const bool fluid_periodic = p.boundary[face].kind == fluid::BoundaryKind::periodic;
      if (!settings_.boundary_set[face])
        p.boundary[face].kind =
            periodic[a] ? fluid::BoundaryKind::periodic : fluid::BoundaryKind::wall;
      else if (fluid_periodic != (periodic[a] != 0))
        fail(std::string("keyword 'boundary ") + fluid::face_name(face) + "': the face is " +
             (periodic[a] ? "" : "not ") +
             "periodic in LIGGGHTS (boundary command); the fluid "
             "must agree");
    }
  fluid::Grid grid;
  fluid::Real3 lo{domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]};
  fluid::Real3 hi{domain->boxhi[0], domain->boxhi[1], domain->boxhi[2]};
  if (settings_.zrange) apply_zrange(lo, hi);
  try {
    grid = settings_.dx > 0 ? fluid::Grid::with_spacing(lo, hi, settings_.dx)
                            : fluid::Grid::on_box(lo, hi, settings_.cells);
  } catch (const std::invalid_argument& e) {
    fail(std::string("keyword '") + (settings_.dx > 0 ? "dx" : "cells") + "': " + e.what());
  }
  const int vertical = p.vertical_axis();
  for (int face = 0; face < 6; ++face) {
    const double depth = p.boundary[face].depth, height = hi[vertical] - lo[vertical];
    if (p.boundary[face].kind == fluid::BoundaryKind::inflow && depth > height)
      fail(std::string("keyword 'boundary ") + fluid::face_name(face) +
           " inflow depth': " + std::to_string(depth) + " m exceeds the " +
           (settings_.zrange ? "zrange" : "box") + " height " + std::to_string(height) + " m");
  }
  // the fluid blocks follow LIGGGHTS' subdomains, cut at the nearest cell faces
  std::array<std::vector<double>, 3> planes;
  const double* split[3] = {comm->xsplit, comm->ysplit, comm->zsplit};
  for (int a = 0; a < 3; ++a)
    for (int q = 1; q < comm->procgrid[a]; ++q)
      planes[a].push_back(lo[a] + split[a][q] * (hi[a] - lo[a]));
  // NOTE: the state and the solver's work hold about 30 fields of doubles per cell; a grid that
  // cannot fit is refused here (an allocation beyond memory may otherwise pass and be killed)
  const double per_rank = static_cast<double>(grid.cell_count()) / comm->nprocs * 30 * 8;
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);  // ranks sharing this machine, at most
  if (physical > 0 &&
      per_rank * static_cast<double>(std::min<long>(comm->nprocs, cores)) > physical)
    fail_memory(grid);
  try {
    const fluid::Decomposition d = fluid::Decomposition::at_planes(grid, planes);
    solver_ = std::make_unique<fluid::Solver>(world, grid, d, p);
  } catch (const std::invalid_argument& e) {
    fail(std::string("keyword 'cells': ") + e.what());
  } catch (const std::bad_alloc&) {
    fail_memory(grid);
  }
  for (int a = 0; a < 3; ++a)
    if (solver_->comm().coords()[a] != comm->myloc[a])
      error->one(FLERR,
                 "fix movbed/fluid: LIGGGHTS' processor map is not the Cartesian one; "
                 "use 'processors * * * map cart'");
}

// keyword 'zrange z_lo z_hi': the grid covers only z_lo <= z <= z_hi of the box (a level
// inside the bed's resting layers to a lid above the highest water surface; below, the water is
// taken at rest: add_buoyancy_below_grid). An inflow's depth and bottom stay heights above the
// LIGGGHTS box floor; they are shifted to the grid's floor here.
void FixMovbedFluid::apply_zrange(fluid::Real3& lo, fluid::Real3& hi) {
  char text[400];
  const double z_lo = settings_.z_lo, z_hi = settings_.z_hi;
  const double tol = 1e-9 * (domain->boxhi[2] - domain->boxlo[2]);
  if (z_lo < domain->boxlo[2] - tol || z_hi > domain->boxhi[2] + tol) {
    std::snprintf(text, sizeof text,
                  "keyword 'zrange': %g .. %g m leaves the box; allowed %g <= z_lo < z_hi <= %g m",
                  z_lo, z_hi, domain->boxlo[2], domain->boxhi[2]);
    fail(text);
  }
  if (domain->zperiodic) fail("keyword 'zrange': z is periodic; a z range needs a bounded z");
  if (comm->procgrid[2] != 1)
    fail(
        "keyword 'zrange' needs one rank along z (the fluid blocks follow LIGGGHTS' "
        "subdomains): use 'processors * * 1'");
  if (settings_.params.vertical_axis() != 2)
    fail("keyword 'zrange' cuts the vertical axis, z: gravity must point mostly along z");
  lo[2] = std::max(z_lo, domain->boxlo[2]);
  hi[2] = std::min(z_hi, domain->boxhi[2]);
  const double shift = lo[2] - domain->boxlo[2];
  for (int face = 0; face < 6; ++face) {
    fluid::BoundaryFace& b = settings_.params.boundary[face];
    if (b.kind != fluid::BoundaryKind::inflow || b.depth <= 0) continue;
    if (b.depth - shift <= 0) {
      std::snprintf(text, sizeof text,
                    "keyword 'boundary %s inflow depth': the inflow (below z = %g m) lies under "
                    "the zrange's floor z_lo = %g m",
                    fluid::face_name(face), domain->boxlo[2] + b.depth, lo[2]);
      fail(text);
    }
    b.depth -= shift;
    b.bottom = std::max(0.0, b.bottom - shift);
  }
}

void FixMovbedFluid::fail_memory(const fluid::Grid& grid) {
  char text[320];
  const double cells = static_cast<double>(grid.cell_count()) / comm->nprocs;
  std::snprintf(
      text, sizeof text,
      "keyword '%s': the grid of %d x %d x %d cells does not fit in memory: about %.3g GB "
      "per rank (%.3g million cells on each of %d ranks) are needed; use more ranks or "
      "coarser cells",
      settings_.dx > 0 ? "dx" : "cells", grid.cells[0], grid.cells[1], grid.cells[2],
      cells * 30 * 8 / 1e9, cells / 1e6, comm->nprocs);
  error->one(FLERR, text);
  throw std::logic_error("unreachable");  // error->one does not return
}

void FixMovbedFluid::fill_water_from_region() {
  if (settings_.water_region.empty()) return;
  const int index = domain->find_region(settings_.water_region.c_str());
  if (index < 0) fail("keyword 'water': region '" + settings_.water_region + "' does not exist");
  Region* region = domain->regions[index];
  region->prematch();
  const fluid::BlockGeometry& g = solver_->geometry();
  fluid::Field& f = solver_->state().f;
  constexpr int kSub = 4;  // sample points per cell and axis
  fluid::for_each(f, {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t c) {
    const fluid::Real3 x = g.centre(i, j, k);
    int inside = 0;
    for (int si = 0; si < kSub; ++si)
      for (int sj = 0; sj < kSub; ++sj)
        for (int sk = 0; sk < kSub; ++sk) {
          const int s[3] = {si, sj, sk};
          double q[3];
          for (int a = 0; a < 3; ++a)
            q[a] = x[a] + ((s[a] + 0.5) / kSub - 0.5) * (g.active[a] ? g.grid.spacing[a] : 0.0);
          inside += region->match(q[0], q[1], q[2]);
        }
    f[c] = static_cast<double>(inside) / (kSub * kSub * kSub);
  });
  if (solver_->water_volume() == 0 && comm->me == 0)
    error->warning(FLERR, ("fix movbed/fluid: keyword 'water': region '" + settings_.water_region +
                           "' holds no cell of the box: the fluid starts without water")
                              .c_str());
  if (!settings_.zrange) return;
  // water up to the grid's top: with zrange that top is a lid inside the box
  double top = 0;
  fluid::for_each(f, {0, 0, g.n[2] - 1}, g.n,
                  [&](int, int, int, std::ptrdiff_t c) { top = std::max(top, f[c]); });
  if (solver_->comm().max(top) > 0.01 && comm->me == 0) {
    char text[300];
    std::snprintf(text, sizeof text,
                  "fix movbed/fluid: keyword 'zrange': the initial water reaches the grid's top "
                  "layer (z_hi = %g m); water there leaves through the top: raise z_hi above the "
                  "highest water surface",
                  g.grid.upper(2));
    error->warning(FLERR, text);
  }
}

// keyword 'initial_flow log ustar z0 zbed': u_x = (ustar/kappa) ln(1 + (z - zbed)/z0) above
// zbed, weighted by the water fraction of the face's cell (air and the bed below zbed at rest);
// the set-up projection that follows keeps it (it varies along z only).
void FixMovbedFluid::fill_initial_flow() {
  if (settings_.flow_ustar <= 0) return;
  constexpr double kKappa = 0.41;  // von Karman
  const fluid::BlockGeometry& g = solver_->geometry();
  if (!g.active[0])
    fail("keyword 'initial_flow': the flow is along x, and the grid has one cell in x");
  fluid::Field& u = solver_->state().u[0];
  const fluid::Field& f = solver_->state().f;
  fluid::for_each(u, g.face_lo(0), g.face_hi(0), [&](int i, int j, int k, std::ptrdiff_t c) {
    const int cell = std::min(i, g.n[0] - 1);
    const double height = g.centre(cell, j, k)[2] - settings_.flow_zbed;
    u[c] = height > 0 ? f(cell, j, k) * settings_.flow_ustar / kKappa *
                            std::log1p(height / settings_.flow_z0)
                      : 0.0;
  });
}

void FixMovbedFluid::setup(int /*vflag*/) {
  if (coupled()) return;  // started in setup_pre_force
  const bool first = wall_start_ == std::chrono::steady_clock::time_point{};
  start();
  if (first && settings_.output_every > 0) write_output();
}

// Coupled runs start here, before LIGGGHTS sums the set-up forces: the first run computes the
// particles' fluid force of the state it starts from (unless a restart brought it), and every
// run adds the pending forces.
void FixMovbedFluid::setup_pre_force(int vflag) {
  const bool first = wall_start_ == std::chrono::steady_clock::time_point{};
  start();
  if (first) {
    // NOTE: Modify::setup, which comes after, resets the per-atom attributes of a fix that was
    // just created; the rows are already zero (grow_arrays) and now get the first forces.
    just_created = 0;
    check_coupling();
    map_particles(false);
    if (!forces_from_restart_) {
      solver_->solid_force(covered_.faces);  // N per face: an interval of unit length
      store_forces(1.0, false);
    }
    if (settings_.output_every > 0) write_output();  // with alpha_s mapped
  }
  post_force(vflag);
}

void FixMovbedFluid::start() {
  run_start_ = std::chrono::steady_clock::now();
  run_first_step_ = update->ntimestep;
  if (wall_start_ != std::chrono::steady_clock::time_point{}) return;  // a later run: continue
  try {
    if (!settings_.read_restart.empty()) {
      fluid::io::read_restart(settings_.read_restart, *solver_);
      solver_->initialise(false);
    } else {
      fill_water_from_region();
      fill_initial_flow();
      solver_->initialise(true);
    }
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  water_volume_0_ = water_volume_ = solver_->water_volume();
  wall_start_ = std::chrono::steady_clock::now();
  if (last_advance_step_ < 0) last_advance_step_ = update->ntimestep;  // else from the restart
  if (next_advance_step_ <= update->ntimestep) choose_interval();
  const fluid::Grid& g = solver_->geometry().grid;
  if (comm->me == 0) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "fix movbed/fluid: %d x %d x %d cells of %g x %g x %g m, %d x %d x %d blocks, "
                  "every %d DEM steps, water %.6g m^3%s; pressure: %s\n",
                  g.cells[0], g.cells[1], g.cells[2], g.spacing[0], g.spacing[1], g.spacing[2],
                  comm->procgrid[0], comm->procgrid[1], comm->procgrid[2], every_max_,
                  water_volume_0_, settings_.read_restart.empty() ? "" : " (from restart)",
                  solver_->pressure().description());
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
  }
}

void FixMovbedFluid::end_of_step() {
  if (update->ntimestep < next_advance_step_) return;
  advance_interval();
  const bigint step = update->ntimestep;
  if (settings_.output_every > 0 && step % settings_.output_every == 0) write_output();
  if (settings_.restart_every > 0 && step % settings_.restart_every == 0) {
    char name[64];
    std::snprintf(name, sizeof name, "_%010lld.h5", static_cast<long long>(step));
    try {
      fluid::io::write_restart(settings_.restart_prefix + name, *solver_);
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
  }
}

void FixMovbedFluid::advance_interval() {
  fluid::Solver& s = *solver_;
  // the DEM steps since the last advance: the interval, or fewer where it just changed
  const double interval = static_cast<double>(update->ntimestep - last_advance_step_) * update->dt;
  last_advance_step_ = update->ntimestep;
  const double t_end = s.state().time + interval;
  if (coupled()) map_particles(true);
  auto mark = std::chrono::steady_clock::now();
  int steps = 0;
  try {
    s.advance_to(t_end, [&](const fluid::StepReport& report) {
      ++steps;
      const auto now = std::chrono::steady_clock::now();
      wall_in_fluid_ += std::chrono::duration<double>(now - mark).count();
      mark = now;
      last_ = report;
      ++steps_timed_;
      time_timed_ += report.dt;
      if (settings_.progress_every > 0 && s.state().step % settings_.progress_every == 0) {
        water_volume_ = s.water_volume();
        progress_line(last_);
        mark = std::chrono::steady_clock::now();  // the progress line is not fluid time
      }
    });
  } catch (const fluid::FluidError& e) {
    fail(e.what() + (coupled() ? covering_particle(e.what()) : std::string()));
  }
  water_volume_ = s.water_volume();
  const int used = interval_steps_;
  const double dt_stable = choose_interval();
  if (coupled()) {
    store_forces(interval, true);
    if (steps > 1) warn_substeps(steps, used, dt_stable);
  }
}

// The next advance: at the next multiple of every (the end of the block); coupled, the rest of
// the block is split into as few nearly equal intervals as the fluid's next stable step spans,
// so that one fluid step spans each (the particles are frozen for the fluid within an
// interval). Below one DEM step, warn_substeps tells.
double FixMovbedFluid::choose_interval() {
  const long long now = update->ntimestep;
  const long long block_end = (now / every_max_ + 1) * every_max_;
  const long long rest = block_end - now;
  if (!coupled()) {
    next_advance_step_ = block_end;
    interval_steps_ = static_cast<int>(rest);
    return 0.0;
  }
  const double dt_fluid = solver_->next_stable_dt();
  const long long fits = std::max(1LL, static_cast<long long>(dt_fluid / update->dt * (1 + 1e-9)));
  const long long count = (rest + fits - 1) / fits;  // intervals left in this block
  interval_steps_ = static_cast<int>((rest + count - 1) / count);
  next_advance_step_ = now + interval_steps_;
  if (interval_steps_ < every_max_) ++shortened_;
  if (rest < every_max_) return dt_fluid;  // within a block: report changes at block starts
  if (count != block_intervals_ && comm->me == 0 && changes_printed_ < 10) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "fix movbed/fluid: coupling interval %d DEM steps (%.3g s, %lld per 'every "
                  "%d') from step %lld: the fluid's stable step is %.3g s%s\n",
                  interval_steps_, interval_steps_ * update->dt, count, every_max_, now, dt_fluid,
                  ++changes_printed_ == 10 ? " (further changes not printed)" : "");
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
  }
  block_intervals_ = static_cast<int>(count);
  return dt_fluid;
}

// The particles are frozen for the fluid during an interval; with several fluid steps in it the
// forcing keeps pulling the covered faces towards a velocity the particles no longer have, and
// light or sub-cell particles oscillate and blow up (docs/theory/coupling.md, "Time stepping").
void FixMovbedFluid::warn_substeps(int steps, int interval, double dt) {
  if (warned_substeps_ || comm->me != 0) return;
  warned_substeps_ = true;
  char advice[160];
  if (interval == 1)
    std::snprintf(advice, sizeof advice,
                  "the interval is one DEM step already: lower the timestep to %.3g s or less", dt);
  else
    std::snprintf(advice, sizeof advice,
                  "the interval follows the fluid's stable step, which fell within this one");
  char line[640];
  std::snprintf(
      line, sizeof line,
      "fix movbed/fluid: the fluid needed %d steps (stable step %.3g s) for the coupling "
      "interval of %.3g s (%d DEM steps): the particles stay frozen over several fluid steps, "
      "which makes light or sub-cell particles oscillate and blow up (a 30 mm gravel "
      "rod in cases/channel did at 2 steps per interval); %s (docs/theory/coupling.md)",
      steps, dt, interval * update->dt, interval, advice);
  error->warning(FLERR, line);
}

void FixMovbedFluid::progress_line(const fluid::StepReport& r) {
  if (comm->me != 0) return;
  const fluid::State& st = solver_->state();
  // the whole loop (DEM, coupling, fluid, output) of this run so far, per simulated second
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
  const double done = static_cast<double>(update->ntimestep - run_first_step_) * update->dt;
  const double per_s = done > 0 ? wall / done : 0.0;
  const double eta = per_s * static_cast<double>(update->laststep - update->ntimestep) * update->dt;
  char line[512];
  std::snprintf(line, sizeof line,
                "fluid step %lld t %.6g s dt %.3g s CFL %.3f p-iter %d res %.1e water %.8g m^3 "
                "(balance %+.1e) %.3g ms/step, run %.0f s per simulated s, ETA %.0f s\n",
                static_cast<long long>(st.step), st.time, r.dt, r.courant, r.iterations, r.residual,
                water_volume_, relative_balance(),
                1e3 * wall_in_fluid_ / std::max<std::int64_t>(steps_timed_, 1), per_s, eta);
  if (screen) std::fputs(line, screen);
  if (logfile) std::fputs(line, logfile);
}

void FixMovbedFluid::write_output() {
  char name[64];
  std::snprintf(name, sizeof name, "_%010lld.h5", static_cast<long long>(update->ntimestep));
  const std::string path = settings_.output_prefix + name;
  try {
    fluid::io::write_fields(path, *solver_);
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  const std::size_t slash = path.find_last_of('/');
  outputs_.emplace_back(slash == std::string::npos ? path : path.substr(slash + 1),
                        solver_->state().time);
  if (comm->me != 0) return;
  try {  // rank 0 alone: error->one, not error->all
    fluid::io::write_xdmf(settings_.output_prefix + ".xdmf", solver_->geometry().grid, outputs_);
  } catch (const std::runtime_error& e) {
    error->one(FLERR, (std::string("fix movbed/fluid: ") + e.what()).c_str());
  }
}

// Cost summary of the run: per cell-step, the share of each stage, halo traffic.
void FixMovbedFluid::post_run() {
  if (!solver_) return;
  const fluid::StageTimes t = solver_->times();
  const double total = std::max(t.total(), 1e-300);
  std::int64_t messages = 0, bytes = 0;
  for (const auto& [name, c] : solver_->comm().counters()) messages += c.messages, bytes += c.bytes;
  messages = solver_->comm().sum(messages);
  bytes = solver_->comm().sum(bytes);
  if (comm->me != 0) return;
  const double cells = static_cast<double>(solver_->geometry().grid.cell_count());
  const auto steps = static_cast<double>(std::max<std::int64_t>(steps_timed_, 1));
  const fluid::SolveCounts& n = solver_->solve_counts();
  const auto mean_of = [](std::int64_t iterations, std::int64_t solves) {
    return solves > 0 ? static_cast<double>(iterations) / static_cast<double>(solves) : 0.0;
  };
  char line[1024];
  std::snprintf(line, sizeof line,
                "fix movbed/fluid: %lld fluid steps, %.4g s in the fluid, %.4g us per cell-step; "
                "shares: vof %.1f%%, sgs %.1f%%, mixture %.1f%%, pressure setup %.1f%%, momentum "
                "%.1f%%, forcing %.1f%%, pressure solve %.1f%%, projection %.1f%%, checks %.1f%%, "
                "halo exchange %.1f%%, reductions %.1f%%; halo %lld messages, %.4g MB; %.3g "
                "pressure solves per step, %.3g PCG iterations per solve (%.3g in the last "
                "stage's)\n",
                static_cast<long long>(steps_timed_), wall_in_fluid_,
                1e6 * wall_in_fluid_ / (steps * cells), 100 * t.vof / total, 100 * t.sgs / total,
                100 * t.mixture / total, 100 * t.pressure_setup / total, 100 * t.momentum / total,
                100 * t.forcing / total, 100 * t.pressure_solve / total, 100 * t.projection / total,
                100 * t.check / total, 100 * t.halo / total, 100 * t.reductions / total,
                static_cast<long long>(messages), bytes / 1e6,
                static_cast<double>(n.solves) / steps, mean_of(n.iterations, n.solves),
                mean_of(n.last_stage_iterations, n.last_stage_solves));
  if (screen) std::fputs(line, screen);
  if (logfile) std::fputs(line, logfile);
  if (coupled() && intervals_ > 0) {
    const double per = 1e6 / static_cast<double>(intervals_);
    std::snprintf(line, sizeof line,
                  "fix movbed/fluid: coupling, %lld intervals (%lld shorter than every %d): solid "
                  "fraction %.4g ms, covered faces %.4g ms, sphere forces %.4g ms per interval "
                  "(%.3g us per cell, %zu spheres and %zu covered faces on rank 0)\n",
                  static_cast<long long>(intervals_), shortened_, every_max_,
                  1e-3 * per * coupling_wall_[0], 1e-3 * per * coupling_wall_[1],
                  1e-3 * per * coupling_wall_[2], per * coupling_wall_[0] / cells, spheres_.size(),
                  covered_.size());
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
  }
  const fluid::WaterBudget& b = solver_->water_budget();
  std::snprintf(line, sizeof line,
                "fix movbed/fluid: water volume %.15g m^3, at setup %.15g m^3, inflow %.6g m^3, "
                "outflow %.6g m^3, balance error %.3e m^3 (relative %.3e)\n",
                water_volume_, b.initial, b.inflow, b.outflow, water_volume_ - b.expected(),
                relative_balance());
  if (screen) std::fputs(line, screen);
  if (logfile) std::fputs(line, logfile);
}

// Water volume minus its budget (initial + inflow - outflow), relative to the largest of them.
double FixMovbedFluid::relative_balance() const {
  const fluid::WaterBudget& b = solver_->water_budget();
  const double scale = std::max({b.initial, b.inflow, b.outflow});
  return scale > 0 ? (water_volume_ - b.expected()) / scale : 0.0;
}

double FixMovbedFluid::compute_vector(int i) {
  switch (i) {
    case 0:
      return solver_ ? solver_->state().time : 0.0;
    case 1:
      return last_.dt;
    case 2:
      return last_.courant;
    case 3:
      return last_.iterations;
    case 4:
      return last_.residual;
    case 5:
      return water_volume_;
    case 6:
      return solver_ ? solver_->water_budget().inflow : 0.0;
    case 7:
      return solver_ ? solver_->water_budget().outflow : 0.0;
    case 8:
      return solver_ ? water_volume_ - solver_->water_budget().expected() : 0.0;
    case 9:
    case 10:
    case 11:
      return fluid_force_total()[i - 9];
    case 12:
    case 13:
    case 14:
      return solver_ ? fluid_momentum()[i - 12] : 0.0;
    case 15:
      return solver_ ? solver_->max_velocity() : 0.0;
    default:
      return 0.0;
  }
}

}  // namespace movbed::styles
