// The fluid time step as an ordered list of stages (the list and equations are in solver.h).
#include "movbed/fluid/solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "../bc/boundary.h"
#include "../kernels/kernels.h"

namespace movbed::fluid {

struct Solver::Work {
  Field rho, mu_eff, div, phi, f_c, flux;
  std::array<Field, 3> beta, mu_edge, u0, rhs;
  std::array<Field, 3> p_accel;  // -beta grad p of the step's start (projections 1)
  std::vector<double> row_sums;  // per-row partial sums (the VOF's clipped volume)
  explicit Work(const Index3& n)
      : rho(n, kHalo),
        mu_eff(n, kHalo),
        div(n, kHalo),
        phi(n, kHalo),
        f_c(n, kHalo),
        flux(n, kHalo) {
    for (int a = 0; a < 3; ++a)
      beta[a] = Field(n, kHalo, 0.0), mu_edge[a] = Field(n, kHalo, 0.0), u0[a] = Field(n, kHalo),
      rhs[a] = Field(n, kHalo), p_accel[a] = Field(n, kHalo, 0.0);
  }
};

namespace {
// The default dt_min as a fraction of the first stable step of the run.
constexpr double kDtMinFraction = 1e-6;

// The explicit-diffusion step limit with `projections 1`, as a fraction of Euler's: the
// unprojected stages are less stable. NOTE: measured on the Re 100 cavity at 64^2 (viscous
// step limit 6.1 ms): 5.56 ms steps (0.91 of Euler's limit) blew up after 287 steps, 5.0 ms
// (0.82) ran to steady state; 0.8 keeps a margin.
constexpr double kViscousLimitOneProjection = 0.8;

std::array<bool, 3> periodic_axes(const Params& p) {
  return {p.periodic(0), p.periodic(1), p.periodic(2)};
}
}  // namespace

Solver::Solver(MPI_Comm comm, const Grid& grid, const Decomposition& decomposition,
               const Params& params)
    : params_(params) {
  params_.check();
  halo_ = std::make_unique<HaloExchange>(comm, decomposition, periodic_axes(params_));
  halo_->time_on(&clock_);
  geometry_ = BlockGeometry(grid, decomposition.block(halo_->coords()), params_);
  state_ = State(geometry_.n);
  work_ = std::make_unique<Work>(geometry_.n);
  pressure_ = std::make_unique<PressureSolver>(halo_->comm(), grid, geometry_.block, params_);
}

Solver::~Solver() = default;

// Ghosts and boundary faces of u. Before a projection the outflow is balanced against the
// inflow (and the ghosts exchanged once more, since balancing rescales the boundary faces);
// after one, open faces keep the projected normal velocity.
void Solver::fill_velocity(std::array<Field, 3>& u, bool projected) {
  halo_->exchange("velocity", u);
  bc::apply_velocity(geometry_, params_, u, projected);
  if (!projected && balance_outflow(u)) halo_->exchange("velocity", u);
}

void Solver::update_mixture() {
  Work& w = *work_;
  {
    StageClock::Scope timer(&clock_, times_.mixture);
    kernels::mixture(params_, state_.f, state_.nu_t, w.rho, w.mu_eff);
    kernels::edge_viscosity(geometry_, w.mu_eff, w.mu_edge);
    kernels::face_beta(geometry_, w.rho, w.beta);
  }
  StageClock::Scope timer(&clock_, times_.pressure_setup);
  pressure_->set_coefficients(w.beta);
  matrix_ready_ = true;
}

void Solver::initialise(bool project_velocity) {
  if (params_.vof == VofScheme::none) state_.f.fill(1.0);
  const bool vof = params_.vof != VofScheme::none;
  for (Field* q : {&state_.f, &state_.alpha_s, &state_.nu_t}) {
    halo_->exchange("scalar", *q);
    bc::apply_scalar(geometry_, params_, *q,
                     q == &state_.f && vof ? bc::ScalarGhosts::water : bc::ScalarGhosts::mirror);
  }
  budget_ = WaterBudget{};
  budget_.initial = water_volume();
  dt_min_ = 0;
  update_mixture();
  fill_velocity(state_.u, !project_velocity);  // a restart holds a projected field
  if (!project_velocity) {
    // the pressure ghosts as a projection leaves them (the forcing's pressure estimate reads them)
    halo_->exchange("pressure", state_.p);
    bc::apply_pressure(geometry_, params_, state_.p);
    return;
  }
  project(state_.u, 0.0);
  fill_velocity(state_.u, true);
  // the pressure of this state: div(beta grad p) = div(u + L(u)), a projection of one unit step
  Work& w = *work_;
  momentum_rhs(state_.u, w.rhs);
  for (int a = 0; a < 3; ++a) {
    w.u0[a] = state_.u[a];
    if (!geometry_.active[a]) continue;
    for_each(w.u0[a], geometry_.face_lo(a), geometry_.face_hi(a),
             [&](int, int, int, std::ptrdiff_t c) { w.u0[a][c] += w.rhs[a][c]; });
  }
  fill_velocity(w.u0);
  project(w.u0, 1.0);
}

void Solver::solid_momentum(const SolidFaces& s, std::vector<double>& out) const {
  const Work& w = *work_;
  const double dV = geometry_.cell_volume();
  out.resize(s.size());
  for (std::size_t q = 0; q < s.size(); ++q)
    out[q] = s.alpha[q] * state_.u[s.axis[q]][s.index[q]] / w.beta[s.axis[q]][s.index[q]] * dV;
}

void Solver::solid_force(SolidFaces& s) {
  Work& w = *work_;
  momentum_rhs(state_.u, w.rhs);
  kernels::solid_force_density(geometry_, state_.p, w.rhs, w.beta, params_.gravity, state_.accel,
                               s);
}

SolveStats Solver::project(std::array<Field, 3>& u, double weight_dt, double tolerance) {
  Work& w = *work_;
  {
    StageClock::Scope timer(&clock_, times_.projection);
    kernels::divergence(geometry_, u, w.div);
    check_divergence(w.div);
    if (pressure_->singular()) {  // pure Neumann: remove the (round-off) mean of the source
      double sum = 0;
      for_each(w.div, {0, 0, 0}, geometry_.n,
               [&](int, int, int, std::ptrdiff_t c) { sum += w.div[c]; });
      const double mean = halo_->sum(sum) / static_cast<double>(geometry_.grid.cell_count());
      for_each(w.div, {0, 0, 0}, geometry_.n,
               [&](int, int, int, std::ptrdiff_t c) { w.div[c] -= mean; });
    }
    for (std::size_t c = 0; c < w.phi.size(); ++c) w.phi.data()[c] = weight_dt * state_.p.data()[c];
  }
  SolveStats stats;
  {
    StageClock::Scope timer(&clock_, times_.pressure_solve);
    stats = pressure_->solve(w.div, w.phi, tolerance);
  }
  StageClock::Scope timer(&clock_, times_.projection);
  halo_->exchange("pressure", w.phi);
  bc::apply_pressure(geometry_, params_, w.phi);
  subtract_gradient(w.phi, u);
  if (weight_dt > 0)
    for (std::size_t c = 0; c < w.phi.size(); ++c) state_.p.data()[c] = w.phi.data()[c] / weight_dt;
  return stats;
}

// u -= beta grad phi on the faces a projection corrects: the interior ones and those of an
// atmosphere face (phi = 0 there). phi's ghosts must be filled.
void Solver::subtract_gradient(const Field& phi, std::array<Field, 3>& u) {
  std::array<Index3, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = geometry_.face_lo(a);
    hi[a] = geometry_.face_hi(a);
    const bool open_lo = params_.boundary[face_id(a, 0)].kind == BoundaryKind::atmosphere;
    const bool open_hi = params_.boundary[face_id(a, 1)].kind == BoundaryKind::atmosphere;
    if (geometry_.physical[a][0] && open_lo) lo[a][a] = 0;
    if (geometry_.physical[a][1] && open_hi) hi[a][a] = geometry_.n[a] + 1;
  }
  kernels::subtract_gradient(geometry_, phi, work_->beta, lo, hi, u);
}

