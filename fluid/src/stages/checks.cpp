// Stage 6 of the step (stop with step, cell and field on NaN, a Courant explosion, a water
// volume that leaves its budget, a collapsing time step, a non-finite pressure right-hand side)
// and the outflow balance of the boundary conditions.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "../kernels/kernels.h"
#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

// Relative departure of the water volume from its budget that stops the run: far above
// round-off and the divergence left by the pressure tolerance over millions of steps, far
// below any water that a boundary or an unbounded sweep creates.
constexpr double kBalanceTolerance = 1e-6;

}  // namespace

bool Solver::find_non_finite(int fields, const char* when, std::ostringstream& message) {
  static const char* const kNames[5] = {"u_x", "u_y", "u_z", "p", "f"};
  const Field* all[5] = {&state_.u[0], &state_.u[1], &state_.u[2], &state_.p, &state_.f};
  bool bad = false;
  for (int q = 0; q < fields && !bad; ++q) {
    // the threaded scan finds whether; the serial one below, only then, where
    if (!any_non_finite(*all[q], {0, 0, 0}, geometry_.n, geometry_.threads)) continue;
    for_each(*all[q], {0, 0, 0}, geometry_.n, [&](int i, int j, int k, std::ptrdiff_t c) {
      if (bad || std::isfinite((*all[q])[c])) return;
      const Real3 x = geometry_.centre(i, j, k);
      message << "fluid: non-finite " << kNames[q] << " " << when << " step " << state_.step + 1
              << " (t = " << state_.time << " s) in cell (" << geometry_.block.lo[0] + i << ", "
              << geometry_.block.lo[1] + j << ", " << geometry_.block.lo[2] + k << ") at (" << x[0]
              << ", " << x[1] << ", " << x[2] << ") m";
      bad = true;
    });
  }
  return bad;
}

void Solver::stop_if(bool bad, const std::ostringstream& message) {
  const double first = halo_->min(bad ? halo_->rank() : 1e300);
  if (first < 1e300) throw FluidError(halo_->broadcast(message.str(), static_cast<int>(first)));
}

void Solver::check_velocity(int stage) {
  StageClock::Scope timer(&clock_, times_.check);
  std::ostringstream message;
  const std::string when = "in RK stage " + std::to_string(stage + 1) + " (before projection) of";
  stop_if(find_non_finite(3, when.c_str(), message), message);
}

void Solver::check_pressure(const SolveStats& stats) {
  StageClock::Scope timer(&clock_, times_.check);
  if (stats.residual <= params_.tolerance) return;  // the same numbers on every rank
  std::ostringstream message;
  message << "fluid: the pressure solve of step " << state_.step + 1 << " stopped at relative "
          << "residual " << stats.residual << " after " << stats.iterations
          << " iterations (tolerance " << params_.tolerance << ", dt " << dt_previous_
          << " s, largest advective rate "
          << halo_->max(kernels::advective_rate(geometry_, state_.u)) << " 1/s); raise "
          << "max_iterations or tolerance, or lower cfl";
  throw FluidError(message.str());
}

void Solver::check_divergence(const Field& div) {
  StageClock::Scope timer(&clock_, times_.check);
  std::ostringstream message;
  bool bad = false;
  // the threaded scan finds whether; the serial one below, only then, where
  if (any_non_finite(div, {0, 0, 0}, geometry_.n, geometry_.threads))
    for_each(div, {0, 0, 0}, geometry_.n, [&](int i, int j, int k, std::ptrdiff_t c) {
      if (bad || std::isfinite(div[c])) return;
      const Real3 x = geometry_.centre(i, j, k);
      message << "fluid: non-finite right-hand side of the pressure solve (div u* = " << div[c]
              << ") in step " << state_.step + 1 << " (t = " << state_.time << " s) in cell ("
              << geometry_.block.lo[0] + i << ", " << geometry_.block.lo[1] + j << ", "
              << geometry_.block.lo[2] + k << ") at (" << x[0] << ", " << x[1] << ", " << x[2]
              << ") m, field u: the velocity overflowed; the flow is blowing up";
      bad = true;
    });
  stop_if(bad, message);
}

