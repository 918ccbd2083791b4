// The share of a loop of n items that the calling OpenMP thread takes inside a parallel region:
// a contiguous range, the ranges in thread order (as schedule(static) gives them, but written
// out, because some loops rely on that order). Outside a region, or without OpenMP: [0, n).
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace movbed::clump {

inline std::pair<int, int> thread_range(int n) {
  int parts = 1, me = 0;
#ifdef _OPENMP
  parts = omp_get_num_threads(), me = omp_get_thread_num();
#endif
  return {static_cast<int>(static_cast<long>(n) * me / parts),
          static_cast<int>(static_cast<long>(n) * (me + 1) / parts)};
}

// The calling thread's number in its team, and the team's size (0 and 1 outside a parallel
// region or without OpenMP).
inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// The thread whose thread_range(n) holds item (0 <= item < n) in a team of `parts`: the t with
// n t / parts <= item < n (t + 1) / parts (integer division).
inline int thread_of(int item, int n, int parts) {
  return static_cast<int>(((static_cast<long>(item) + 1) * parts - 1) / n);
}

// The first item of each thread's range when `total` items are shared out in thread order by
// measured cost: thread t's share is proportional to 1 / rate[t] (its seconds per item); equal
// shares until every thread has a rate (> 0). bounds gets rate.size() + 1 entries, from 0 to
// total, non-decreasing.
template <class Int>
void split_by_rate(const std::vector<double>& rate, Int total, std::vector<Int>& bounds) {
  const int parts = static_cast<int>(rate.size());
  const bool measured = std::all_of(rate.begin(), rate.end(), [](double r) { return r > 0.0; });
  double speed = 0.0;
  for (int t = 0; t < parts && measured; ++t) speed += 1.0 / rate[t];
  bounds.assign(parts + 1, total);
  double before = 0.0;
  for (int t = 0; t < parts; ++t) {
    bounds[t] = measured
                    ? static_cast<Int>(std::lround(static_cast<double>(total) * (before / speed)))
                    : static_cast<Int>(static_cast<long>(total) * t / parts);
    if (measured) before += 1.0 / rate[t];
  }
  bounds[0] = 0;
  for (int t = 1; t <= parts; ++t) bounds[t] = std::min(total, std::max(bounds[t], bounds[t - 1]));
}

}  // namespace movbed::clump