// The pressure acceleration -beta grad p of the step's start, with the beta p was solved with
// (projections 1): called before the step's mixture changes beta.
void Solver::save_pressure_acceleration() {
  Work& w = *work_;
  StageClock::Scope timer(&clock_, times_.projection);
  for (int a = 0; a < 3; ++a)
    if (geometry_.active[a]) w.p_accel[a].fill(0.0);
  subtract_gradient(state_.p, w.p_accel);
}

void Solver::momentum_rhs(std::array<Field, 3>& u, std::array<Field, 3>& rhs) {
  kernels::momentum_rate(geometry_, params_, u, work_->mu_eff, work_->mu_edge, work_->beta,
                         state_.accel, rhs);
}

int Solver::advect_vof(double dt, double& clipped) {
  const double courant = halo_->max(kernels::max_axis_courant(geometry_, state_.u, dt));
  const int substeps = std::max(1, static_cast<int>(std::ceil(courant / 0.5 - 1e-12)));
  const double h = dt / substeps;
  Work& w = *work_;
  kernels::VofVolumes local;
  // what enters through an atmosphere face is air (bc::ScalarGhosts::transport)
  bc::apply_scalar(geometry_, params_, state_.f, bc::ScalarGhosts::transport);
  for (int sub = 0; sub < substeps; ++sub) {
    for (std::size_t c = 0; c < w.f_c.size(); ++c)
      w.f_c.data()[c] = state_.f.data()[c] > 0.5 ? 1.0 : 0.0;
    const bool forward = (state_.step + sub) % 2 == 0;  // alternate x-y-z and z-y-x
    for (int q = 0; q < 3; ++q) {
      const int a = forward ? q : 2 - q;
      if (!geometry_.active[a]) continue;
      local += kernels::vof_sweep(geometry_, params_.vof, params_.thinc_beta, a, state_.u[a], h,
                                  w.f_c, state_.f, w.flux, w.row_sums);
      halo_->exchange("vof", state_.f);
      bc::apply_scalar(geometry_, params_, state_.f, bc::ScalarGhosts::transport);
    }
  }
  bc::apply_scalar(geometry_, params_, state_.f, bc::ScalarGhosts::water);  // for the mixture
  double volumes[3] = {local.clipped, local.inflow, local.outflow};
  halo_->sum(volumes, 3);
  const double v = geometry_.cell_volume();
  clipped = volumes[0] * v;
  budget_.clipped += clipped;
  budget_.inflow += volumes[1] * v;
  budget_.outflow += volumes[2] * v;
  return substeps;
}

