// Short periodic axes (issue 11): water at rest in a 0.4 x L x 0.4 m box, walls in x and z,
// periodic in y with 2 to 8 cells (and the same along x), single phase and with an open top.
// PFMG with red-black Gauss-Seidel relaxation stalled there at the first step (relative
// residual 1e-4 after 200 iterations). Oracle: every pressure solve converges to the tolerance
// (no FluidError), the hydrostatic state stays at rest (after 20 steps of 1 ms, max |u| below
// 1e-6 of g dt, the speed one unbalanced step would add), and
// the set-up names the relaxation it chose. np1 and np2 (split along the walled axis).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

double run_box(int periodic_axis, int cells, bool open_top, std::string* description) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Index3 n{16, 16, 16};
  Real3 upper{0.4, 0.4, 0.4};
  n[periodic_axis] = cells;
  upper[periodic_axis] = 0.025 * cells;
  const int split = periodic_axis == 0 ? 1 : 0;  // never split the short periodic axis
  Index3 procs{1, 1, 1};
  procs[split] = size;
  Params p;
  p.vof = VofScheme::none;
  p.boundary[face_id(periodic_axis, 0)].kind = BoundaryKind::periodic;
  p.boundary[face_id(periodic_axis, 1)].kind = BoundaryKind::periodic;
  if (open_top) p.boundary[face_id(2, 1)].kind = BoundaryKind::atmosphere;
  const Grid grid = Grid::on_box({0, 0, 0}, upper, n);
  Solver s(MPI_COMM_WORLD, grid, Decomposition::even(grid, procs), p);
  s.initialise();
  for (int step = 0; step < 20; ++step) s.step(1e-3);
  double u_max = 0;
  for (int a = 0; a < 3; ++a)
    for_each(s.state().u[a], {0, 0, 0}, s.geometry().n, [&](int, int, int, std::ptrdiff_t c) {
      u_max = std::max(u_max, std::fabs(s.state().u[a][c]));
    });
  u_max = s.comm().max(u_max);
  *description = s.pressure().description();
  if (rank == 0)
    std::printf("periodic axis %c, %d cells, %s: max |u| %.2e m/s, %s\n", "xyz"[periodic_axis],
                cells, open_top ? "open top" : "closed", u_max, description->c_str());
  return u_max;
}

TEST(PeriodicAxes, ShortPeriodicAxesConverge) {
  for (int axis : {0, 1})
    for (int cells : {2, 3, 4, 6, 8})
      for (bool open_top : {false, true}) {
        std::string description;
        double u_max = 1;
        EXPECT_NO_THROW(u_max = run_box(axis, cells, open_top, &description))
            << "axis " << axis << ", " << cells << " cells";
        EXPECT_LT(u_max, 1e-6 * 9.81 * 1e-3);
        EXPECT_NE(description.find("weighted Jacobi"), std::string::npos) << description;
      }
}

}  // namespace
}  // namespace movbed::fluid
