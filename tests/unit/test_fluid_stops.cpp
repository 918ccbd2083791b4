// A run that goes unstable stops with the step, cell and field (issues 4 and 11): a NaN put into
// one velocity face; an external acceleration that makes one cell's velocity explode within a
// step; a velocity whose divergence overflows (the pressure right-hand side); water that appears
// from nowhere (the budget initial + inflow - outflow no longer holds); a stable step below
// dt_min. Oracle: FluidError on every rank, with the same message naming the cause.
#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <cmath>
#include <string>

#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

Solver make_box(MPI_Comm comm, Params p = {}) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {1, 1, 1}, {8, 8, 8});
  p.vof = VofScheme::none;
  p.gravity = {0, 0, 0};
  p.water = {1.0, 1e-3};
  return Solver(comm, grid, Decomposition::even(grid, {size, 1, 1}), p);
}

// Puts `value` into local cell (i, j, k) of global x index i_global, if this rank owns it.
template <class Set>
void on_owner(Solver& s, int i_global, Set&& set) {
  const Block& b = s.geometry().block;
  if (i_global >= b.lo[0] && i_global < b.hi[0]) set(i_global - b.lo[0]);
}

std::string message_of(Solver& s, double dt) {
  try {
    s.step(dt);
  } catch (const FluidError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FluidStops, NanNamesFieldStepAndCell) {
  Solver s = make_box(MPI_COMM_WORLD);
  s.initialise();
  // global cell (5, 3, 2): on the last rank of an x split
  const Block& b = s.geometry().block;
  if (5 >= b.lo[0] && 5 < b.hi[0]) s.state().accel[2](5 - b.lo[0], 3, 2) = NAN;
  const std::string m = message_of(s, 1e-3);
  EXPECT_NE(m.find("non-finite u_z in RK stage 1 (before projection) of step 1"), std::string::npos)
      << m;
  EXPECT_NE(m.find("in cell (5, 3, 2)"), std::string::npos) << m;
}

TEST(FluidStops, CourantExplosionNamesCell) {
  Solver s = make_box(MPI_COMM_WORLD);
  s.initialise();
  const Block& b = s.geometry().block;
  if (2 >= b.lo[0] && 2 < b.hi[0]) s.state().accel[0](2 - b.lo[0], 4, 4) = 1e6;  // m/s^2
  const std::string m = message_of(s, 1e-3);
  EXPECT_NE(m.find("fluid: Courant number"), std::string::npos) << m;
  EXPECT_NE(m.find("after step 1"), std::string::npos) << m;
  EXPECT_NE(m.find("lower cfl or dt_max"), std::string::npos) << m;
  // the named cell is the fastest one of the state the step left (recomputed here: with
  // `projections 1` it is a cell downstream of the forced face, with 3 the forced cell itself)
  const BlockGeometry& g = s.geometry();
  const std::array<Field, 3>& u = s.state().u;
  double fastest = -1;
  Index3 where{};
  for_each(u[0], {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t c) {
    double r = 0;
    for (int a = 0; a < 3; ++a)
      r += 0.5 * (std::fabs(u[a][c]) + std::fabs(u[a][c + u[a].stride(a)])) / g.grid.spacing[a];
    if (r > fastest) fastest = r, where = {g.block.lo[0] + i, j, k};
  });
  if (fastest == s.comm().max(fastest)) {
    const std::string cell = "in cell (" + std::to_string(where[0]) + ", " +
                             std::to_string(where[1]) + ", " + std::to_string(where[2]) + ")";
    EXPECT_NE(m.find(cell), std::string::npos) << m << " (expected " << cell << ")";
    EXPECT_EQ(where[1], 4);  // in the forced cell's row
    EXPECT_EQ(where[2], 4);
  }
}

TEST(FluidStops, OverflowingDivergenceNamesCell) {
  Solver s = make_box(MPI_COMM_WORLD);
  // the x-faces of cell (4, 2, 6) in opposite directions: div u = -4e307/dx overflows there
  // (and only there: its neighbours see 2e307/dx = 1.6e308)
  on_owner(s, 4, [&](int i) { s.state().u[0](i, 2, 6) = 2e307; });
  on_owner(s, 5, [&](int i) { s.state().u[0](i, 2, 6) = -2e307; });
  std::string m = "no error";
  try {
    s.initialise();
  } catch (const FluidError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("non-finite right-hand side of the pressure solve"), std::string::npos) << m;
  EXPECT_NE(m.find("in cell (4, 2, 6)"), std::string::npos) << m;
}

TEST(FluidStops, WaterFromNowhereLeavesTheBudget) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {1, 1, 1}, {8, 8, 8});
  Params p;  // closed box, water below z = 0.5
  Solver s(MPI_COMM_WORLD, grid, Decomposition::even(grid, {size, 1, 1}), p);
  for_each(s.state().f, {0, 0, 0}, s.geometry().n,
           [&](int, int, int k, std::ptrdiff_t c) { s.state().f[c] = k < 4 ? 1.0 : 0.0; });
  s.initialise();
  EXPECT_NO_THROW(s.step(1e-3));  // the budget holds to round-off
  // a defect that creates 1e-4 of the water in one cell (in the air above the surface)
  on_owner(s, 3, [&](int i) { s.state().f(i, 3, 6) += 0.025; });
  const std::string m = message_of(s, 1e-3);
  EXPECT_NE(m.find("fluid: the water volume left its budget after step 2"), std::string::npos) << m;
  EXPECT_NE(m.find("field f"), std::string::npos) << m;
}

TEST(FluidStops, StepBelowDtMinNamesTheLimit) {
  Params p;
  p.dt_min = 1.0;  // s, far above the advective limit of 1 m/s on 1/8 m cells
  p.boundary[face_id(0, 0)].kind = p.boundary[face_id(0, 1)].kind = BoundaryKind::periodic;
  Solver s = make_box(MPI_COMM_WORLD, p);  // a uniform stream along the periodic x axis
  for_each(s.state().u[0], {0, 0, 0}, s.geometry().n,
           [&](int, int, int, std::ptrdiff_t c) { s.state().u[0][c] = 1.0; });
  s.initialise();
  std::string m = "no error";
  try {
    s.advance_to(0.1);
  } catch (const FluidError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("fluid: the time step collapsed to 0.0625 s before step 1"), std::string::npos)
      << m;
  EXPECT_NE(m.find("dt_min 1 s): advective rate"), std::string::npos) << m;
}

}  // namespace
}  // namespace movbed::fluid
