// Solid fraction of clumps of spheres on a fluid block (see solid_fraction.h).
#include "movbed/coupler/solid_fraction.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace movbed::coupler {
namespace {

using fluid::Index3;

// The connected clumps: spheres with one body key whose balls overlap (union-find), as index
// lists clump_members[clump_start[q] .. clump_start[q + 1]).
void find_clumps(const Spheres& s, std::vector<int>& members, std::vector<int>& start) {
  const int n = static_cast<int>(s.size());
  std::vector<int> order(n), root(n);
  std::iota(order.begin(), order.end(), 0);
  std::iota(root.begin(), root.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.body[a] < s.body[b]; });
  auto find = [&](int a) {
    while (root[a] != a) a = root[a] = root[root[a]];
    return a;
  };
  for (int lo = 0; lo < n;) {
    int hi = lo + 1;
    while (hi < n && s.body[order[hi]] == s.body[order[lo]]) ++hi;
    for (int p = lo; p < hi; ++p)
      for (int q = p + 1; q < hi; ++q) {
        const int a = order[p], b = order[q];
        const double dx = s.x[a] - s.x[b], dy = s.y[a] - s.y[b], dz = s.z[a] - s.z[b];
        const double reach = s.r[a] + s.r[b];
        if (dx * dx + dy * dy + dz * dz < reach * reach) root[find(a)] = find(b);
      }
    lo = hi;
  }
  for (int a = 0; a < n; ++a) root[a] = find(a);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return root[a] < root[b]; });
  members = order;
  start.clear();
  for (int p = 0; p < n; ++p)
    if (p == 0 || root[order[p]] != root[order[p - 1]]) start.push_back(p);
  start.push_back(n);
}

// The union of intervals [lo, hi) (sorted in place by lo; usually one or two): its total
// length and its first moment, the integral of z over it.
struct Covered {
  double length = 0, moment = 0;
  void add(double lo, double hi) { length += hi - lo, moment += 0.5 * (hi - lo) * (hi + lo); }
};

Covered union_of(std::vector<std::pair<double, double>>& iv) {
  Covered u;
  if (iv.size() == 1) {
    u.add(iv[0].first, iv[0].second);
    return u;
  }
  for (std::size_t i = 1; i < iv.size(); ++i)  // insertion sort: a handful of intervals
    for (std::size_t j = i; j > 0 && iv[j].first < iv[j - 1].first; --j)
      std::swap(iv[j], iv[j - 1]);
  double lo = 0, hi = -INFINITY;
  for (const auto& [a, b] : iv) {
    if (a > hi) {
      if (hi > lo) u.add(lo, hi);
      lo = a, hi = b;
    } else {
      hi = std::max(hi, b);
    }
  }
  if (hi > lo) u.add(lo, hi);
  return u;
}

// Fraction of the cell [x0, x0 + h) covered by the union of the spheres `cut`, and in `moment`
// the first moment of that solid about the cell centre per cell volume (m): exact chords along
// z, midpoint rule on m x m columns in x and y.
double cut_cell_fraction(const Spheres& s, const std::vector<int>& cut, const fluid::Real3& x0,
                         const fluid::Real3& h, int m,
                         std::vector<std::pair<double, double>>& intervals, fluid::Real3& moment) {
  double covered = 0, mx = 0, my = 0, mz = 0;
  const double z0 = x0[2], z1 = x0[2] + h[2];
  const fluid::Real3 centre{x0[0] + 0.5 * h[0], x0[1] + 0.5 * h[1], x0[2] + 0.5 * h[2]};
  for (int p = 0; p < m; ++p) {
    const double x = x0[0] + (p + 0.5) * h[0] / m;
    for (int q = 0; q < m; ++q) {
      const double y = x0[1] + (q + 0.5) * h[1] / m;
      intervals.clear();
      for (int i : cut) {
        const double rho2 = (x - s.x[i]) * (x - s.x[i]) + (y - s.y[i]) * (y - s.y[i]);
        const double r2 = s.r[i] * s.r[i];
        if (rho2 >= r2) continue;
        const double half = std::sqrt(r2 - rho2);
        const double a = std::max(z0, s.z[i] - half), b = std::min(z1, s.z[i] + half);
        if (b > a) intervals.emplace_back(a, b);
      }
      if (intervals.empty()) continue;
      const Covered u = union_of(intervals);
      covered += u.length;
      mx += u.length * (x - centre[0]);
      my += u.length * (y - centre[1]);
      mz += u.moment - u.length * centre[2];
    }
  }
  const double per_volume = 1.0 / (m * m * h[2]);
  moment = {mx * per_volume, my * per_volume, mz * per_volume};
  return covered * per_volume;
}

// Local cell range [lo, hi) that the spheres of one clump can touch, clipped to the block and
// one ghost layer.
void clump_cells(const fluid::BlockGeometry& g, const Spheres& s, const int* member, int count,
                 Index3& lo, Index3& hi) {
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& c = a == 0 ? s.x : a == 1 ? s.y : s.z;
    double low = INFINITY, high = -INFINITY;
    for (int p = 0; p < count; ++p)
      low = std::min(low, c[member[p]] - s.r[member[p]]),
      high = std::max(high, c[member[p]] + s.r[member[p]]);
    const double h = g.grid.spacing[a], origin = g.grid.lower[a] + g.block.lo[a] * h;
    lo[a] = std::max(-1, static_cast<int>(std::floor((low - origin) / h)));
    hi[a] = std::min(g.n[a] + 1, static_cast<int>(std::floor((high - origin) / h)) + 1);
  }
}

}  // namespace

