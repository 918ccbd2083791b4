// Momentum kernels on the MAC grid (see kernels.h): advection, viscous stresses, body force,
// divergence and the projection's gradient correction.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "kernels.h"

namespace movbed::fluid::kernels {
namespace {

// Face value of the transported quantity between q[p] and q[p + s] for transport velocity v,
// from the upwind value C, the downwind D and the next upstream U: QUICK (Leonard 1979)
// (6 C + 3 D - U) / 8 = C + (C - U) psi(r) / 2 with psi = (1 + 3 r) / 4, r = (D - C) / (C - U);
// tvd: the same psi limited to Sweby's (1984) TVD region, max(0, min(2 r, (1 + 3 r) / 4, 2)),
// and C at a local extremum. Written with selects and no division, so that the face loops
// vectorise.
template <MomentumScheme S>
inline double face_value(const double* q, std::ptrdiff_t p, std::ptrdiff_t s, double v) {
  if constexpr (S == MomentumScheme::central) {
    return 0.5 * (q[p] + q[p + s]);
  } else {
    const bool forward = v >= 0;
    const double c = forward ? q[p] : q[p + s], d = forward ? q[p + s] : q[p];
    const double u = forward ? q[p - s] : q[p + 2 * s];
    if constexpr (S == MomentumScheme::quick) {
      return 0.125 * (6.0 * c + 3.0 * d - u);
    } else {
      const double up = c - u, down = d - c;
      // up psi(r) without the division: r > 0 here, so up psi = min(2 down, (up + 3 down) / 4,
      // 2 up) for up > 0, and the max of the three for up < 0
      const bool smooth = up * down > 0.0;
      const double a = 2.0 * down, b = 0.25 * (up + 3.0 * down), e = 2.0 * up;
      const double limited = up > 0 ? std::min(std::min(a, b), e) : std::max(std::max(a, b), e);
      return smooth ? c + 0.5 * limited : c;
    }
  }
}

constexpr bool is_active(int mask, int axis) {
  return ((mask >> axis) & 1) != 0;
}

// The momentum rate on the faces of axis A, active axes known at compile time (Mask):
//   rhs_a = -div(u u_a) + beta_a div(mu_eff (grad u + grad u^T))_a + g_a - beta_a G_a + accel_a,
// advection in flux form with transport velocities averaged to the control-volume faces;
// normal stresses with the cell mu, shear stresses with the edge viscosity (edge_viscosity).
template <MomentumScheme S, int Mask, int A>
void rate_axis(const BlockGeometry& g, const Params& p, const Vec& u, const Field& mu,
               const Vec& edge, const Vec& beta, const Vec& accel, Vec& rhs) {
  const Field& ua = u[A];
  const double* q = ua.data();
  const double* v[3] = {u[0].data(), u[1].data(), u[2].data()};
  const double* me[3] = {edge[0].data(), edge[1].data(), edge[2].data()};
  const double* mc = mu.data();
  const double* ba = beta[A].data();
  const double* acc = accel[A].data();
  const std::ptrdiff_t st[3] = {ua.stride(0), ua.stride(1), ua.stride(2)};
  const std::ptrdiff_t sa = st[A];
  double inv_h[3];
  for (int b = 0; b < 3; ++b) inv_h[b] = 1.0 / g.grid.spacing[b];
  const double inv_ha2 = inv_h[A] * inv_h[A];
  const double ga = p.gravity[A], pa = p.pressure_gradient[A];
  double* out = rhs[A].data();
  const std::ptrdiff_t row_length = g.face_hi(A)[0] - g.face_lo(A)[0];
  for_each_row_parallel(
      ua, g.face_lo(A), g.face_hi(A), g.threads, [&](int, int, std::ptrdiff_t begin) {
        for (std::ptrdiff_t c = begin; c < begin + row_length; ++c) {
          double advection = 0, viscous = 0;
          auto add = [&](auto axis) {
            constexpr int b = decltype(axis)::value;
            if constexpr (is_active(Mask, b)) {
              double hi, lo;
              if constexpr (b == A) {  // fluxes at the cell centres either side of the face
                const double vh = 0.5 * (q[c] + q[c + sa]), vl = 0.5 * (q[c - sa] + q[c]);
                hi = vh * face_value<S>(q, c, sa, vh);
                lo = vl * face_value<S>(q, c - sa, sa, vl);
                // normal stress 2 mu du_a/dx_a at the cells either side
                viscous +=
                    (2.0 * mc[c] * (q[c + sa] - q[c]) - 2.0 * mc[c - sa] * (q[c] - q[c - sa])) *
                    inv_ha2;
              } else {  // fluxes at the edges above and below along b
                const std::ptrdiff_t sb = st[b];
                const double* ub = v[b];
                const double vh = 0.5 * (ub[c + sb] + ub[c + sb - sa]),
                             vl = 0.5 * (ub[c] + ub[c - sa]);
                hi = vh * face_value<S>(q, c, sb, vh);
                lo = vl * face_value<S>(q, c - sb, sb, vl);
                // shear stress mu (du_a/dx_b + du_b/dx_a) on the edges at c + sb and c
                const double* m = me[3 - A - b];
                const auto tau = [&](std::ptrdiff_t e) {
                  return m[e] * ((q[e] - q[e - sb]) * inv_h[b] + (ub[e] - ub[e - sa]) * inv_h[A]);
                };
                viscous += (tau(c + sb) - tau(c)) * inv_h[b];
              }
              advection += (hi - lo) * inv_h[b];
            }
          };
          add(std::integral_constant<int, 0>{});
          add(std::integral_constant<int, 1>{});
          add(std::integral_constant<int, 2>{});
          out[c] = -advection + ba[c] * viscous + (ga - ba[c] * pa + acc[c]);
        }
      });
}

template <MomentumScheme S, int Mask>
void rate(const BlockGeometry& g, const Params& p, const Vec& u, const Field& mu, const Vec& edge,
          const Vec& beta, const Vec& accel, Vec& rhs) {
  if constexpr (is_active(Mask, 0)) rate_axis<S, Mask, 0>(g, p, u, mu, edge, beta, accel, rhs);
  if constexpr (is_active(Mask, 1)) rate_axis<S, Mask, 1>(g, p, u, mu, edge, beta, accel, rhs);
  if constexpr (is_active(Mask, 2)) rate_axis<S, Mask, 2>(g, p, u, mu, edge, beta, accel, rhs);
}

using RateKernel = void (*)(const BlockGeometry&, const Params&, const Vec&, const Field&,
                            const Vec&, const Vec&, const Vec&, Vec&);

// rate<S, mask> for every mask of active axes (0: none, nothing to do).
template <MomentumScheme S, std::size_t... Mask>
constexpr std::array<RateKernel, sizeof...(Mask)> rate_kernels(std::index_sequence<Mask...>) {
  return {&rate<S, static_cast<int>(Mask)>...};
}

template <MomentumScheme S>
void rate(const BlockGeometry& g, const Params& p, const Vec& u, const Field& mu, const Vec& edge,
          const Vec& beta, const Vec& accel, Vec& rhs) {
  static constexpr std::array<RateKernel, 8> kernels =
      rate_kernels<S>(std::make_index_sequence<8>{});
  const int mask = (g.active[0] ? 1 : 0) | (g.active[1] ? 2 : 0) | (g.active[2] ? 4 : 0);
  kernels[mask](g, p, u, mu, edge, beta, accel, rhs);
}

}  // namespace

void momentum_rate(const BlockGeometry& g, const Params& p, const Vec& u, const Field& mu_eff,
                   const Vec& edge, const Vec& beta, const Vec& accel, Vec& rhs) {
  switch (p.momentum) {
    case MomentumScheme::central:
      return rate<MomentumScheme::central>(g, p, u, mu_eff, edge, beta, accel, rhs);
    case MomentumScheme::quick:
      return rate<MomentumScheme::quick>(g, p, u, mu_eff, edge, beta, accel, rhs);
    case MomentumScheme::tvd:
      return rate<MomentumScheme::tvd>(g, p, u, mu_eff, edge, beta, accel, rhs);
  }
}

void edge_viscosity(const BlockGeometry& g, const Field& mu, Vec& edge) {
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    if (!g.active[a] || !g.active[b]) continue;
    const std::ptrdiff_t sa = mu.stride(a), sb = mu.stride(b);
    const int h = mu.halo();
    const Index3 lo{1 - h, 1 - h, 1 - h}, hi{g.n[0] + h, g.n[1] + h, g.n[2] + h};
    for_each_parallel(mu, lo, hi, g.threads, [&](int, int, int, std::ptrdiff_t e) {
      // harmonic: a zero viscosity gives 0 (1/0 = inf), an air cell keeps the edge air-like
      edge[k][e] =
          4.0 / (1.0 / mu[e] + 1.0 / mu[e - sa] + 1.0 / mu[e - sb] + 1.0 / mu[e - sa - sb]);
    });
  }
}