double Solver::viscous_limit() const {
  return params_.projections == 1 ? kViscousLimitOneProjection : 1.0;
}

double Solver::stable_dt() {
  StageClock::Scope timer(&clock_, times_.check);
  dt_previous_ = next_stable_dt();  // the growth limit applies to stable steps, not shortened ones
  return dt_previous_;
}

double Solver::next_stable_dt() {
  // the boundaries' own speeds (lid, inflow) count from the first step on
  double boundary = 0;
  for (int face = 0; face < 6; ++face) {
    const BoundaryFace& b = params_.boundary[face];
    double speed = b.kind == BoundaryKind::inflow
                       ? std::fabs(bc::inflow_speed(geometry_, params_, face))
                       : 0.0;
    if (b.kind == BoundaryKind::wall)
      speed = std::sqrt(b.wall_velocity[0] * b.wall_velocity[0] +
                        b.wall_velocity[1] * b.wall_velocity[1] +
                        b.wall_velocity[2] * b.wall_velocity[2]);
    for (int a = 0; a < 3; ++a)
      if (geometry_.active[a]) boundary = std::max(boundary, speed / geometry_.grid.spacing[a]);
  }
  const double adv = std::max(halo_->max(kernels::advective_rate(geometry_, state_.u)), boundary);
  const double visc =
      halo_->max(kernels::viscous_rate(geometry_, work_->mu_eff, work_->mu_edge, work_->beta));
  double dt = params_.dt_max;
  if (adv > 0) dt = std::min(dt, params_.cfl / adv);
  // the explicit-diffusion limit of Euler; SSP-RK3 reaches 2.51 on the negative real axis, but
  // 1.2 times this limit let a steady cavity drift (advection adds imaginary parts)
  if (visc > 0) dt = std::min(dt, viscous_limit() / visc);
  double h_min = INFINITY, g = 0;
  for (int a = 0; a < 3; ++a)
    if (geometry_.active[a]) h_min = std::min(h_min, geometry_.grid.spacing[a]);
  for (double ga : params_.gravity) g += ga * ga;
  if (g > 0) dt = std::min(dt, params_.cfl * std::sqrt(h_min / std::sqrt(g)));
  if (dt_previous_ > 0) dt = std::min(dt, 1.2 * dt_previous_);
  return dt;
}

