// Taylor-Green vortex, quasi-2-D (one cell thick, periodic everywhere), single phase:
//   u = sin x cos y e^{-2 nu t},  v = -cos x sin y e^{-2 nu t},  box [0, 2 pi]^2.
// Oracle: the exact decaying solution. The observed order of the max error of u over three
// resolutions (16, 32, 64 cells) must be >= 1.8 (issue 4), for QUICK, TVD-limited QUICK and
// central advection (at np2 the same, split along x; decomposition independence itself is
// asserted by fluid.decompose).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

constexpr double kPi = 3.14159265358979323846;

double taylor_green_error(int n, MomentumScheme scheme, int projections, double nu, double t_end) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {2 * kPi, 2 * kPi, 2 * kPi / n}, {n, n, 1});
  Params p;
  p.water = {1.0, nu};
  p.gravity = {0, 0, 0};
  p.vof = VofScheme::none;
  p.momentum = scheme;
  p.projections = projections;
  p.cfl = 0.5;
  p.tolerance = 1e-12;
  for (BoundaryFace& b : p.boundary) b.kind = BoundaryKind::periodic;
  Solver solver(MPI_COMM_WORLD, grid, Decomposition::even(grid, {size, 1, 1}), p);
  const BlockGeometry& g = solver.geometry();
  const double h = grid.spacing[0];
  auto exact = [&](int a, int i, int j, double t) {
    const double x = (g.block.lo[0] + i + (a == 0 ? 0.0 : 0.5)) * h;
    const double y = (g.block.lo[1] + j + (a == 1 ? 0.0 : 0.5)) * h;
    const double decay = std::exp(-2 * nu * t);
    return a == 0 ? std::sin(x) * std::cos(y) * decay : -std::cos(x) * std::sin(y) * decay;
  };
  State& s = solver.state();
  for (int a = 0; a < 2; ++a)
    for_each(s.u[a], {0, 0, 0}, g.n,
             [&](int i, int j, int, std::ptrdiff_t c) { s.u[a][c] = exact(a, i, j, 0.0); });
  solver.initialise();
  solver.advance_to(t_end);
  double err = 0;
  for_each(s.u[0], {0, 0, 0}, g.n, [&](int i, int j, int, std::ptrdiff_t c) {
    err = std::max(err, std::fabs(s.u[0][c] - exact(0, i, j, s.time)));
  });
  return solver.comm().max(err);
}

void expect_second_order(MomentumScheme scheme, int projections, const char* name) {
  const double e16 = taylor_green_error(16, scheme, projections, 0.01, 1.0);
  const double e32 = taylor_green_error(32, scheme, projections, 0.01, 1.0);
  const double e64 = taylor_green_error(64, scheme, projections, 0.01, 1.0);
  const double order = std::log2(e16 / e64) / 2.0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf(
        "taylor_green %s, projections %d: max |u - u_exact| = %.3e %.3e %.3e, observed order "
        "%.2f (%.2f, %.2f)\n",
        name, projections, e16, e32, e64, order, std::log2(e16 / e32), std::log2(e32 / e64));
  EXPECT_GE(order, 1.8);
  EXPECT_GE(std::log2(e32 / e64), 1.8);
}

// projections 3 (every SSP-RK3 stage) and 1 (the last stage only)
void expect_second_order(MomentumScheme scheme, const char* name) {
  for (int projections : {3, 1}) expect_second_order(scheme, projections, name);
}

TEST(TaylorGreen, QuickIsSecondOrder) {
  expect_second_order(MomentumScheme::quick, "quick");
}
TEST(TaylorGreen, TvdIsSecondOrder) {
  expect_second_order(MomentumScheme::tvd, "tvd");
}
TEST(TaylorGreen, CentralIsSecondOrder) {
  expect_second_order(MomentumScheme::central, "central");
}

}  // namespace
}  // namespace movbed::fluid
