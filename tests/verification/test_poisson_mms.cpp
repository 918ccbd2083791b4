// Variable-coefficient pressure Poisson solve, manufactured solution (hypre PCG + PFMG / SMG):
//   div(beta grad p) = s,  beta = 1/rho,  rho = 1 + 999 (1 + tanh((x - 1/2)/w)) / 2  (ratio 1000),
//   p = cos(pi x) cos(pi y) cos(pi z) on [0, 1]^3 with homogeneous Neumann walls (singular system,
//   compared up to the mean). Oracles: the exact p; observed order >= 1.8 over 16^3, 32^3, 64^3;
//   the iteration count bounded as the grid doubles (64^3 within 1.5x of 16^3 plus 2).
#include <gtest/gtest.h>
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "movbed/fluid/block_geometry.h"
#include "movbed/fluid/halo.h"
#include "movbed/fluid/pressure.h"

namespace movbed::fluid {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWidth = 0.1;

double rho_of(double x) {
  return 1.0 + 999.0 * 0.5 * (1.0 + std::tanh((x - 0.5) / kWidth));
}

struct Result {
  double error;
  int iterations;
  double seconds;
};

Result solve_mms(int n, Preconditioner pre) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {1, 1, 1}, {n, n, n});
  Params params;
  params.preconditioner = pre;
  params.tolerance = 1e-10;
  const Decomposition d = Decomposition::even(grid, {size, 1, 1});
  HaloExchange halo(MPI_COMM_WORLD, d, {false, false, false});
  const BlockGeometry g(grid, d.block(halo.coords()), params);
  std::array<Field, 3> beta;
  for (int a = 0; a < 3; ++a) beta[a] = Field(g.n, 2, 0.0);
  Field rhs(g.n, 2), phi(g.n, 2), exact(g.n, 2);
  const double h = grid.spacing[0];
  for (int a = 0; a < 3; ++a) {
    Index3 hi = g.n;
    hi[a] += 1;
    for_each(beta[a], {0, 0, 0}, hi, [&](int i, int, int, std::ptrdiff_t c) {
      // x of the two cell centres either side of the face
      const double xr = (g.block.lo[0] + i + 0.5) * h, xl = a == 0 ? xr - h : xr;
      beta[a][c] = 2.0 / (rho_of(xl) + rho_of(xr));
    });
  }
  double sum = 0;
  for_each(rhs, {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t c) {
    const Real3 x = g.centre(i, j, k);
    const double cx = std::cos(kPi * x[0]), cy = std::cos(kPi * x[1]), cz = std::cos(kPi * x[2]);
    const double p = cx * cy * cz, px = -kPi * std::sin(kPi * x[0]) * cy * cz;
    const double r = rho_of(x[0]), t = std::tanh((x[0] - 0.5) / kWidth);
    const double drho = 999.0 * 0.5 * (1.0 - t * t) / kWidth;
    rhs[c] = -drho / (r * r) * px + (1.0 / r) * (-3.0 * kPi * kPi * p);
    exact[c] = p;
    sum += rhs[c];
  });
  const double mean = halo.sum(sum) / static_cast<double>(grid.cell_count());
  for_each(rhs, {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) { rhs[c] -= mean; });
  PressureSolver solver(halo.comm(), grid, g.block, params);
  const auto start = std::chrono::steady_clock::now();
  solver.set_coefficients(beta);
  const SolveStats stats = solver.solve(rhs, phi);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double dsum = 0;
  for_each(phi, {0, 0, 0}, g.n,
           [&](int, int, int, std::ptrdiff_t c) { dsum += phi[c] - exact[c]; });
  const double shift = halo.sum(dsum) / static_cast<double>(grid.cell_count());
  double err = 0;
  for_each(phi, {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) {
    err = std::max(err, std::fabs(phi[c] - shift - exact[c]));
  });
  EXPECT_LE(stats.residual, 1e-10);
  return {halo.max(err), stats.iterations, halo.max(seconds)};
}

void check(Preconditioner pre, const char* name) {
  const Result r16 = solve_mms(16, pre), r32 = solve_mms(32, pre), r64 = solve_mms(64, pre);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf(
        "poisson_mms %s: max error %.3e %.3e %.3e (order %.2f), iterations %d %d %d, "
        "setup+solve %.3f %.3f %.3f s\n",
        name, r16.error, r32.error, r64.error, std::log2(r32.error / r64.error), r16.iterations,
        r32.iterations, r64.iterations, r16.seconds, r32.seconds, r64.seconds);
  EXPECT_GE(std::log2(r16.error / r64.error) / 2.0, 1.8);
  EXPECT_GE(std::log2(r32.error / r64.error), 1.8);
  EXPECT_LE(r64.iterations, 1.5 * r16.iterations + 2);
}

TEST(PoissonMms, PfmgSecondOrderBoundedIterations) {
  check(Preconditioner::pfmg, "pfmg");
}
TEST(PoissonMms, SmgSecondOrderBoundedIterations) {
  check(Preconditioner::smg, "smg");
}

}  // namespace
}  // namespace movbed::fluid
