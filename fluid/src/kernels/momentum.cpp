// Momentum kernels on the MAC grid (see kernels.h): advection, viscous stresses, body force,
// divergence and the projection's gradient correction.
#include <algorithm>
#include <cmath>

#include "kernels.h"

namespace movbed::fluid::kernels {
namespace {

// Face value of the transported quantity between q[p] and q[p + s] for transport velocity v,
// from the upwind value C, the downwind D and the next upstream U: QUICK (Leonard 1979)
// (6 C + 3 D - U) / 8 = C + (C - U) psi(r) / 2 with psi = (1 + 3 r) / 4, r = (D - C) / (C - U);
// tvd: the same psi limited to Sweby's (1984) TVD region, max(0, min(2 r, (1 + 3 r) / 4, 2)).
inline double face_value(const Field& q, std::ptrdiff_t p, std::ptrdiff_t s, double v,
                         MomentumScheme scheme) {
  if (scheme == MomentumScheme::central) return 0.5 * (q[p] + q[p + s]);
  const double c = v >= 0 ? q[p] : q[p + s], d = v >= 0 ? q[p + s] : q[p];
  const double u = v >= 0 ? q[p - s] : q[p + 2 * s];
  if (scheme == MomentumScheme::quick) return 0.125 * (6.0 * c + 3.0 * d - u);
  const double up = c - u, down = d - c;
  if (up * down <= 0.0) return c;  // local extremum: first order
  const double r = down / up;
  return c + 0.5 * up * std::max(0.0, std::min({2.0 * r, 0.25 * (1.0 + 3.0 * r), 2.0}));
}

}  // namespace

void add_advection(const BlockGeometry& g, MomentumScheme scheme, const Vec& u, Vec& rhs) {
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    const Field& ua = u[a];
    const std::ptrdiff_t sa = ua.stride(a);
    for_each(ua, g.face_lo(a), g.face_hi(a), [&](int, int, int, std::ptrdiff_t c) {
      double sum = 0;
      for (int b = 0; b < 3; ++b) {
        if (!g.active[b]) continue;
        const std::ptrdiff_t sb = ua.stride(b);
        double hi, lo;
        if (b == a) {  // fluxes at the cell centres either side of the face
          const double vh = 0.5 * (ua[c] + ua[c + sa]), vl = 0.5 * (ua[c - sa] + ua[c]);
          hi = vh * face_value(ua, c, sa, vh, scheme);
          lo = vl * face_value(ua, c - sa, sa, vl, scheme);
        } else {  // fluxes at the edges above and below along b
          const Field& ub = u[b];
          const double vh = 0.5 * (ub[c + sb] + ub[c + sb - sa]), vl = 0.5 * (ub[c] + ub[c - sa]);
          hi = vh * face_value(ua, c, sb, vh, scheme);
          lo = vl * face_value(ua, c - sb, sb, vl, scheme);
        }
        sum += (hi - lo) / g.grid.spacing[b];
      }
      rhs[a][c] -= sum;
    });
  }
}

void edge_viscosity(const BlockGeometry& g, const Field& mu, Vec& edge) {
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    if (!g.active[a] || !g.active[b]) continue;
    const std::ptrdiff_t sa = mu.stride(a), sb = mu.stride(b);
    const int h = mu.halo();
    const Index3 lo{1 - h, 1 - h, 1 - h}, hi{g.n[0] + h, g.n[1] + h, g.n[2] + h};
    for_each(mu, lo, hi, [&](int, int, int, std::ptrdiff_t e) {
      // harmonic: a zero viscosity gives 0 (1/0 = inf), an air cell keeps the edge air-like
      edge[k][e] =
          4.0 / (1.0 / mu[e] + 1.0 / mu[e - sa] + 1.0 / mu[e - sb] + 1.0 / mu[e - sa - sb]);
    });
  }
}

