// Still water under air at density ratio 1000 (water 1000, air 1 kg/m^3) in a closed tank with an
// open top, the interface in the middle of a cell row (f = 0.5 there). Oracle: hydrostatic
// equilibrium, u = 0; after 1 s max |u| < 1e-6 m/s (issue 4) and the water volume unchanged to
// 1e-12 relative, with THINC and donor-cell VOF, at np1 and np2 (split along x).
// And a water column collapsing in a fully closed box (walls on all faces): the water volume is
// conserved to 1e-12 relative, and keeping f in [0, 1] clips less than 1e-12 of it (the sweeps
// clamp f, so the clipped volume is what shows whether the scheme itself stays bounded).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

constexpr int kCells = 32;

// Water 1000 / air 1 kg/m^3, quasi-2-D in x-z (one cell, periodic in y), walls elsewhere.
Params tank(VofScheme vof, double tolerance) {
  Params p;
  p.water = {1000.0, 1e-3};
  p.air = {1.0, 1.8e-5};
  p.vof = vof;
  p.tolerance = tolerance;
  p.boundary[face_id(1, 0)].kind = p.boundary[face_id(1, 1)].kind = BoundaryKind::periodic;
  return p;
}

Solver make_tank(double width, const Params& p) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {width, 0.1 * width, width}, {kCells, 1, kCells});
  return Solver(MPI_COMM_WORLD, grid, Decomposition::even(grid, {size, 1, 1}), p);
}

void still_water(VofScheme vof) {
  const int n = kCells;
  Params p = tank(vof, 1e-10);
  p.boundary[face_id(2, 1)].kind = BoundaryKind::atmosphere;
  Solver solver = make_tank(0.1, p);
  const BlockGeometry& g = solver.geometry();
  State& s = solver.state();
  const int k_interface = n / 2;  // water below the row's centre
  for_each(s.f, {0, 0, 0}, g.n, [&](int, int, int k, std::ptrdiff_t c) {
    s.f[c] = k < k_interface ? 1.0 : k == k_interface ? 0.5 : 0.0;
  });
  solver.initialise();
  const double v0 = solver.water_volume();
  solver.advance_to(1.0);
  double u_max = 0;
  for (int a = 0; a < 3; ++a)
    for_each(s.u[a], {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) {
      u_max = std::max(u_max, std::fabs(s.u[a][c]));
    });
  u_max = solver.comm().max(u_max);
  const double drift = std::fabs(solver.water_volume() - v0) / v0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("still_water %s: %lld steps, max |u| = %.3e m/s, volume drift %.2e\n",
                vof == VofScheme::thinc ? "thinc" : "donor", static_cast<long long>(s.step), u_max,
                drift);
  EXPECT_LT(u_max, 1e-6);
  EXPECT_LT(drift, 1e-12);
}

void closed_box(VofScheme vof) {
  const int n = kCells;
  Params p = tank(vof, 1e-12);
  p.cfl = 0.9;
  Solver solver = make_tank(0.2, p);
  const BlockGeometry& g = solver.geometry();
  State& s = solver.state();
  for_each(s.f, {0, 0, 0}, g.n, [&](int i, int, int k, std::ptrdiff_t c) {
    s.f[c] = (g.block.lo[0] + i < n / 4 && k < n / 2) ? 1.0 : 0.0;
  });
  solver.initialise();
  const double v0 = solver.water_volume();
  double clipped = 0;
  while (s.time < 0.3) clipped += solver.step(solver.stable_dt()).clipped;
  double lo = 1, hi = 0;
  for_each(s.f, {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) {
    lo = std::min(lo, s.f[c]);
    hi = std::max(hi, s.f[c]);
  });
  lo = solver.comm().min(lo);
  hi = solver.comm().max(hi);
  const double drift = std::fabs(solver.water_volume() - v0) / v0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf(
        "closed_box %s: %lld steps, volume drift %.2e, min f %.3g, 1 - max f %.3g, "
        "clipped %.2e\n",
        vof == VofScheme::thinc ? "thinc" : "donor", static_cast<long long>(s.step), drift, lo,
        1 - hi, clipped / v0);
  EXPECT_LT(drift, 1e-12);
  EXPECT_LT(clipped / v0, 1e-12);
}

TEST(ClosedBox, ThincConservesWater) {
  closed_box(VofScheme::thinc);
}
TEST(ClosedBox, DonorConservesWater) {
  closed_box(VofScheme::donor);
}

TEST(StillWater, ThincStaysStill) {
  still_water(VofScheme::thinc);
}
TEST(StillWater, DonorStaysStill) {
  still_water(VofScheme::donor);
}

}  // namespace
}  // namespace movbed::fluid
