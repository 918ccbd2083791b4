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

}  // namespace movbed::clump