// A stable step that is not finite or below dt_min stops the run, naming the limit that
// collapsed.
void Solver::check_time_step(double dt) {
  StageClock::Scope timer(&clock_, times_.check);
  if (dt_min_ == 0 && std::isfinite(dt) && dt > 0)
    dt_min_ = params_.dt_min > 0 ? params_.dt_min : kDtMinFraction * dt;
  if (std::isfinite(dt) && dt >= dt_min_ && dt > 0) return;
  // name the limit that collapsed: the fastest cell, the viscosity, or gravity
  Index3 where{};
  const double adv_local = kernels::advective_rate(geometry_, state_.u, &where);
  const double adv = halo_->max(adv_local);
  const double visc =
      halo_->max(kernels::viscous_rate(geometry_, work_->mu_eff, work_->mu_edge, work_->beta));
  double g = 0;
  for (double ga : params_.gravity) g += ga * ga;
  std::ostringstream message;
  message << "fluid: the time step collapsed to " << dt << " s before step " << state_.step + 1
          << " (t = " << state_.time << " s; dt_min " << dt_min_ << " s"
          << (params_.dt_min > 0 ? "" : ", 1e-6 of the first step") << "): ";
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const double by_adv = adv > 0 ? params_.cfl / adv : kNone;
  const double by_visc = visc > 0 ? viscous_limit() / visc : kNone;
  bool mine = halo_->rank() == 0;
  if (by_adv <= by_visc && adv > 0) {
    const Real3 x = geometry_.centre(where[0], where[1], where[2]);
    message << "advective rate " << adv << " 1/s in cell (" << geometry_.block.lo[0] + where[0]
            << ", " << geometry_.block.lo[1] + where[1] << ", " << geometry_.block.lo[2] + where[2]
            << ") at (" << x[0] << ", " << x[1] << ", " << x[2]
            << ") m, field u: the flow is blowing up";
    mine = !(adv_local < adv);
  } else if (by_visc < kNone) {
    message << "viscous rate " << visc << " 1/s (explicit diffusion): mu_eff/rho is too large "
            << "for the grid (check mu_water, mu_air, rho_air, cs)";
  } else {
    message << "gravity " << std::sqrt(g) << " m/s^2 (limit cfl sqrt(dx/|g|)), field u";
  }
  stop_if(mine, message);
  throw FluidError(message.str());  // unreachable unless no rank named it
}

