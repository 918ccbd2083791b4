// Counting sort of indices by key: items grouped by the group they belong to, in compressed
// rows (fix multisphere/pgs: a clump's spheres, for the force sum and for the placement, and
// its candidate pairs by their first end, and the pair table's history records by atom; the
// sorted grid: its spheres by level, then each dense level's by cell, and each pass of its radix
// sort of Morton codes).
#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "movbed/clump/thread_range.h"

namespace movbed::clump {

// Items i in [0, n) with key[i] in [0, groups) (a negative key leaves the item out) grouped by
// key, stable: items[start[g] .. start[g + 1]) are group g's, in increasing i.
// No allocation where start and items hold enough already: start[g] serves as group g's fill
// position and is set back after.
//
// With threads > 1 (and enough items), on that many OpenMP threads with the same result: each
// thread takes a contiguous range of the groups, reads every key and writes only its own
// groups' items, which are one contiguous part of `items` (a scatter of every thread into the
// whole output makes the two cores write each other's lines: the NOTE at
// MortonOrder::sort_keys). Every thread reading every key, one thread was faster than two far
// apart for the grid's levels and cells and for the pair sort (the NOTE at SortedGrid::build).
// NOTE: the other threaded counting sort (each thread counts and places its own part of the
// items, each group's offsets summed over the threads: the same order) was slower still there.
// Hand runs 2026-12-25 (bench rain, 2000 steps, history liggghts, 2 threads, the cores far
// apart, a probe build timing the parts of the 156 rebuilds): the levels 0.049-0.052 s against
// 0.022 s on one thread, the cells 0.061-0.062 against 0.030-0.031 s, the pair sort 0.062-0.064
// against 0.058-0.063 s; each thread writes lines of `items` that the other core held last.
inline void group_by_key(const int* key, int n, int groups, std::vector<int>& start,
                         std::vector<int>& items, int threads = 1) {
  constexpr int kMaxParts = 64, kThreadedItems = 4096;
  start.resize(static_cast<std::size_t>(groups) + 1);
  threads = std::min(threads, kMaxParts);
  if (threads <= 1 || n < kThreadedItems) {
    std::fill(start.begin(), start.end(), 0);
    for (int i = 0; i < n; ++i)
      if (key[i] >= 0) ++start[key[i] + 1];
    for (int g = 0; g < groups; ++g) start[g + 1] += start[g];
    items.resize(static_cast<std::size_t>(start[groups]));
    for (int i = 0; i < n; ++i)
      if (key[i] >= 0) items[start[key[i]]++] = i;  // start[g] ends at group g + 1's start
    for (int g = groups; g > 0; --g) start[g] = start[g - 1];
    start[0] = 0;
    return;
  }
  std::array<int, kMaxParts + 1> part{};  // items per thread's groups, then their offsets
#pragma omp parallel num_threads(threads)
  {
    const int team = team_size(), me = thread_index();
    const int g0 = static_cast<int>(static_cast<long>(groups) * me / team);
    const int g1 = static_cast<int>(static_cast<long>(groups) * (me + 1) / team);
    std::fill(start.begin() + g0, start.begin() + g1, 0);
    for (int i = 0; i < n; ++i)
      if (key[i] >= g0 && key[i] < g1) ++start[key[i]];
    int mine = 0;  // start[g]: the offset of group g within this thread's part
    for (int g = g0; g < g1; ++g) {
      const int count = start[g];
      start[g] = mine;
      mine += count;
    }
    part[me + 1] = mine;
#pragma omp barrier
#pragma omp single
    {
      for (int t = 0; t < team; ++t) part[t + 1] += part[t];
      items.resize(static_cast<std::size_t>(part[team]));
      start[groups] = part[team];
    }  // (a barrier)
    const int base = part[me];
    for (int g = g0; g < g1; ++g) start[g] += base;
    for (int i = 0; i < n; ++i)
      if (key[i] >= g0 && key[i] < g1) items[start[key[i]]++] = i;
    for (int g = g1 - 1; g > g0; --g) start[g] = start[g - 1];  // back to the groups' starts
    if (g1 > g0) start[g0] = base;
  }
}

}  // namespace movbed::clump
