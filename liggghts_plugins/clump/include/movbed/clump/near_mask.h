// The distance test of the sorted-grid search (sorted_grid.cpp), for a run of consecutive sorted
// spheres at once: which of them lie within reach of one sphere. Vectorised where the CPU has
// AVX-512 or AVX2 (chosen at run time), with the same bits as the scalar loop: the same
// operations in the same order, no fused multiply-add (the clump core is built with
// -ffp-contract=off), and a comparison that is false for NaN.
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

// Bit k set if sphere q0 + k is within reach, 0 <= k < n <= 64:
//   dx * dx + dy * dy + dz * dz < reach * reach, d = query - sphere, reach = (r + r_q) + skin.
using NearMaskFn = std::uint64_t (*)(const SphereColumns& spheres, int q0, int n,
                                     const NearQuery& query);

enum class NearMaskIsa { scalar, avx2, avx512 };

// The kernel for one instruction set; nullptr if this CPU does not have it.
NearMaskFn near_mask_kernel(NearMaskIsa isa);

// The widest kernel this CPU has (decided once).
NearMaskFn near_mask();

}  // namespace movbed::clump