StepReport Solver::step(double dt) {
  StepReport report;
  report.dt = dt;
  {
    StageClock::Scope timer(&clock_, times_.check);
    report.courant = dt * halo_->max(kernels::advective_rate(geometry_, state_.u));
  }
  if (params_.projections == 1) save_pressure_acceleration();
  // 1. vof
  if (params_.vof != VofScheme::none) {
    StageClock::Scope timer(&clock_, times_.vof);
    report.vof_substeps = advect_vof(dt, report.clipped);
  }
  // 2. sgs
  if (params_.les == LesModel::smagorinsky) {
    StageClock::Scope timer(&clock_, times_.sgs);
    kernels::smagorinsky(geometry_, params_, state_.u, state_.nu_t);
    halo_->exchange("scalar", state_.nu_t);
    bc::apply_scalar(geometry_, params_, state_.nu_t);
  }
  // 3. mixture (the matrix only changes with rho)
  if (!matrix_ready_ || params_.vof != VofScheme::none) {
    update_mixture();
  } else {
    StageClock::Scope timer(&clock_, times_.mixture);
    kernels::mixture(params_, state_.f, state_.nu_t, work_->rho, work_->mu_eff);
    kernels::edge_viscosity(geometry_, work_->mu_eff, work_->mu_edge);
  }
  // 4-5. momentum in three SSP-RK3 stages, each forced where particles cover it and projected
  Work& w = *work_;
  std::array<Field, 3>& u = state_.u;
  const double dV = geometry_.cell_volume();
  if (solids_) {
    StageClock::Scope timer(&clock_, times_.forcing);
    kernels::add_solid_momentum(u, w.beta, dV, -1.0, *solids_);
    kernels::subtract_solid_body_force(params_.gravity, state_.accel, w.beta, dV, dt, *solids_);
  }
  for (int a = 0; a < 3; ++a) w.u0[a] = u[a];
  static constexpr double kOld[3] = {0.0, 0.75, 1.0 / 3.0}, kNew[3] = {1.0, 0.25, 2.0 / 3.0};
  for (int s = 0; s < 3; ++s) {
    std::optional<StageClock::Scope> momentum_timer(std::in_place, &clock_, times_.momentum);
    momentum_rhs(u, w.rhs);
    // NOTE: with `projections 1` the first two stages are not projected: the pressure
    // acceleration of the step's start stands in for theirs, and the last projection removes
    // any gradient part they leave (docs/theory/fluid.md, "Time"). It is -beta^n grad p^n, not
    // -beta^{n+1} grad p^n: after the VOF stage an interface cell that turned to air would get
    // the water's pressure gradient times the air's 1/rho (the dam break blew up at cfl 1).
    // It enters before the boundary fill, so that an open face extrapolates the balanced
    // interior (filled after, a still tank's top face kept dt g and the water moved).
    const bool projected = s == 2 || params_.projections == 3;
    for (int a = 0; a < 3; ++a) {
      if (!geometry_.active[a]) continue;
      const Index3 lo = geometry_.face_lo(a), hi = geometry_.face_hi(a);
      if (projected) {
        for_each_parallel(u[a], lo, hi, geometry_.threads, [&](int, int, int, std::ptrdiff_t c) {
          u[a][c] = kOld[s] * w.u0[a][c] + kNew[s] * (u[a][c] + dt * w.rhs[a][c]);
        });
      } else {
        for_each_parallel(u[a], lo, hi, geometry_.threads, [&](int, int, int, std::ptrdiff_t c) {
          u[a][c] =
              kOld[s] * w.u0[a][c] + kNew[s] * (u[a][c] + dt * (w.rhs[a][c] + w.p_accel[a][c]));
        });
      }
    }
    fill_velocity(u);
    check_velocity(s);
    momentum_timer.reset();
    // 4b. forcing, once per step on the last stage's prediction (Kajishima et al. 2001): forcing
    // every stage as well made the effective particle too large, more so the more fluid steps
    // per unit time (docs/theory/coupling.md, "Where the forcing acts"). Its increment enters
    // u^{n+1} with weight 1, so all of the exchanged momentum is booked here.
    if (solids_ && s == 2) {
      StageClock::Scope timer(&clock_, times_.forcing);
      kernels::apply_direct_forcing(geometry_, state_.p, w.beta, kNew[s] * dt, 1.0, *solids_, u);
      fill_velocity(u);
    }
    if (!projected) continue;
    // NOTE: the first two stages only feed the next right-hand side, the last one sets div u;
    // a looser stage_tolerance (1e-4) leaves the Taylor-Green errors of fluid.taylor_green
    // unchanged to three digits and saves pressure iterations.
    const double tol =
        s < 2 ? std::max(params_.tolerance, params_.stage_tolerance) : params_.tolerance;
    const SolveStats stats = project(u, kNew[s] * dt, tol);
    fill_velocity(u, true);
    report.iterations += stats.iterations;
    ++solve_counts_.solves;
    solve_counts_.iterations += stats.iterations;
    if (s == 2) {  // the solve that sets div u
      ++solve_counts_.last_stage_solves;
      solve_counts_.last_stage_iterations += stats.iterations;
      report.residual = stats.residual;
      check_pressure(stats);
    }
  }
  if (solids_) {
    StageClock::Scope timer(&clock_, times_.forcing);
    kernels::add_solid_momentum(u, w.beta, dV, 1.0, *solids_);
  }
  state_.time += dt;
  ++state_.step;
  // 6. check
  StageClock::Scope timer(&clock_, times_.check);
  check_state(report);
  return report;
}