void add_viscous(const BlockGeometry& g, const Vec& u, const Field& mu, const Vec& edge,
                 const Vec& beta, Vec& rhs) {
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    const Field& ua = u[a];
    const std::ptrdiff_t sa = ua.stride(a);
    const double ha = g.grid.spacing[a];
    for_each(ua, g.face_lo(a), g.face_hi(a), [&](int, int, int, std::ptrdiff_t c) {
      // normal stress 2 mu du_a/dx_a at the cells either side
      double sum = (2.0 * mu[c] * (ua[c + sa] - ua[c]) - 2.0 * mu[c - sa] * (ua[c] - ua[c - sa])) /
                   (ha * ha);
      for (int b = 0; b < 3; ++b) {
        if (b == a || !g.active[b]) continue;
        const Field& ub = u[b];
        const Field& m = edge[3 - a - b];
        const std::ptrdiff_t sb = ua.stride(b);
        const double hb = g.grid.spacing[b];
        // shear stress mu (du_a/dx_b + du_b/dx_a) on the edge at offset e (c or c + sb)
        auto tau = [&](std::ptrdiff_t e) {
          return m[e] * ((ua[e] - ua[e - sb]) / hb + (ub[e] - ub[e - sa]) / ha);
        };
        sum += (tau(c + sb) - tau(c)) / hb;
      }
      rhs[a][c] += beta[a][c] * sum;
    });
  }
}

void add_body_force(const BlockGeometry& g, const Real3& gravity, const Real3& pressure_gradient,
                    const Vec& beta, const Vec& accel, Vec& rhs) {
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    const double ga = gravity[a], pa = pressure_gradient[a];
    for_each(rhs[a], g.face_lo(a), g.face_hi(a), [&](int, int, int, std::ptrdiff_t c) {
      rhs[a][c] += ga - beta[a][c] * pa + accel[a][c];
    });
  }
}

void divergence(const BlockGeometry& g, const Vec& u, Field& div) {
  for_each(div, {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) {
    double d = 0;
    for (int a = 0; a < 3; ++a)
      if (g.active[a]) d += (u[a][c + u[a].stride(a)] - u[a][c]) / g.grid.spacing[a];
    div[c] = d;
  });
}

void subtract_gradient(const BlockGeometry& g, const Field& phi, const Vec& beta,
                       const std::array<Index3, 3>& lo, const std::array<Index3, 3>& hi, Vec& u) {
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    const std::ptrdiff_t sa = phi.stride(a);
    const double inv_h = 1.0 / g.grid.spacing[a];
    for_each(u[a], lo[a], hi[a], [&](int, int, int, std::ptrdiff_t c) {
      u[a][c] -= beta[a][c] * (phi[c] - phi[c - sa]) * inv_h;
    });
  }
}

double advective_rate(const BlockGeometry& g, const Vec& u, Index3* where) {
  double best = 0;
  for_each(u[0], {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t c) {
    double r = 0;
    for (int a = 0; a < 3; ++a)
      if (g.active[a])
        r += 0.5 * (std::fabs(u[a][c]) + std::fabs(u[a][c + u[a].stride(a)])) / g.grid.spacing[a];
    if (!(r <= best)) {  // also catches NaN
      best = r;
      if (where) *where = {i, j, k};
    }
  });
  return best;
}

double viscous_rate(const BlockGeometry& g, const Field& mu, const Vec& edge, const Vec& beta) {
  double sum_inv_h2 = 0;
  for (int a = 0; a < 3; ++a)
    if (g.active[a]) sum_inv_h2 += 2.0 / (g.grid.spacing[a] * g.grid.spacing[a]);
  double best = 0;
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    const std::ptrdiff_t sa = mu.stride(a);
    for_each(mu, g.face_lo(a), g.face_hi(a), [&](int, int, int, std::ptrdiff_t c) {
      // the largest viscosity the face's momentum equation sees, over the face density
      double m = std::max(mu[c], mu[c - sa]);
      for (int b = 0; b < 3; ++b)
        if (b != a && g.active[b]) {
          const Field& e = edge[3 - a - b];
          m = std::max({m, e[c], e[c + mu.stride(b)]});
        }
      best = std::max(best, beta[a][c] * m * sum_inv_h2);
    });
  }
  return best;
}

double max_axis_courant(const BlockGeometry& g, const Vec& u, double dt) {
  double best = 0;
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    Index3 hi = g.n;
    hi[a] += 1;
    for_each(u[a], {0, 0, 0}, hi, [&](int, int, int, std::ptrdiff_t c) {
      best = std::max(best, std::fabs(u[a][c]) * dt / g.grid.spacing[a]);
    });
  }
  return best;
}

}  // namespace movbed::fluid::kernels
