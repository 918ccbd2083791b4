// A run that goes unstable stops with the step, cell and field (issue 4): a NaN put into one
// velocity face, and an external acceleration that makes one cell's velocity explode within a
// step. Oracle: FluidError on every rank, with the same message naming field, step and cell.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>

#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

Solver make_box(MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {1, 1, 1}, {8, 8, 8});
  Params p;
  p.vof = VofScheme::none;
  p.gravity = {0, 0, 0};
  p.water = {1.0, 1e-3};
  return Solver(comm, grid, Decomposition::even(grid, {size, 1, 1}), p);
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
  // the forced face is the lower x-face of cell (2, 4, 4), where the flow is fastest
  EXPECT_NE(m.find("in cell (2, 4, 4)"), std::string::npos) << m;
}

}  // namespace
}  // namespace movbed::fluid
