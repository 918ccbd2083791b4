// The sorted-grid search's distance test over a run of spheres (see near_mask.h).
#include "movbed/clump/near_mask.h"

#include <immintrin.h>

#include <initializer_list>

namespace movbed::clump {
namespace {

// One sphere: the test of near_mask.h.
inline bool near(const SphereColumns& s, int q, const NearQuery& p) {
  const double dx = p.x - s.x[q], dy = p.y - s.y[q], dz = p.z - s.z[q];
  const double reach = p.r + s.r[q] + p.skin;
  return dx * dx + dy * dy + dz * dz < reach * reach;
}

std::uint64_t near_scalar(const SphereColumns& s, int q0, int n, const NearQuery& p) {
  std::uint64_t mask = 0;
  for (int k = 0; k < n; ++k) mask |= static_cast<std::uint64_t>(near(s, q0 + k, p)) << k;
  return mask;
}

// Four spheres per step; the last n % 4 one by one.
__attribute__((target("avx2"))) std::uint64_t near_avx2(const SphereColumns& s, int q0, int n,
                                                        const NearQuery& p) {
  const __m256d px = _mm256_set1_pd(p.x), py = _mm256_set1_pd(p.y), pz = _mm256_set1_pd(p.z);
  const __m256d pr = _mm256_set1_pd(p.r), skin = _mm256_set1_pd(p.skin);
  std::uint64_t mask = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const int q = q0 + k;
    const __m256d dx = _mm256_sub_pd(px, _mm256_loadu_pd(s.x + q));
    const __m256d dy = _mm256_sub_pd(py, _mm256_loadu_pd(s.y + q));
    const __m256d dz = _mm256_sub_pd(pz, _mm256_loadu_pd(s.z + q));
    const __m256d reach = _mm256_add_pd(_mm256_add_pd(pr, _mm256_loadu_pd(s.r + q)), skin);
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const int hit = _mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ));
    mask |= static_cast<std::uint64_t>(hit) << k;
  }
  for (; k < n; ++k) mask |= static_cast<std::uint64_t>(near(s, q0 + k, p)) << k;
  return mask;
}

// Eight spheres per step, the last step masked (no load past the run).
__attribute__((target("avx512f"))) std::uint64_t near_avx512(const SphereColumns& s, int q0, int n,
                                                             const NearQuery& p) {
  const __m512d px = _mm512_set1_pd(p.x), py = _mm512_set1_pd(p.y), pz = _mm512_set1_pd(p.z);
  const __m512d pr = _mm512_set1_pd(p.r), skin = _mm512_set1_pd(p.skin);
  std::uint64_t mask = 0;
  for (int k = 0; k < n; k += 8) {
    const int q = q0 + k;
    const __mmask8 live = n - k >= 8 ? 0xff : static_cast<__mmask8>((1u << (n - k)) - 1);
    const __m512d dx = _mm512_sub_pd(px, _mm512_maskz_loadu_pd(live, s.x + q));
    const __m512d dy = _mm512_sub_pd(py, _mm512_maskz_loadu_pd(live, s.y + q));
    const __m512d dz = _mm512_sub_pd(pz, _mm512_maskz_loadu_pd(live, s.z + q));
    const __m512d reach =
        _mm512_add_pd(_mm512_add_pd(pr, _mm512_maskz_loadu_pd(live, s.r + q)), skin);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __mmask8 hit = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
    mask |= static_cast<std::uint64_t>(hit) << k;
  }
  return mask;
}

}  // namespace

NearMaskFn near_mask_kernel(NearMaskIsa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case NearMaskIsa::avx512:
      return __builtin_cpu_supports("avx512f") ? near_avx512 : nullptr;
    case NearMaskIsa::avx2:
      return __builtin_cpu_supports("avx2") ? near_avx2 : nullptr;
    case NearMaskIsa::scalar:
      break;
  }
  return near_scalar;
}

NearMaskFn near_mask() {
  static const NearMaskFn widest = [] {
    for (const NearMaskIsa isa : {NearMaskIsa::avx512, NearMaskIsa::avx2})
      if (const NearMaskFn kernel = near_mask_kernel(isa)) return kernel;
    return near_scalar;
  }();
  return widest;
}

}  // namespace movbed::clump
