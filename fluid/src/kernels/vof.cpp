// Directional VOF sweep: donor-cell or THINC/WLIC face fluxes in the conservative split form of
// Weymouth & Yue (2010), J. Comput. Phys. 229, 2853 (see kernels.h).
//
// THINC (Xiao, Honma & Kono 2005): inside the donor cell the water profile along the sweep is
//   H(x) = (1 + gamma tanh(beta (x - x_c))) / 2,  x in [0, 1] (cell units),
// gamma the orientation of the interface, x_c chosen so that the cell integral equals g = f/cap;
// the face flux integrates H over the part of the cell that crosses the face in dt.
// WLIC (Yokoi 2007): weight w = |n_a| / sum_b |n_b| (n = grad g) on THINC and 1 - w on the
// upwind value, so interfaces parallel to the sweep are not smeared by the 1-D reconstruction.
#include <algorithm>
#include <cmath>

#include "kernels.h"

namespace movbed::fluid::kernels {
namespace {

constexpr double kEps = 1e-8;

inline double ln_cosh(double z) {
  const double a = std::fabs(z);
  return a + std::log1p(std::exp(-2.0 * a)) - 0.6931471805599453;
}

// Water volume (cell units, >= 0) of a THINC profile in [x1, x2] for cell fraction g.
inline double thinc_volume(double g, double gamma, double beta, double x1, double x2) {
  const double q = std::exp(gamma * beta * (2.0 * g - 1.0));
  const double xc = std::log((std::exp(beta) - q) / (q - std::exp(-beta))) / (2.0 * beta);
  return 0.5 * ((x2 - x1) + gamma / beta * (ln_cosh(beta * (x2 - xc)) - ln_cosh(beta * (x1 - xc))));
}

// Volume (cell units, signed like u) crossing the face c - sa | c in the sweep along a, for
// Courant number `courant`: donor-cell or THINC/WLIC in the donor cell.
inline double face_flux(const BlockGeometry& g, VofScheme scheme, double beta, int a,
                        std::ptrdiff_t c, double courant, const Field& f) {
  const std::ptrdiff_t sa = f.stride(a);
  const std::ptrdiff_t d = courant >= 0 ? c - sa : c;
  const double upwind = f[d] * courant;
  const double gd = f[d];
  if (scheme == VofScheme::donor || gd < kEps || gd > 1.0 - kEps || courant == 0.0) return upwind;
  double norm_a = 0, total = 0;
  for (int b = 0; b < 3; ++b)
    if (g.active[b]) {
      const std::ptrdiff_t sb = f.stride(b);
      const double n = std::fabs(f[d + sb] - f[d - sb]);
      total += n;
      if (b == a) norm_a = n;
    }
  const double slope = f[d + sa] - f[d - sa];
  if (total == 0.0 || slope == 0.0) return upwind;
  const double w = norm_a / total;  // WLIC weight
  const double x1 = courant >= 0 ? 1.0 - courant : 0.0;
  const double x2 = courant >= 0 ? 1.0 : -courant;
  const double volume = thinc_volume(gd, slope > 0 ? 1.0 : -1.0, beta, x1, x2);
  return w * (courant >= 0 ? volume : -volume) + (1.0 - w) * upwind;
}

}  // namespace

VofVolumes vof_sweep(const BlockGeometry& g, VofScheme scheme, double beta, int a, const Field& u_a,
                     double dt, const Field& f_c, Field& f, Field& flux,
                     std::vector<double>& row_sums) {
  const std::ptrdiff_t sa = f.stride(a);
  const double dt_h = dt / g.grid.spacing[a];
  Index3 hi = g.n;
  hi[a] += 1;
  for_each_parallel(f, {0, 0, 0}, hi, g.threads, [&](int, int, int, std::ptrdiff_t c) {
    flux[c] = face_flux(g, scheme, beta, a, c, u_a[c] * dt_h, f);
  });
  VofVolumes volumes;
  // fluxes through the physical faces (positive along +a): into or out of the domain
  for (int s = 0; s < 2; ++s) {
    if (!g.physical[a][s]) continue;
    Index3 lo{0, 0, 0}, top = g.n;
    lo[a] = s == 0 ? 0 : g.n[a];
    top[a] = lo[a] + 1;
    for_each(f, lo, top, [&](int, int, int, std::ptrdiff_t c) {
      const double in = s == 0 ? flux[c] : -flux[c];
      (in > 0 ? volumes.inflow : volumes.outflow) += std::fabs(in);
    });
  }
  // the clipped volume summed per x row, then over the rows in order: the same at any thread
  // count
  volumes.clipped = sum_rows_parallel(
      f, {0, 0, 0}, g.n, g.threads, row_sums, [&](int, int, int, std::ptrdiff_t c) {
        const double dilation = f_c[c] * (u_a[c + sa] - u_a[c]) * dt_h;
        const double value = f[c] - (flux[c + sa] - flux[c]) + dilation;
        const double bounded = std::clamp(value, 0.0, 1.0);
        f[c] = bounded;
        return std::fabs(bounded - value);
      });
  return volumes;
}

}  // namespace movbed::fluid::kernels