StepReport Solver::advance_to(double t_end, const std::function<void(const StepReport&)>& on_step) {
  StepReport last;
  while (state_.time < t_end - 1e-12 * std::fabs(t_end)) {
    double dt = stable_dt();
    check_time_step(dt);
    const double left = t_end - state_.time;
    if (dt >= left * (1 - 1e-9))  // lands on t_end (also when dt_max is the interval itself)
      dt = left;
    else if (dt > 0.5 * left)
      dt = 0.5 * left;  // avoid a sliver of a last step
    last = step(dt);
    if (on_step) on_step(last);
  }
  return last;
}

StageTimes Solver::times() const {
  StageTimes t = times_;
  t.halo = halo_->exchange_seconds();
  t.reductions = halo_->reduction_seconds();
  return t;
}

Real3 Solver::momentum(const SolidFaces* solids) {
  const Work& w = *work_;
  const double dV = geometry_.cell_volume();
  double m[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a)
    if (geometry_.active[a])
      for_each(state_.u[a], geometry_.face_lo(a), geometry_.face_hi(a),
               [&](int, int, int, std::ptrdiff_t c) { m[a] += state_.u[a][c] / w.beta[a][c]; });
  if (solids)
    for (std::size_t q = 0; q < solids->size(); ++q) {
      const int a = solids->axis[q];
      const std::ptrdiff_t c = solids->index[q];
      m[a] -= solids->alpha[q] * state_.u[a][c] / w.beta[a][c];
    }
  halo_->sum(m, 3);
  return {m[0] * dV, m[1] * dV, m[2] * dV};
}

double Solver::max_velocity() {
  double m = 0;
  for (int a = 0; a < 3; ++a)
    if (geometry_.active[a])
      for_each(state_.u[a], {0, 0, 0}, geometry_.n, [&](int, int, int, std::ptrdiff_t c) {
        m = std::max(m, std::fabs(state_.u[a][c]));
      });
  return halo_->max(m);
}

double Solver::water_volume() {
  double sum = 0;
  for_each(state_.f, {0, 0, 0}, geometry_.n,
           [&](int, int, int, std::ptrdiff_t c) { sum += state_.f[c]; });
  return halo_->sum(sum) * geometry_.cell_volume();
}

}  // namespace movbed::fluid
