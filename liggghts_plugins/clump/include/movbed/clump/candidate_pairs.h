// The candidate pairs of a pair-table rebuild, found again only where spheres moved. A full
// search (SortedGrid::find_pairs) with the skin widened by 2 x kMargin x skin is kept with the
// positions it was made at. At a later rebuild on the same spheres, every sphere that has moved
// less than kMargin x skin since then is "still": a pair of two still spheres within reach now
// (|x_i - x_j| < r_i + r_j + skin) was within r_i + r_j + skin + 2 kMargin skin then, so it is
// in the kept list, and is taken from there after a distance test; the pairs with a sphere
// that moved more are searched from those spheres on the grid (SortedGrid::find_pairs_of).
// The result is the full search's set of pairs (in another order: fix multisphere/pgs sorts
// them by their ends' ranks, so the pair table is the same). A full search again when
// more than kMovingLimit of the spheres moved, or the spheres changed. On a bed with a few
// clumps moving (the bench's raining cloud) the search then costs a fraction of a full one.
// NOTE: a full search because the spheres changed uses the skin itself, not the wide one, and
// the next rebuild on the same spheres searches everything again, widened. At 2 ranks the
// ghosts of the bench's raining cloud change at most rebuilds (266 of 312 searched every
// sphere), and with every such search widened 2 ranks gained 1.27 over 1 rank (1.73 with the
// full search in the bench run before; bench/dem_vs_stock/run.sh, 2026-12-23); with the plain
// skin after a change, search moved gains 1.04 over the full search at 2 ranks (dem.md).
#pragma once

#include <vector>

#include "movbed/clump/sorted_grid.h"

namespace movbed::clump {

class CandidatePairs {
 public:
  static constexpr double kMargin = 0.25;       // of the skin
  static constexpr double kMovingLimit = 0.25;  // of the spheres

  // The candidate pairs of `s` within `skin` (as SortedGrid::find_pairs, as sphere indices
  // interleaved), into `pairs`. `grid` is built on `s` here (its locality order is the caller's
  // to use). same_spheres: `s` holds the spheres of the last full search, in the same order
  // (the positions may differ). only_full: every call a full search with `skin` itself, nothing
  // kept (a cross-check). The pairs and their order do not depend on `threads`. Throws as
  // SortedGrid::build.
  void find(const SphereSet& s, double skin, bool same_spheres, SortedGrid& grid,
            std::vector<int>& pairs, int threads = 1, bool only_full = false);
  bool last_full() const { return last_full_; }
  long full_searches() const { return full_searches_; }

 private:
  std::vector<int> kept_;       // pairs of the last full search (sphere indices), wide skin
  std::vector<double> anchor_;  // positions at the last full search (3 per sphere)
  std::vector<char> moving_;    // per sphere: moved kMargin x skin or more since then
  double kept_skin_ = -1;       // the skin the kept list was searched for (its wide skin)
  std::vector<std::vector<int>> parts_;  // per thread
  bool last_full_ = true;
  long full_searches_ = 0;
};

}  // namespace movbed::clump