void divergence(const BlockGeometry& g, const Vec& u, Field& div) {
  for_each_parallel(div, {0, 0, 0}, g.n, g.threads, [&](int, int, int, std::ptrdiff_t c) {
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
    for_each_parallel(u[a], lo[a], hi[a], g.threads, [&](int, int, int, std::ptrdiff_t c) {
      u[a][c] -= beta[a][c] * (phi[c] - phi[c - sa]) * inv_h;
    });
  }
}

double advective_rate(const BlockGeometry& g, const Vec& u, Index3* where) {
  auto rate = [&](int, int, int, std::ptrdiff_t c) {
    double r = 0;
    for (int a = 0; a < 3; ++a)
      if (g.active[a])
        r += 0.5 * (std::fabs(u[a][c]) + std::fabs(u[a][c + u[a].stride(a)])) / g.grid.spacing[a];
    return r;
  };
  if (!where) return max_parallel(u[0], {0, 0, 0}, g.n, g.threads, rate);
  double best = 0;  // the fastest cell too (a diagnosis): serial, the first in storage order
  for_each(u[0], {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t c) {
    const double r = rate(i, j, k, c);
    if (!(r <= best)) {  // also catches NaN
      best = r;
      *where = {i, j, k};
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
    // the largest viscosity the face's momentum equation sees, over the face density
    auto rate = [&](int, int, int, std::ptrdiff_t c) {
      double m = std::max(mu[c], mu[c - sa]);
      for (int b = 0; b < 3; ++b)
        if (b != a && g.active[b]) {
          const Field& e = edge[3 - a - b];
          m = std::max({m, e[c], e[c + mu.stride(b)]});
        }
      return beta[a][c] * m * sum_inv_h2;
    };
    best = std::max(best, max_parallel(mu, g.face_lo(a), g.face_hi(a), g.threads, rate));
  }
  return best;
}

double max_axis_courant(const BlockGeometry& g, const Vec& u, double dt) {
  double best = 0;
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    Index3 hi = g.n;
    hi[a] += 1;
    auto courant = [&](int, int, int, std::ptrdiff_t c) {
      return std::fabs(u[a][c]) * dt / g.grid.spacing[a];
    };
    best = std::max(best, max_parallel(u[a], {0, 0, 0}, hi, g.threads, courant));
  }
  return best;
}

}  // namespace movbed::fluid::kernels
