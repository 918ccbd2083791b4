// Immersed-solid kernels: the direct forcing of covered faces and the momentum they exchange
// (see immersed.h and kernels.h; docs/theory/coupling.md).
#include <algorithm>

#include "kernels.h"

namespace movbed::fluid::kernels {

void add_solid_momentum(const Vec& u, const Vec& beta, double dV, double sign, SolidFaces& s) {
  for (std::size_t q = 0; q < s.size(); ++q) {
    const int a = s.axis[q];
    const std::ptrdiff_t c = s.index[q];
    s.momentum[q] += sign * s.alpha[q] * u[a][c] / beta[a][c] * dV;
  }
}

void subtract_solid_body_force(const Real3& gravity, const Vec& accel, const Vec& beta, double dV,
                               double dt, SolidFaces& s) {
  for (std::size_t q = 0; q < s.size(); ++q) {
    const int a = s.axis[q];
    const std::ptrdiff_t c = s.index[q];
    const double weight = dt * s.alpha[q] * (gravity[a] + accel[a][c]) / beta[a][c] * dV;
    s.momentum[q] -= weight;
    s.body[q] -= weight;
  }
}

void apply_direct_forcing(const BlockGeometry& g, const Field& p, const Vec& beta, double stage_dt,
                          double weight, SolidFaces& s, Vec& u) {
  const double dV = g.cell_volume();
  for (std::size_t q = 0; q < s.size(); ++q) {
    const int a = s.axis[q];
    const std::ptrdiff_t c = s.index[q], sa = p.stride(a);
    const double b = beta[a][c];
    const double predicted = u[a][c] - b * stage_dt * (p[c] - p[c - sa]) / g.grid.spacing[a];
    // the weight of the drive stays at most 1: a face holding a wall cell's solid as well as its
    // own (alpha up to 1.5) is driven to the target, not past it
    const double delta = std::min(s.alpha[q], 1.0) * (s.target[q] - predicted);
    u[a][c] += delta;
    s.momentum[q] -= weight * delta / b * dV;
  }
}

void solid_force_density(const BlockGeometry& g, const Field& p, const Vec& rhs, const Vec& beta,
                         const Real3& gravity, const Vec& accel, SolidFaces& s) {
  const double dV = g.cell_volume();
  for (std::size_t q = 0; q < s.size(); ++q) {
    const int a = s.axis[q];
    const std::ptrdiff_t c = s.index[q], sa = p.stride(a);
    const double rate = rhs[a][c] - gravity[a] - accel[a][c];  // advection and viscous, m/s^2
    const double dp = (p[c] - p[c - sa]) / g.grid.spacing[a];
    s.momentum[q] = s.alpha[q] * (rate / beta[a][c] - dp) * dV;
    // the T -> 0 limit of B_q / T: rho alpha du/dt (at the face) less the weight (at the solid)
    s.body[q] = -s.alpha[q] * (gravity[a] + accel[a][c]) / beta[a][c] * dV;
  }
}

}  // namespace movbed::fluid::kernels
