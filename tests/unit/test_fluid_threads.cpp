// The fluid kernels' OpenMP threads (Params::threads) change nothing: a 3-D water column
// collapsing under air (THINC VOF, Smagorinsky, open top, 1000:1) and a single-phase periodic
// flow run 12 steps at 1, 2 and 3 threads, with each projection scheme; u, p, f, nu_t and the
// clipped water volume are equal to the bit. Oracle: the 1-thread run.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

std::vector<double> run(Params p, bool column, int threads) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  p.threads = threads;
  const Grid grid = Grid::on_box({0, 0, 0}, {0.2, 0.16, 0.2}, {20, 16, 18});
  Solver solver(MPI_COMM_WORLD, grid, Decomposition::even(grid, {size, 1, 1}), p);
  const BlockGeometry& g = solver.geometry();
  State& s = solver.state();
  for_each(s.f, {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t c) {
    const Real3 x = g.centre(i, j, k);
    s.f[c] = !column || (x[0] < 0.08 && x[2] < 0.12) ? 1.0 : 0.0;
    s.u[0][c] = column ? 0.0 : 0.1 * std::sin(20.0 * x[2]) * std::cos(15.0 * x[1]);
    s.u[1][c] = column ? 0.0 : 0.05 * std::cos(12.0 * x[0]);
  });
  solver.initialise();
  for (int step = 0; step < 12; ++step) solver.step(0.5 * solver.stable_dt());
  std::vector<double> out;
  for (const Field* q : {&s.u[0], &s.u[1], &s.u[2], &s.p, &s.f, &s.nu_t})
    out.insert(out.end(), q->data(), q->data() + q->size());
  out.push_back(solver.water_budget().clipped);
  return out;
}

void expect_same_at_any_thread_count(const Params& p, bool column) {
  const std::vector<double> one = run(p, column, 1);
  for (int threads : {2, 3}) {
    const std::vector<double> many = run(p, column, threads);
    ASSERT_EQ(one.size(), many.size());
    EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(double)), 0)
        << threads << " threads";
  }
}

TEST(FluidThreads, WaterColumnSameAtAnyThreadCount) {
  for (int projections : {1, 3}) {
    Params p;
    p.water = {1000.0, 1e-3};
    p.air = {1.0, 1.8e-5};
    p.les = LesModel::smagorinsky;
    p.projections = projections;
    p.boundary[face_id(2, 1)].kind = BoundaryKind::atmosphere;
    expect_same_at_any_thread_count(p, true);
  }
}

TEST(FluidThreads, PeriodicFlowSameAtAnyThreadCount) {
  for (int projections : {1, 3}) {
    Params p;
    p.vof = VofScheme::none;
    p.gravity = {0, 0, 0};
    p.water = {1.0, 1e-3};
    p.projections = projections;
    for (BoundaryFace& b : p.boundary) b.kind = BoundaryKind::periodic;
    expect_same_at_any_thread_count(p, false);
  }
}

}  // namespace
}  // namespace movbed::fluid
