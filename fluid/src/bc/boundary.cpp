// Boundary conditions on the physical faces of a block (see boundary.h).
#include "boundary.h"

#include <algorithm>
#include <cmath>

namespace movbed::fluid::bc {
namespace {

// Sets every ghost cell beyond face side s of axis a (all layers, full range along the other
// axes) to value(mirrored interior value, i, j, k); the mirror of ghost -m is cell m - 1, of
// ghost n - 1 + m cell n - m.
template <class Value>
void fill_ghost_layers(Field& q, int a, int s, Value value) {
  const int h = q.halo(), n = q.n()[a];
  for (int m = 1; m <= h; ++m) {
    Index3 lo{-h, -h, -h}, hi{q.n()[0] + h, q.n()[1] + h, q.n()[2] + h};
    lo[a] = s == 0 ? -m : n - 1 + m;
    hi[a] = lo[a] + 1;
    const int mirror = s == 0 ? m - 1 : n - m;
    const std::ptrdiff_t shift = static_cast<std::ptrdiff_t>(mirror - lo[a]) * q.stride(a);
    for_each(q, lo, hi,
             [&](int i, int j, int k, std::ptrdiff_t c) { q[c] = value(q[c + shift], i, j, k); });
  }
}

// The fraction of boundary cell (i, j, k) below `height` above the box floor along axis v.
double fraction_below(const BlockGeometry& g, int v, int i, int j, int k, double height) {
  const int idx[3] = {i, j, k};
  const double h = g.grid.spacing[v];
  const double z0 = g.grid.lower[v] + (g.block.lo[v] + idx[v]) * h;
  return std::clamp((g.grid.lower[v] + height - z0) / h, 0.0, 1.0);
}

}  // namespace

double inflow_wet_fraction(const BlockGeometry& g, const Params& p, int face, int i, int j, int k) {
  const BoundaryFace& b = p.boundary[face];
  const int v = p.vertical_axis();
  if (b.depth <= 0 || v == face / 2) return 1.0;
  return fraction_below(g, v, i, j, k, b.depth);
}

double inflow_open_fraction(const BlockGeometry& g, const Params& p, int face, int i, int j,
                            int k) {
  const BoundaryFace& b = p.boundary[face];
  const int v = p.vertical_axis();
  const double wet = inflow_wet_fraction(g, p, face, i, j, k);
  if (b.bottom <= 0 || v == face / 2) return wet;
  return std::max(0.0, wet - fraction_below(g, v, i, j, k, b.bottom));
}

double inflow_water_fraction(const BlockGeometry& g, const Params& p, int face, int i, int j,
                             int k) {
  return inflow_open_fraction(g, p, face, i, j, k) > 0 ? 1.0
                                                       : inflow_wet_fraction(g, p, face, i, j, k);
}

double inflow_speed(const BlockGeometry& g, const Params& p, int face) {
  const BoundaryFace& b = p.boundary[face];
  if (b.discharge <= 0) return b.inflow_velocity;
  const int a = face / 2, v = p.vertical_axis();
  double area = 1;
  for (int t = 0; t < 3; ++t)
    if (t != a)
      area *= (t == v && b.depth > 0) ? b.depth - b.bottom : g.grid.upper(t) - g.grid.lower[t];
  return b.discharge / area;
}

namespace {

// The normal velocity on face (a, s) and the ghost faces beyond it.
void normal_velocity(const BlockGeometry& g, const Params& p, int a, int s, Field& un,
                     bool projected) {
  const int face = face_id(a, s);
  const BoundaryFace& b = p.boundary[face];
  const int h = un.halo(), n = g.n[a];
  const int bf = s == 0 ? 0 : n;      // the boundary face
  const int in = s == 0 ? 1 : n - 1;  // the first interior face
  Index3 lo{-h, -h, -h}, hi{g.n[0] + h, g.n[1] + h, g.n[2] + h};
  lo[a] = bf;
  hi[a] = bf + 1;
  const std::ptrdiff_t sa = un.stride(a);
  const double speed = b.kind == BoundaryKind::inflow ? inflow_speed(g, p, face) : 0.0;
  const bool odd = b.kind == BoundaryKind::wall || b.kind == BoundaryKind::slip;
  for_each(un, lo, hi, [&](int i, int j, int k, std::ptrdiff_t c) {
    double v = 0;
    if (b.kind == BoundaryKind::inflow)
      v = (s == 0 ? speed : -speed) * inflow_open_fraction(g, p, face, i, j, k);
    else if (b.kind == BoundaryKind::outflow || b.kind == BoundaryKind::atmosphere)
      v = projected ? un[c] : un[c + (in - bf) * sa];
    un[c] = v;
    // ghost faces beyond: odd mirror about a closed face, constant on an open one
    for (int m = 1; m <= h; ++m) {
      const int ghost = s == 0 ? -m : m;
      if (s == 1 && m == h) break;  // face n + h is outside the array
      un[c + ghost * sa] = odd ? -un[c - ghost * sa] : v;
    }
  });
}

// The ghost cells of tangential component t beyond face (a, s).
void tangential_velocity(const Params& p, int a, int s, int t, Field& ut) {
  const BoundaryFace& b = p.boundary[face_id(a, s)];
  const double uw = b.kind == BoundaryKind::wall ? b.wall_velocity[t] : 0.0;
  fill_ghost_layers(ut, a, s, [&](double v, int, int, int) {
    if (b.kind == BoundaryKind::wall) return 2.0 * uw - v;  // no slip
    if (b.kind == BoundaryKind::inflow) return -v;          // no tangential inflow
    return v;                                               // zero shear / gradient
  });
}

}  // namespace

void apply_velocity(const BlockGeometry& g, const Params& p, std::array<Field, 3>& u,
                    bool projected) {
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      if (!g.physical[a][s]) continue;
      normal_velocity(g, p, a, s, u[a], projected);
      for (int t = 0; t < 3; ++t)
        if (t != a) tangential_velocity(p, a, s, t, u[t]);
    }
}

void apply_scalar(const BlockGeometry& g, const Params& p, Field& q, ScalarGhosts kind) {
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      if (!g.physical[a][s]) continue;
      const int face = face_id(a, s);
      const BoundaryKind b = p.boundary[face].kind;
      const bool inflow = kind != ScalarGhosts::mirror && b == BoundaryKind::inflow;
      const bool air = kind == ScalarGhosts::transport && b == BoundaryKind::atmosphere;
      fill_ghost_layers(q, a, s, [&](double v, int i, int j, int k) {
        return inflow ? inflow_water_fraction(g, p, face, i, j, k) : air ? 0.0 : v;
      });
    }
}

void apply_pressure(const BlockGeometry& g, const Params& p, Field& phi) {
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      if (!g.physical[a][s]) continue;
      const bool dirichlet = p.boundary[face_id(a, s)].kind == BoundaryKind::atmosphere;
      fill_ghost_layers(phi, a, s, [&](double v, int, int, int) { return dirichlet ? -v : v; });
    }
}

}  // namespace movbed::fluid::bc