void Solver::check_state(StepReport& report) {
  std::ostringstream message;
  bool bad = find_non_finite(5, "at the end of", message);
  if (!bad) {
    const double courant = report.dt * kernels::advective_rate(geometry_, state_.u);
    // NOTE: the step was taken at Courant number cfl with u^n; an explosion is u growing so
    // fast that the same step would now exceed twice that (and 1).
    const double limit = std::max(1.0, 2.0 * params_.cfl);
    if (!(courant <= limit)) {
      Index3 where{};
      kernels::advective_rate(geometry_, state_.u, &where);
      const Real3 x = geometry_.centre(where[0], where[1], where[2]);
      message << "fluid: Courant number " << courant << " > " << limit << " after step "
              << state_.step << " (dt = " << report.dt << " s) in cell ("
              << geometry_.block.lo[0] + where[0] << ", " << geometry_.block.lo[1] + where[1]
              << ", " << geometry_.block.lo[2] + where[2] << ") at (" << x[0] << ", " << x[1]
              << ", " << x[2] << ") m, field u: the flow is blowing up; lower cfl or dt_max";
      bad = true;
    }
  }
  stop_if(bad, message);
  if (params_.vof == VofScheme::none) return;
  report.water = water_volume();
  report.balance = report.water - budget_.expected();
  const double scale = std::max({budget_.initial, budget_.inflow, budget_.outflow});
  if (!(std::fabs(report.balance) > kBalanceTolerance * scale)) return;
  const WaterBudget& b = budget_;
  message << "fluid: the water volume left its budget after step " << state_.step
          << " (t = " << state_.time << " s): " << report.water << " m^3 against initial "
          << b.initial << " + inflow " << b.inflow << " - outflow " << b.outflow << " = "
          << b.expected() << " m^3 (relative error " << report.balance / scale << ", limit "
          << kBalanceTolerance << "), field f; "
          << (b.clipped > 0.1 * std::fabs(report.balance)
                  ? "keeping f in [0, 1] clipped " + std::to_string(b.clipped) +
                        " m^3: the VOF advection is unstable"
                  : std::string("the velocity is not divergence free: lower tolerance"));
  throw FluidError(message.str());
}

bool Solver::balance_outflow(std::array<Field, 3>& u) {
  bool outflow = false, open = false;
  for (const BoundaryFace& b : params_.boundary) {
    outflow = outflow || b.kind == BoundaryKind::outflow;
    open = open || b.kind == BoundaryKind::atmosphere;
  }
  if (!outflow || open) return false;
  // inflow and outflow volume fluxes through the physical faces, m^3/s
  double q_in = 0, q_out = 0, area_out = 0;
  auto each_face = [&](auto&& body) {
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s) {
        if (!geometry_.physical[a][s]) continue;
        const BoundaryKind kind = params_.boundary[face_id(a, s)].kind;
        Index3 lo{0, 0, 0}, hi = geometry_.n;
        lo[a] = s == 0 ? 0 : geometry_.n[a];
        hi[a] = lo[a] + 1;
        const double area = geometry_.cell_volume() / geometry_.grid.spacing[a];
        const double sign = s == 0 ? 1.0 : -1.0;  // into the domain
        for_each(u[a], lo, hi,
                 [&](int, int, int, std::ptrdiff_t c) { body(kind, a, s, c, sign, area); });
      }
  };
  each_face([&](BoundaryKind kind, int a, int, std::ptrdiff_t c, double sign, double area) {
    if (kind == BoundaryKind::inflow) q_in += sign * u[a][c] * area;
    if (kind == BoundaryKind::outflow) q_out -= sign * u[a][c] * area, area_out += area;
  });
  q_in = halo_->sum(q_in);
  q_out = halo_->sum(q_out);
  area_out = halo_->sum(area_out);
  const double scale = q_out > 1e-300 ? q_in / q_out : 0.0;
  const double uniform = q_out > 1e-300 ? 0.0 : q_in / area_out;
  each_face([&](BoundaryKind kind, int a, int s, std::ptrdiff_t c, double sign, double) {
    if (kind != BoundaryKind::outflow) return;
    const double v = scale > 0 ? u[a][c] * scale : -sign * uniform;
    const std::ptrdiff_t sa = u[a].stride(a);
    u[a][c] = v;
    for (int m = 1; m <= (s == 0 ? kHalo : kHalo - 1); ++m) u[a][c + (s == 0 ? -m : m) * sa] = v;
  });
  return true;
}

}  // namespace movbed::fluid
