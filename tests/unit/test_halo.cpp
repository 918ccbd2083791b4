// Halo exchange (fluid/src/comm/halo.cpp): every ghost cell shared with a neighbour block or a
// periodic image holds the value of the cell it images, edges and corners included, for one
// field and for the three velocities exchanged together; ghosts on a closed face are left alone.
// And the message count: one message per axis and direction with a neighbour rank, however many
// fields travel (a velocity exchange split along x at np2 sends 2, not 6). Oracle: a field that
// is a known function of the global cell index.
#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <string>

#include "movbed/fluid/decomposition.h"
#include "movbed/fluid/grid.h"
#include "movbed/fluid/halo.h"

namespace movbed::fluid {
namespace {

constexpr double kUntouched = -7.0;

double value_at(int field, int gi, int gj, int gk) {
  return field * 1e6 + gi * 1e4 + gj * 1e2 + gk;
}

struct Setup {
  Grid grid;
  Decomposition decomposition;
  std::array<bool, 3> periodic;
};

// The ranks split along `split` (an axis other than x: its sweep comes after x's, so its
// messages must carry the x ghosts for the edges to be right).
Setup make_setup(const std::array<bool, 3>& periodic, int split) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Grid grid = Grid::on_box({0, 0, 0}, {1, 1, 1}, {8, 6, 5});
  Index3 procs{1, 1, 1};
  procs[split] = size;
  return {grid, Decomposition::even(grid, procs), periodic};
}

// Interior cells set from their global index, ghosts to kUntouched.
void fill(Field& f, int field, const Block& b) {
  f.fill(kUntouched);
  for_each(f, {0, 0, 0}, f.n(), [&](int i, int j, int k, std::ptrdiff_t c) {
    f[c] = value_at(field, b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
  });
}

// Every cell of the halo'd array: the imaged value where a neighbour or a periodic image
// exists, kUntouched beyond a closed face.
int count_wrong(const Field& f, int field, const Block& b, const Setup& s) {
  const int h = f.halo();
  int wrong = 0;
  for_each(f, {-h, -h, -h}, {f.n()[0] + h, f.n()[1] + h, f.n()[2] + h},
           [&](int i, int j, int k, std::ptrdiff_t c) {
             int g[3] = {b.lo[0] + i, b.lo[1] + j, b.lo[2] + k};
             bool outside = false;
             for (int a = 0; a < 3; ++a) {
               const int n = s.grid.cells[a];
               if (g[a] >= 0 && g[a] < n) continue;
               if (s.periodic[a])
                 g[a] = ((g[a] % n) + n) % n;
               else
                 outside = true;
             }
             const double expected = outside ? kUntouched : value_at(field, g[0], g[1], g[2]);
             if (f[c] != expected) ++wrong;
           });
  return wrong;
}

void check_exchange(const std::array<bool, 3>& periodic, int split) {
  SCOPED_TRACE("ranks split along axis " + std::to_string(split));
  const Setup s = make_setup(periodic, split);
  HaloExchange halo(MPI_COMM_WORLD, s.decomposition, periodic);
  const Block b = s.decomposition.block(halo.coords());
  const Index3 n{b.cells(0), b.cells(1), b.cells(2)};
  Field scalar(n, 2);
  fill(scalar, 0, b);
  halo.exchange("scalar", scalar);
  EXPECT_EQ(count_wrong(scalar, 0, b, s), 0);

  std::array<Field, 3> u;
  for (int a = 0; a < 3; ++a) {
    u[a] = Field(n, 2);
    fill(u[a], a + 1, b);
  }
  halo.exchange("velocity", u);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(count_wrong(u[a], a + 1, b, s), 0) << "component " << a;

  // messages: one per direction of each axis that has a neighbour rank other than this one
  int expected = 0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side)
      expected += halo.has_neighbour(a, side) && s.decomposition.procs()[a] > 1 ? 1 : 0;
  EXPECT_EQ(halo.counters().at("scalar").messages, expected);
  EXPECT_EQ(halo.counters().at("velocity").messages, expected);
  EXPECT_EQ(halo.counters().at("velocity").bytes, 3 * halo.counters().at("scalar").bytes);
}

void check_exchange(const std::array<bool, 3>& periodic) {
  for (int split = 0; split < 3; ++split) check_exchange(periodic, split);
}

TEST(Halo, ClosedBoxFillsSharedGhostsOnly) {
  check_exchange({false, false, false});
}

TEST(Halo, PeriodicAxesFillImages) {
  check_exchange({true, true, false});
  check_exchange({true, true, true});
}

}  // namespace
}  // namespace movbed::fluid
