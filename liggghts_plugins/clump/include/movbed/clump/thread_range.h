// The share of a loop of n items that the calling OpenMP thread takes inside a parallel region:
// a contiguous range, the ranges in thread order (as schedule(static) gives them, but written
// out, because some loops rely on that order). Outside a region, or without OpenMP: [0, n).
#pragma once

#include <utility>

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

}  // namespace movbed::clump
