// Spheres in locality order (see sorted_spheres.h).
#include "movbed/clump/sorted_spheres.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "movbed/clump/thread_range.h"

namespace movbed::clump {
namespace {

// `count` doubles starting at a 64-byte boundary inside v (which gets the slack); what they hold
// is left as it was (the caller writes them all), so that no serial pass zeroes them.
double* cache_aligned(std::vector<double>& v, std::size_t count) {
  constexpr std::size_t kLine = 64;
  v.resize(count + kLine / sizeof(double));
  const auto address = reinterpret_cast<std::uintptr_t>(v.data());
  return v.data() + (kLine - address % kLine) % kLine / sizeof(double);
}

}  // namespace

void SortedSpheres::reorder(const std::vector<int>& order, const double* radius, const double* mass,
                            const int* type, const int* tag, int n_owned, int n_atoms,
                            int threads) {
  const std::size_t n = order.size();
  atom_.resize(n);
  n_atoms_ = n_atoms;
  type_.resize(n);
  tag_.resize(n);
  owned_.resize(n);
  mass_.resize(n);
  position_base_ = cache_aligned(position_, kPosition * n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t k = 0; k < n; ++k) {
    const int a = order[k];
    atom_[k] = a;
    type_[k] = type[a];
    tag_[k] = tag[a];
    owned_[k] = a < n_owned;
    position_base_[kPosition * k + 3] = radius[a];
    mass_[k] = mass[a];
  }
}

// Threads: contiguous ranges of the sorted spheres, a late thread's last blocks taken by
// another (StealingRanges).
double SortedSpheres::gather(const double* x, int threads) {
  constexpr int kGatherBlock = 1024;  // spheres
  const int n = size();
  StealingRanges share;
  share.reset_equal(n, threads, kGatherBlock);
  double moved_sq = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : moved_sq)
  {
    StealingRanges::Block block;
    while (share.next(thread_index(), block))
      for (int k = block.first; k < block.last; ++k) {
        const std::size_t a = 3 * static_cast<std::size_t>(atom_[k]);
        double* p = position_base_ + kPosition * static_cast<std::size_t>(k);
        double d2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          d2 += (x[a + d] - p[d]) * (x[a + d] - p[d]);
          p[d] = x[a + d];
        }
        moved_sq = std::max(moved_sq, d2);
      }
  }
  return std::sqrt(moved_sq);
}

SphereData SortedSpheres::view(const double* v, const double* omega) const {
  SphereData s;
  s.n = size();
  s.x = position_base_;
  s.radius = position_base_ + 3;
  s.v = v;
  s.omega = omega;
  s.mass = mass_.data();
  s.xstride = s.rstride = kPosition;
  s.vstride = 3;
  s.mstride = 1;
  s.type = type_.data();
  s.tag = tag_.data();
  s.owned = owned_.data();
  s.atom = atom_.data();
  s.n_atoms = n_atoms_;
  return s;
}

}  // namespace movbed::clump
