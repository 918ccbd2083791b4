// The sorted-grid search's distance test over a run of spheres (see near_mask.h).
#include "movbed/clump/near_mask.h"

#include <immintrin.h>

#include <algorithm>
#include <initializer_list>

namespace movbed::clump {
namespace {

// One sphere: the test of near_mask.h.
inline bool near(const SphereColumns& s, int q, const NearQuery& p) {
  const double dx = p.x - s.x[q], dy = p.y - s.y[q], dz = p.z - s.z[q];
  const double reach = p.r + s.r[q] + p.skin;
  return dx * dx + dy * dy + dz * dz < reach * reach;
}

int near_scalar(const SphereColumns& s, const NearRange* ranges, int count, const NearQuery& p,
                int* out) {
  int n = 0;
  for (int r = 0; r < count; ++r)
    for (int q = ranges[r].first; q < ranges[r].last; ++q)
      if (near(s, q, p)) out[n++] = q;
  return n;
}

// Four spheres per step, the last step of a range masked (no load past it); the hits' positions
// packed by a table of the 16 masks and stored as a whole vector, also where there is none (no
// branch per hit or per vector: the NOTE at near_avx512). NOTE: until 2026-12-25 a loop over
// each vector's hits and the last spheres of a run one by one; a stand-alone timing (2026-12-25:
// 50,000 calls of 9 runs of 0-13 random spheres each, 10 times, 166,670 hits, the same hits)
// took 48.8-57.5 ms against 77.4-77.9 ms (the AVX-512 kernel 45.8-46.7 ms).
// (lane numbers of each 4-bit mask's set bits, lowest first)
alignas(16) constexpr int kPack4[16][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0},
                                           {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
                                           {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
                                           {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
__attribute__((target("avx2"))) int near_avx2(const SphereColumns& s, const NearRange* ranges,
                                              int count, const NearQuery& p, int* out) {
  const __m256d px = _mm256_set1_pd(p.x), py = _mm256_set1_pd(p.y), pz = _mm256_set1_pd(p.z);
  const __m256d pr = _mm256_set1_pd(p.r), skin = _mm256_set1_pd(p.skin);
  const __m256i lanes = _mm256_setr_epi64x(0, 1, 2, 3);
  const double *sx = s.x, *sy = s.y, *sz = s.z, *sr = s.r;  // (as near_avx512)
  int n = 0;
  for (int r = 0; r < count; ++r) {
    const int last = ranges[r].last;
    for (int q = ranges[r].first; q < last; q += 4) {
      const __m256i live = _mm256_cmpgt_epi64(_mm256_set1_epi64x(last - q), lanes);
      const __m256d dx = _mm256_sub_pd(px, _mm256_maskload_pd(sx + q, live));
      const __m256d dy = _mm256_sub_pd(py, _mm256_maskload_pd(sy + q, live));
      const __m256d dz = _mm256_sub_pd(pz, _mm256_maskload_pd(sz + q, live));
      const __m256d reach =
          _mm256_add_pd(_mm256_add_pd(pr, _mm256_maskload_pd(sr + q, live)), skin);
      const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                       _mm256_mul_pd(dz, dz));
      const __m256d in = _mm256_and_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ),
                                       _mm256_castsi256_pd(live));
      const int hit = _mm256_movemask_pd(in);
      const __m128i at = _mm_add_epi32(
          _mm_set1_epi32(q), _mm_load_si128(reinterpret_cast<const __m128i*>(kPack4[hit])));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + n), at);
      n += __builtin_popcount(static_cast<unsigned>(hit));
    }
  }
  return n;
}

// Eight spheres per step, the last step of a range masked (no load past it); the hits'
// positions packed in a register (vpcompressd) and stored as a whole vector, also where there
// is none (nothing counted: a branch on "any hit" was mispredicted at random, most of a row's
// vectors missing). NOTE: that branch taken out (2026-12-25, the stand-alone timing of the NOTE
// at SortedGrid::add_rows, one thread, 3 runs alternating) the rain's search took 9.67-9.70 ms
// against 11.18-11.21 ms, the same pairs.
// NOTE: one call per searched sphere for all its rows, against one per row with a 64-bit mask
// before (the rain's 0.6 million rows per rebuild, 6.6 spheres a row): SortedGrid::find_pairs
// on the rain's 48,982 spheres (the dump after 600 steps, 87,254 pairs, the same order), best
// of 40 calls in 6 runs alternating with the code before, took 12.6-12.9 ms against
// 13.9-14.3 ms on one thread and 7.6-9.5 ms against 8.4-10.6 ms on two (a stand-alone
// program on the clump core, -O3, 2026-12-24, busy host).
__attribute__((target("avx512f"))) int near_avx512(const SphereColumns& s, const NearRange* ranges,
                                                   int count, const NearQuery& p, int* out) {
  const __m512d px = _mm512_set1_pd(p.x), py = _mm512_set1_pd(p.y), pz = _mm512_set1_pd(p.z);
  const __m512d pr = _mm512_set1_pd(p.r), skin = _mm512_set1_pd(p.skin);
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
  // (locals: the vector stores below may alias anything, and would reload the columns' pointers)
  const double *sx = s.x, *sy = s.y, *sz = s.z, *sr = s.r;
  int n = 0;
  for (int r = 0; r < count; ++r) {
    const int last = ranges[r].last;
    for (int q = ranges[r].first; q < last; q += 8) {
      // the lanes before `last` (no branch at a run's end)
      const __mmask8 live = static_cast<__mmask8>(0xffu >> (8 - std::min(last - q, 8)));
      const __m512d dx = _mm512_sub_pd(px, _mm512_maskz_loadu_pd(live, sx + q));
      const __m512d dy = _mm512_sub_pd(py, _mm512_maskz_loadu_pd(live, sy + q));
      const __m512d dz = _mm512_sub_pd(pz, _mm512_maskz_loadu_pd(live, sz + q));
      const __m512d reach =
          _mm512_add_pd(_mm512_add_pd(pr, _mm512_maskz_loadu_pd(live, sr + q)), skin);
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                       _mm512_mul_pd(dz, dz));
      const __mmask8 hit =
          _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
      const __m512i at = _mm512_add_epi32(_mm512_set1_epi32(q), lanes);
      _mm512_storeu_si512(out + n, _mm512_maskz_compress_epi32(hit, at));
      n += __builtin_popcount(hit);
    }
  }
  return n;
}

}  // namespace

NearListFn near_list_kernel(NearMaskIsa isa) {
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

NearListFn near_list() {
  static const NearListFn widest = [] {
    for (const NearMaskIsa isa : {NearMaskIsa::avx512, NearMaskIsa::avx2})
      if (const NearListFn kernel = near_list_kernel(isa)) return kernel;
    return near_scalar;
  }();
  return widest;
}

}  // namespace movbed::clump
