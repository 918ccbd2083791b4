// The candidate pairs of a pair-table rebuild, found again only where spheres moved. A full
// search (SortedGrid::find_pairs) with the skin widened by 2 x kMargin x skin is kept with the
// positions it was made at. At a later rebuild every sphere that was there at that search (the
// caller says which it was: `previous`) and has moved less than kMargin x skin since is
// "still": a pair of two still spheres within reach now (|x_i - x_j| < r_i + r_j + skin) was
// within r_i + r_j + skin + 2 kMargin skin then, so it is in the kept list (unless both were
// ghosts then: a sphere owned now that was a ghost then is not still), and is taken from there
// after a distance test; the pairs with a sphere that moved more, or is new, are searched from
// those spheres on the grid (SortedGrid::find_pairs_of). The result is the full search's set of
// pairs (in another order: fix multisphere/pgs sorts them by their ends' ranks, so the pair
// table is the same). A full search again when more than kMovingLimit of the spheres are not
// still, or the caller does not know the spheres (previous == nullptr). On a bed with a few
// clumps moving (the bench's raining cloud) the search then costs a fraction of a full one, at
// 2 ranks too, where the ghosts and the owned atoms change at most rebuilds (the caller maps
// the spheres by tag).
// NOTE: a full search because the spheres are not known uses the skin itself, not the wide one,
// and the next rebuild searches everything again, widened. Before the spheres were mapped by tag,
// every rebuild at 2 ranks of the bench's raining cloud was such a search (ghosts change at most
// rebuilds), and widening each had made 2 ranks gain only 1.27 over 1 rank (bench/dem_vs_stock/
// run.sh, 2026-12-23); now it happens at the set-up of a run only.
#pragma once

#include <vector>

#include "movbed/clump/sorted_grid.h"
#include "movbed/clump/thread_range.h"

namespace movbed::clump {

class CandidatePairs {
 public:
  static constexpr double kMargin = 0.25;       // of the skin
  static constexpr double kMovingLimit = 0.25;  // of the spheres

  // The candidate pairs of `s` within `skin` (as SortedGrid::find_pairs, as sphere indices
  // interleaved), into `pairs`. `grid` is built on `s` here (its locality order is the caller's
  // to use). previous: for each sphere of `s` its index among the spheres of the last full
  // search (last_full(); -1: not among them; two spheres with one index: neither is taken as
  // that one), or nullptr if not known. only_full: every call a full search with `skin`
  // itself, nothing kept (a cross-check). The pairs and their order do not depend on
  // `threads`. Throws as SortedGrid::build.
  void find(const SphereSet& s, double skin, const int* previous, SortedGrid& grid,
            std::vector<int>& pairs, int threads = 1, bool only_full = false);
  bool last_full() const { return last_full_; }
  long full_searches() const { return full_searches_; }

 private:
  std::vector<int> kept_;       // pairs of the last full search (its sphere indices), wide skin
  std::vector<double> anchor_;  // positions at the last full search (3 per sphere)
  int kept_owned_ = 0;          // spheres [0, kept_owned_) of that search were owned
  std::vector<int> now_;        // per sphere of that search: its index now (-1: none)
  std::vector<char> moving_;    // per sphere now: not still (moved kMargin x skin or more, new)
  std::vector<int> moving_positions_;  // their sorted positions on the grid, increasing
  double kept_skin_ = -1;              // the skin the kept list was searched for (its wide skin)
  // threads: the chunks (kept pairs tested, moving spheres searched), run as threads come free
  // and joined in order
  static constexpr int kStillChunk = 4096, kMovingChunk = 256;
  OrderedChunks chunked_;
  bool last_full_ = true;
  long full_searches_ = 0;
};

// The spheres of `s` that can be in a candidate pair within `skin` (or the wider skin of
// CandidatePairs' kept list) with an owned sphere, when every owned sphere lies inside the box
// [lo, hi) or at most half the skin outside it (LIGGGHTS' subdomain at a rebuild; between two
// rebuilds an atom moves less than half the skin): every owned sphere, and each ghost within
// r_g + r_max + 2 skin of the box (r_max: the largest owned radius). Into `keep`, increasing.
void spheres_within_reach(const SphereSet& s, const double lo[3], const double hi[3], double skin,
                          std::vector<int>& keep);

}  // namespace movbed::clump
