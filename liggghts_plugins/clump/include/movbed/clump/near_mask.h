// The distance test of the sorted-grid search (sorted_grid.cpp), for the runs of consecutive
// sorted spheres in the cells near one sphere at once: which of them lie within its reach.
// Vectorised where the CPU has AVX-512 or AVX2 (chosen at run time), with the same bits as the
// scalar loop: the same operations in the same order, no fused multiply-add (the clump core is
// built with -ffp-contract=off), and a comparison that is false for NaN.
#pragma once

#include <cstdint>

namespace movbed::clump {

// Sphere centres and radii, one array per coordinate (the grid's sorted copies).
struct SphereColumns {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const double* r = nullptr;
};

// The sphere searched from: its centre, radius and the search skin.
struct NearQuery {
  double x = 0, y = 0, z = 0, r = 0, skin = 0;
};

// A run of consecutive sorted spheres [first, last).
struct NearRange {
  int first = 0, last = 0;
};

// The spheres q of ranges[0, count) within reach of the query,
//   dx * dx + dy * dy + dz * dz < reach * reach, d = query - sphere, reach = (r + r_q) + skin,
// written to `out` range by range, each in increasing q; returns how many. `out` holds at
// least the spheres of all the ranges plus kNearSlack (a kernel may store whole vectors).
// One call per searched sphere: the query's values are loaded once for all its cells.
using NearListFn = int (*)(const SphereColumns& spheres, const NearRange* ranges, int count,
                           const NearQuery& query, int* out);
constexpr int kNearSlack = 16;

enum class NearMaskIsa { scalar, avx2, avx512 };

// The kernel for one instruction set; nullptr if this CPU does not have it.
NearListFn near_list_kernel(NearMaskIsa isa);

// The widest kernel this CPU has (decided once).
NearListFn near_list();

}  // namespace movbed::clump
