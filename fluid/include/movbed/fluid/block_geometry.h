// What a rank knows about its block: the global grid, its cell range, which of its faces lie on
// a physical (non-periodic) boundary, and which axes are active (more than one cell globally;
// a quasi-2-D case is one cell thick and periodic along the third axis).
#pragma once

#include <array>

#include "movbed/fluid/decomposition.h"
#include "movbed/fluid/params.h"

namespace movbed::fluid {

struct BlockGeometry {
  Grid grid;
  Block block;
  Index3 n{};                                     // local cell counts
  std::array<bool, 3> active{};                   // axis has more than one global cell
  std::array<std::array<bool, 2>, 3> physical{};  // block face on a non-periodic boundary
  int threads = 1;                                // OpenMP threads of the kernels (Params)

  BlockGeometry() = default;
  BlockGeometry(const Grid& g, const Block& b, const Params& params)
      : grid(g), block(b), threads(params.threads) {
    for (int a = 0; a < 3; ++a) {
      n[a] = b.cells(a);
      active[a] = g.cells[a] > 1;
      physical[a][0] = !params.periodic(a) && b.lo[a] == 0;
      physical[a][1] = !params.periodic(a) && b.hi[a] == g.cells[a];
    }
  }
  // Cell centre of local cell (i, j, k), m.
  Real3 centre(int i, int j, int k) const {
    return {grid.lower[0] + (block.lo[0] + i + 0.5) * grid.spacing[0],
            grid.lower[1] + (block.lo[1] + j + 0.5) * grid.spacing[1],
            grid.lower[2] + (block.lo[2] + k + 0.5) * grid.spacing[2]};
  }
  double cell_volume() const { return grid.spacing[0] * grid.spacing[1] * grid.spacing[2]; }
  // Faces of component a that the momentum equation updates, [lo, hi) in local indices: the
  // block's own faces except those on a physical boundary (set by the boundary conditions).
  Index3 face_lo(int a) const {
    Index3 lo{0, 0, 0};
    if (physical[a][0]) lo[a] = 1;
    return lo;
  }
  Index3 face_hi(int /*a*/) const { return n; }
};

}  // namespace movbed::fluid
