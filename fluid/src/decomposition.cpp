// Block decomposition of the grid (see decomposition.h).
#include "movbed/fluid/decomposition.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace movbed::fluid {
namespace {

const char* const kAxis[3] = {"x", "y", "z"};

// A lone block may be thinner (a quasi-2-D case one cell thick); split blocks must not.
void check_widths(const std::vector<int>& cuts, int axis, int min_cells) {
  if (cuts.size() <= 2) return;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
    if (cuts[p + 1] - cuts[p] < min_cells)
      throw std::invalid_argument(std::string("decomposition: block ") + std::to_string(p) +
                                  " along " + kAxis[axis] + " has " +
                                  std::to_string(cuts[p + 1] - cuts[p]) + " cells, fewer than " +
                                  std::to_string(min_cells) + "; use fewer ranks along " +
                                  kAxis[axis] + " or a finer grid");
}

}  // namespace

Decomposition::Decomposition(const Index3& procs, std::array<std::vector<int>, 3> cuts)
    : procs_(procs), cuts_(std::move(cuts)) {}

Decomposition Decomposition::even(const Grid& grid, const Index3& procs, int min_cells) {
  std::array<std::vector<int>, 3> cuts;
  for (int a = 0; a < 3; ++a) {
    if (procs[a] < 1)
      throw std::invalid_argument(std::string("decomposition: ranks along ") + kAxis[a] +
                                  " must be >= 1, got " + std::to_string(procs[a]));
    const int n = grid.cells[a], base = n / procs[a], extra = n % procs[a];
    cuts[a].push_back(0);
    for (int p = 0; p < procs[a]; ++p) cuts[a].push_back(cuts[a].back() + base + (p < extra));
    check_widths(cuts[a], a, min_cells);
  }
  return Decomposition(procs, std::move(cuts));
}

Decomposition Decomposition::at_planes(const Grid& grid,
                                       const std::array<std::vector<double>, 3>& planes,
                                       int min_cells) {
  std::array<std::vector<int>, 3> cuts;
  Index3 procs{};
  for (int a = 0; a < 3; ++a) {
    cuts[a].push_back(0);
    for (double x : planes[a]) {
      if (!(x > grid.lower[a] && x < grid.upper(a)))
        throw std::invalid_argument(std::string("decomposition: cut plane ") + std::to_string(x) +
                                    " lies outside the domain along " + kAxis[a]);
      const int face = static_cast<int>(std::lround((x - grid.lower[a]) / grid.spacing[a]));
      if (face <= cuts[a].back())
        throw std::invalid_argument(std::string("decomposition: cut planes along ") + kAxis[a] +
                                    " are not ascending by at least one cell (at " +
                                    std::to_string(x) + ")");
      cuts[a].push_back(face);
    }
    cuts[a].push_back(grid.cells[a]);
    procs[a] = static_cast<int>(cuts[a].size()) - 1;
    check_widths(cuts[a], a, min_cells);
  }
  return Decomposition(procs, std::move(cuts));
}

Block Decomposition::block(const Index3& coords) const {
  Block b;
  for (int a = 0; a < 3; ++a) {
    if (coords[a] < 0 || coords[a] >= procs_[a])
      throw std::out_of_range("decomposition: block coordinates out of range");
    b.lo[a] = cuts_[a][coords[a]];
    b.hi[a] = cuts_[a][coords[a] + 1];
  }
  return b;
}

}  // namespace movbed::fluid
