// Candidate pairs found again only where spheres moved (see candidate_pairs.h).
#include "movbed/clump/candidate_pairs.h"

#include <algorithm>
#include <cstddef>

#include "movbed/clump/thread_range.h"

namespace movbed::clump {
namespace {

// Sorted positions to sphere indices (order: the grid's).
void relabel(const std::vector<int>& order, std::vector<int>& pairs, int threads) {
  const int n = static_cast<int>(pairs.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int k = 0; k < n; ++k) pairs[k] = order[pairs[k]];
}

}  // namespace

void CandidatePairs::find(const SphereSet& s, double skin, const int* previous, SortedGrid& grid,
                          std::vector<int>& pairs, int threads, bool only_full) {
  pairs.clear();
  if (only_full) {
    ++full_searches_;
    last_full_ = true;
    kept_.clear();
    kept_skin_ = -1;
    grid.build(s, skin, threads);
    grid.find_pairs(pairs, threads);
    relabel(grid.order(), pairs, threads);
    return;
  }
  const double wide = skin * (1.0 + 2.0 * kMargin);
  const int n_kept_spheres = static_cast<int>(anchor_.size() / 3);
  bool full = previous == nullptr || kept_skin_ != wide;
  if (!full) {
    // the spheres of the last full search now: each taken by one sphere at most
    now_.assign(n_kept_spheres, -1);
    for (int i = 0; i < s.n; ++i) {
      const int k = previous[i];
      if (k < 0 || k >= n_kept_spheres) continue;
      now_[k] = now_[k] == -1 ? i : -2;
    }
    for (int& i : now_) i = std::max(i, -1);
    // not still: new, owned now and a ghost then, or moved kMargin x skin or more (with a
    // margin for rounding)
    const double limit = kMargin * skin * (1.0 - 1e-9), limit_sq = limit * limit;
    moving_.assign(s.n, 1);
    int still = 0;
    for (int k = 0; k < n_kept_spheres; ++k) {
      const int i = now_[k];
      if (i < 0 || (i < s.n_owned && k >= kept_owned_)) continue;
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double d = s.x[3 * i + a] - anchor_[3 * static_cast<std::size_t>(k) + a];
        d2 += d * d;
      }
      if (d2 < limit_sq) moving_[i] = 0, ++still;
    }
    full = s.n - still > kMovingLimit * s.n;
  }
  last_full_ = full;
  if (full) {
    ++full_searches_;
    // Spheres not known (the set-up of a run): search with the skin itself, as a plain search
    // would, and widen at the next rebuild (NOTE in candidate_pairs.h).
    const double search_skin = previous != nullptr || anchor_.empty() ? wide : skin;
    grid.build(s, search_skin, threads);
    kept_.clear();
    grid.find_pairs(kept_, threads);
    relabel(grid.order(), kept_, threads);
    anchor_.assign(s.x, s.x + 3 * static_cast<std::size_t>(s.n));
    kept_owned_ = s.n_owned;
    kept_skin_ = search_skin;
    now_.resize(s.n);
    for (int i = 0; i < s.n; ++i) now_[i] = i;
    moving_.assign(s.n, 0);
  } else {
    grid.build(s, skin, threads);
    grid.moving_positions(moving_, moving_positions_);
  }
  // The kept pairs of two still spheres (all of them after a full search) within reach now, at
  // least one owned now, then (not after a full search) the pairs of the moving spheres: in
  // chunks of each (kStillChunk kept pairs, kMovingChunk moving spheres), which threads take as
  // they come free, each into its own list, the chunks joined in order.
  const int nkept = static_cast<int>(kept_.size() / 2);
  const int nmoving = full ? 0 : static_cast<int>(moving_positions_.size());
  const int still_chunks = (nkept + kStillChunk - 1) / kStillChunk;
  const int chunks = still_chunks + (nmoving + kMovingChunk - 1) / kMovingChunk;
  const auto work = [&](int c, std::vector<int>& out) {
    if (c < still_chunks) {
      const int last = std::min(nkept, (c + 1) * kStillChunk);
      for (int k = c * kStillChunk; k < last; ++k) {
        const int i = now_[kept_[2 * static_cast<std::size_t>(k)]];
        const int j = now_[kept_[2 * static_cast<std::size_t>(k) + 1]];
        if (i < 0 || j < 0 || moving_[i] || moving_[j]) continue;
        if (i >= s.n_owned && j >= s.n_owned) continue;  // both ghosts now
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double d = s.x[3 * i + a] - s.x[3 * j + a];
          d2 += d * d;
        }
        const double reach = s.radius[i] + s.radius[j] + skin;
        if (d2 < reach * reach) {
          out.push_back(i);
          out.push_back(j);
        }
      }
    } else {  // (in a raining cloud the moving spheres are together in one part of the sorted
              // order)
      const int first = (c - still_chunks) * kMovingChunk;
      const int count = std::min(kMovingChunk, nmoving - first);
      grid.find_pairs_of(moving_, moving_positions_.data() + first, count, out);
    }
  };
  chunked_.run(chunks, threads, work, pairs);
}

void spheres_within_reach(const SphereSet& s, const double lo[3], const double hi[3], double skin,
                          std::vector<int>& keep) {
  double r_max = 0.0;
  for (int i = 0; i < s.n_owned; ++i) r_max = std::max(r_max, s.radius[i]);
  const double margin = r_max + 2.0 * skin;
  keep.clear();
  for (int i = 0; i < s.n; ++i) {
    if (i >= s.n_owned) {
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double x = s.x[3 * static_cast<std::size_t>(i) + a];
        const double d = std::max({lo[a] - x, x - hi[a], 0.0});
        d2 += d * d;
      }
      const double reach = s.radius[i] + margin;
      if (d2 > reach * reach) continue;
    }
    keep.push_back(i);
  }
}

}  // namespace movbed::clump