double volume_below(double z, double r, double plane) {
  const double h = std::clamp(plane - (z - r), 0.0, 2 * r);  // cap height
  return M_PI * h * h * (3 * r - h) / 3;
}

double own_fraction_below(const Spheres& s, const std::vector<int>& clump, int self, double plane,
                          int n) {
  const double r = s.r[self], z_lo = s.z[self] - r, z_hi = std::min(s.z[self] + r, plane);
  if (z_hi <= z_lo) return 1.0;
  std::vector<int> near;  // the clump's other spheres that overlap self below the plane
  for (int k : clump) {
    const double dx = s.x[k] - s.x[self], dy = s.y[k] - s.y[self], dz = s.z[k] - s.z[self];
    const double reach = s.r[k] + r;
    if (k != self && s.z[k] - s.r[k] < plane && dx * dx + dy * dy + dz * dz < reach * reach)
      near.push_back(k);
  }
  if (near.empty()) return 1.0;
  const double hx = 2 * r / n, hz = (z_hi - z_lo) / n;
  double own = 0, all = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c) {
        const double p[3] = {s.x[self] - r + (a + 0.5) * hx, s.y[self] - r + (b + 0.5) * hx,
                             z_lo + (c + 0.5) * hz};
        auto inside = [&](int k) {
          const double dx = p[0] - s.x[k], dy = p[1] - s.y[k], dz = p[2] - s.z[k];
          return dx * dx + dy * dy + dz * dz < s.r[k] * s.r[k];
        };
        if (!inside(self)) continue;
        int covering = 1;
        for (int k : near) covering += inside(k);
        own += 1.0 / covering;
        all += 1.0;
      }
  return all > 0 ? own / all : 1.0;
}

// NOTE: the cap of 8 columns per axis bounds the mapping's cost on coarse grids, and sets the
// error of the first moment there (the torque arms, covered_faces.h). Hand runs of the rod of
// coupler.rod_floor held still (density 1e10) on the floor: buoyancy torque about its centroid
// 2.15e-6 N m with 8 columns, 9.8e-8 N m with 32 (1.9e-5 N m with the face centres as arms);
// the free rod's first-interval torque 3.6e-6 N m (1.88e-5 N m with the face centres).
int columns_per_axis(double r_min, double dx) {
  return std::clamp(static_cast<int>(std::ceil(14.0 * dx / r_min)), 1, 8);
}

MappingStats map_solid_fraction(const fluid::BlockGeometry& g, const Spheres& s,
                                SolidFraction& out) {
  if (out.alpha.n() != g.n) {
    out.alpha = fluid::Field(g.n, fluid::kHalo);
    out.share = fluid::Field(g.n, fluid::kHalo);
    for (fluid::Field& m : out.moment) m = fluid::Field(g.n, fluid::kHalo);
  }
  out.alpha.fill(0.0);
  out.share.fill(0.0);
  for (fluid::Field& m : out.moment) m.fill(0.0);
  out.owner.assign(out.alpha.size(), -1);
  MappingStats stats;
  std::vector<int> members, start, cut;
  find_clumps(s, members, start);
  std::vector<std::pair<double, double>> intervals;
  const fluid::Real3& h = g.grid.spacing;
  const double half_diagonal = 0.5 * std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  for (std::size_t q = 0; q + 1 < start.size(); ++q) {
    const int* member = members.data() + start[q];
    const int count = start[q + 1] - start[q];
    Index3 lo, hi;
    clump_cells(g, s, member, count, lo, hi);
    double r_min = INFINITY;
    for (int p = 0; p < count; ++p) r_min = std::min(r_min, s.r[member[p]]);
    const int m = columns_per_axis(r_min, std::max(h[0], h[1]));
    ++stats.clumps;
    fluid::for_each(out.alpha, lo, hi, [&](int i, int j, int k, std::ptrdiff_t c) {
      ++stats.cells;
      const fluid::Real3 xc = g.centre(i, j, k);
      double d_min = INFINITY;
      int deepest = -1;
      bool inside = false;
      cut.clear();
      for (int p = 0; p < count; ++p) {
        const int sp = member[p];
        const double dx = xc[0] - s.x[sp], dy = xc[1] - s.y[sp], dz = xc[2] - s.z[sp];
        const double d2 = dx * dx + dy * dy + dz * dz, reach = s.r[sp] + half_diagonal;
        if (d2 >= reach * reach) continue;  // outside this sphere: no sqrt
        const double d = std::sqrt(d2) - s.r[sp];
        if (d < d_min) d_min = d, deepest = sp;
        if (d <= -half_diagonal)
          inside = true;
        else
          cut.push_back(sp);
      }
      if (!inside && cut.empty()) return;
      double a = 1.0;
      fluid::Real3 moment{0, 0, 0};  // a cell inside a sphere: its solid's centroid is its centre
      if (!inside) {
        const fluid::Real3 x0{xc[0] - 0.5 * h[0], xc[1] - 0.5 * h[1], xc[2] - 0.5 * h[2]};
        a = cut_cell_fraction(s, cut, x0, h, m, intervals, moment);
        ++stats.cut_cells;
        stats.columns += m * m;
      }
      if (a <= 0) return;
      out.alpha[c] = std::min(1.0, out.alpha[c] + a);
      for (int b = 0; b < 3; ++b) out.moment[b][c] += moment[b];
      if (a > out.share[c]) out.share[c] = a, out.owner[static_cast<std::size_t>(c)] = deepest;
    });
  }
  return stats;
}

}  // namespace movbed::coupler
