// Mixture properties and the Smagorinsky subgrid viscosity (see kernels.h).
#include <algorithm>
#include <cmath>

#include "kernels.h"

namespace movbed::fluid::kernels {

void mixture(const Params& p, const Field& f, const Field& nu_t, Field& rho, Field& mu_eff) {
  const long n = static_cast<long>(f.size());
#pragma omp parallel for schedule(static) num_threads(p.threads) if (p.threads > 1)
  for (long c = 0; c < n; ++c) {
    const double fw = f.data()[c], fa = 1.0 - fw;
    const double r = fw * p.water.rho + fa * p.air.rho;
    rho.data()[c] = r;
    mu_eff.data()[c] = fw * p.water.mu + fa * p.air.mu + r * nu_t.data()[c];
  }
}

void face_beta(const BlockGeometry& g, const Field& rho, Vec& beta) {
  for (int a = 0; a < 3; ++a) {
    const std::ptrdiff_t s = rho.stride(a);
    Index3 hi = g.n;
    hi[a] += 1;
    for_each_parallel(rho, {0, 0, 0}, hi, g.threads, [&](int, int, int, std::ptrdiff_t c) {
      beta[a][c] = 2.0 / (rho[c] + rho[c - s]);
    });
  }
}

namespace {

// Distance from a cell centre to the nearest no-slip wall of the box (infinite if none).
double wall_distance(const BlockGeometry& g, const Params& p, int i, int j, int k) {
  const Real3 x = g.centre(i, j, k);
  double d = INFINITY;
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      if (p.boundary[face_id(a, s)].kind == BoundaryKind::wall && g.active[a])
        d = std::min(d, std::fabs(x[a] - (s == 0 ? g.grid.lower[a] : g.grid.upper(a))));
  return d;
}

}  // namespace

void smagorinsky(const BlockGeometry& g, const Params& p, const Vec& u, Field& nu_t) {
  double volume = 1;
  int dims = 0;
  for (int a = 0; a < 3; ++a)
    if (g.active[a]) volume *= g.grid.spacing[a], ++dims;
  const double delta = std::pow(volume, 1.0 / std::max(dims, 1));
  const double nu = p.water.mu / p.water.rho;
  for_each_parallel(nu_t, {0, 0, 0}, g.n, g.threads, [&](int i, int j, int k, std::ptrdiff_t c) {
    double s2 = 0;  // S:S
    for (int a = 0; a < 3; ++a) {
      if (!g.active[a]) continue;
      const double saa = (u[a][c + u[a].stride(a)] - u[a][c]) / g.grid.spacing[a];
      s2 += saa * saa;
      for (int b = a + 1; b < 3; ++b) {
        if (!g.active[b]) continue;
        const std::ptrdiff_t sa = u[a].stride(a), sb = u[a].stride(b);
        // du_a/dx_b + du_b/dx_a on the four (a, b) edges of the cell, averaged
        double sum = 0;
        for (std::ptrdiff_t e : {c, c + sa, c + sb, c + sa + sb})
          sum += (u[a][e] - u[a][e - sb]) / g.grid.spacing[b] +
                 (u[b][e] - u[b][e - sa]) / g.grid.spacing[a];
        const double sab = 0.125 * sum;
        s2 += 2.0 * sab * sab;
      }
    }
    const double strain = std::sqrt(2.0 * s2);
    double damping = 1.0;
    if (p.van_driest) {
      // NOTE: y+ from the local strain, u_tau = sqrt(nu |S|), instead of the wall shear of the
      // nearest wall cell; the two agree in the viscous sublayer and need no wall search.
      const double y_plus = wall_distance(g, p, i, j, k) * std::sqrt(nu * strain) / nu;
      damping = 1.0 - std::exp(-y_plus / p.a_plus);
    }
    const double l = p.c_s * delta * damping;
    nu_t[c] = l * l * strain;
  });
}

}  // namespace movbed::fluid::kernels
