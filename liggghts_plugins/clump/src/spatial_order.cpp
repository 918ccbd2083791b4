// Locality orders (see spatial_order.h).
#include "movbed/clump/spatial_order.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "movbed/clump/counting_sort.h"
#include "movbed/clump/thread_range.h"

namespace movbed::clump {
namespace {

// Spreads the low 21 bits of v to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

// NOTE: until 2026-12-24 z was the highest bit in every box. The threads' equal shares of the
// sphere order and of the clump order were then cut across z: on the bench bed (1.2 x 0.8 x
// 0.29 m) a cut of 0.96 m^2 through the middle of the bed, against 0.23 m^2 across x, and every
// contact across the cut is read by both cores. Hand runs (bench/dem_vs_stock scenes, 2000
// steps, history liggghts, the cores 370-460 ns apart, alternating with the z-first binary):
// the bed on 2 threads 1.76-1.84 s against 2.04-2.13 s (contacts 0.69 against 0.86-0.89 s,
// placement 0.21-0.22 against 0.27-0.29 s), on 1 thread 2.93-2.96 against 2.94-3.07 s; the rain
// on 2 threads 4.10-4.15 against 4.42-4.53 s. An offline count on the bed: 5.5 % of the spheres
// had their clump in the other thread's half than their place in the sorted order, 0.8 % with
// the longest axis first. (Shares of the clumps and atoms aligned to the pair loop's ranges,
// which the measured speeds move off the middle, were not faster on either order: the body
// stages then lost their balance, on the bed with z first 0.20 against 0.17 s for the
// integration; with x first the bed took 1.80-1.89 s against 1.81-1.83 s.) Stock's numbers
// per clump stay bit-identical (styles.multisphere_pgs.bed); the settled bed's bulk differs
// from stock's by 0.64, 0.25 and 0.75 % (bed_settled, limit 1 %).
std::array<int, 3> MortonOrder::axis_shifts(const double extent[3]) {
  // the longest axis gets shift 2 (the highest bit of each triple), ties as for a cube (z, y, x)
  std::array<int, 3> shift{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (b != a && (extent[a] > extent[b] || (extent[a] == extent[b] && a > b))) ++shift[a];
  return shift;
}

std::uint64_t MortonOrder::code(const double* x, const double lo[3], const double extent[3],
                                const std::array<int, 3>& shift) {
  std::uint64_t c = 0;
  for (int a = 0; a < 3; ++a) {
    const double u = extent[a] > 0 ? (x[a] - lo[a]) / extent[a] : 0.0;
    const auto q = static_cast<std::uint64_t>(std::clamp(u, 0.0, 1.0) * 2097151.0);
    c |= spread_bits(q) << shift[a];
  }
  return c;
}

const std::vector<int>& MortonOrder::sort(const double* x, int n, int stride, const double lo[3],
                                          const double extent[3], int threads,
                                          const std::array<int, 3>* given) {
  codes_.resize(n);
  const std::array<int, 3> shift = given ? *given : axis_shifts(extent);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i)
    codes_[i] = code(x + static_cast<std::size_t>(i) * stride, lo, extent, shift);
  return sort_keys(codes_, threads);
}

// Indices first .. first + count - 1 sorted by key into out (as sort_keys).
void MortonOrder::sort_part(const std::uint64_t* keys, int first, int count, int* out, Scratch& s) {
  constexpr int kDigitBits = 11, kPasses = 3, kShortRun = 32;
  const int n = count;
  if (n == 0) return;
  std::uint64_t any = 0;
  for (int k = 0; k < n; ++k) any |= keys[first + k];
  const int used = any == 0 ? 0 : 64 - __builtin_clzll(any);  // bits up to the highest set one
  const int low = std::max(0, used - kDigitBits * kPasses);
  std::vector<int>& order = s.order;
  order.resize(n);
  for (int i = 0; i < n; ++i) order[i] = first + i;
  s.digit.resize(n);
  s.next.resize(n);
  for (int shift = low; shift < used; shift += kDigitBits) {
    for (int k = 0; k < n; ++k)
      s.digit[k] = static_cast<int>(keys[order[k]] >> shift & ((1u << kDigitBits) - 1));
    group_by_key(s.digit.data(), n, 1 << kDigitBits, s.digit_start, s.grouped);
    for (int k = 0; k < n; ++k) s.next[k] = order[s.grouped[k]];
    order.swap(s.next);
  }
  if (low > 0) {
    const auto before = [&](int a, int b) { return keys[a] < keys[b]; };
    for (int a = 0; a < n;) {  // the runs of equal high bits, in index order: by the whole key
      const std::uint64_t high = keys[order[a]] >> low;
      int b = a + 1;
      while (b < n && keys[order[b]] >> low == high) ++b;
      if (b - a > kShortRun) {
        std::stable_sort(order.begin() + a, order.begin() + b, before);
      } else {
        for (int k = a + 1; k < b; ++k)  // insertion sort: equal keys keep their order
          for (int m = k; m > a && before(order[m], order[m - 1]); --m)
            std::swap(order[m], order[m - 1]);
      }
      a = b;
    }
  }
  std::copy(order.begin(), order.end(), out);
}

namespace {

// Of the stable merge of sorted runs a[0, na) and b[0, nb) (keys by index; a's first on
// equal keys): how many of the first k outputs come from a.
int merge_rank(const std::uint64_t* keys, const int* a, int na, const int* b, int nb, int k) {
  int lo = std::max(0, k - nb), hi = std::min(k, na);
  while (lo < hi) {  // the least i with b[k - i - 1] < a[i] (b's key strictly below a's)
    const int i = lo + (hi - lo) / 2;
    if (keys[b[k - i - 1]] < keys[a[i]])
      hi = i;
    else
      lo = i + 1;
  }
  return lo;
}

}  // namespace

// NOTE: until 2026-12-24 on one thread only: 0.05 s of the rain's 0.70 s of pair rebuilds on 2
// threads (hand runs, bench rain, 1000 steps, history liggghts; 0.067 s on one thread). Earlier
// threaded counting sorts were slower (below); here each thread's sort works on its own part and
// scratch, and the merge reads both parts once, in sequence, writing its own range. A
// stand-alone timing on the rain's 48,982 spheres after 600 steps (best of 60 calls, runs
// alternating, a busy host): sort_keys 0.32 ms on 2 threads against 0.58 ms on one; sort with
// the codes 0.74-0.88 ms against 1.37-1.40 ms (the same order).
// NOTE: a threaded counting sort (per-thread counts of each thread's part, the
// offsets summed over the threads, each thread placing its part: the same order) made the
// rain scene's Morton sorts slower on 2 threads, 0.285 against 0.131 s over its 155 rebuilds,
// and the pair sort of fix multisphere/pgs 0.097 against 0.065 s (hand runs 2026-12-24, bench
// rain, history liggghts, the cores about 400 ns apart): each thread's scatter writes all over
// the output, into lines the other core holds. Nor with the threads' counting sort of
// group_by_key (each thread its range of the digits, writing only its part of the output):
// 0.32 against 0.11 s for the rain's Morton sorts with their codes (hand runs 2026-12-24),
// since each pass gathers at random from the order that both cores wrote in the pass before.
// The radix sort takes the highest kPasses x kDigitBits bits in use (a 2048-entry count, in L1),
// and then sorts each run of keys equal in those bits by the whole key (stable; such runs are
// points within one 1/2048 of the box along every axis, rarely more than one): the order of a
// full sort of the keys. Until 2026-12-24 it ran 4 passes of 16 bits (65,536 counts each):
// 0.088 against 0.065 s for 155 sorts of 49,000 random codes (a hand run on this machine, the
// same order).
// A single counting sort into about n / 4 buckets of the highest bits, each bucket then
// sorted by the whole key, took 0.26 s on codes denser at low z, as in a bed: dense cells make
// long buckets.
const std::vector<int>& MortonOrder::sort_keys(const std::vector<std::uint64_t>& keys,
                                               int threads) {
  constexpr int kThreadedKeys = 16384;
  const int n = static_cast<int>(keys.size());
  order_.resize(n);
  if (threads <= 1 || n < kThreadedKeys) {
    if (scratch_.empty()) scratch_.resize(1);
    sort_part(keys.data(), 0, n, order_.data(), scratch_[0]);
    return order_;
  }
  if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(threads);
  merged_.resize(n);
  int team = 1;
#pragma omp parallel num_threads(threads)
  {
#pragma omp single
    team = team_size();  // (a barrier)
    const int me = thread_index();
    const auto part = [&](int t) { return static_cast<int>(static_cast<long>(n) * t / team); };
    sort_part(keys.data(), part(me), part(me + 1) - part(me), order_.data() + part(me),
              scratch_[me]);
    // rounds of merges of neighbouring runs (runs of `width` parts), each merge shared out over
    // the whole team by output position
    int* from = order_.data();
    int* to = merged_.data();
    for (int width = 1; width < team; width *= 2) {
#pragma omp barrier
      for (int first = 0; first < team; first += 2 * width) {
        const int a0 = part(first), a1 = part(std::min(team, first + width));
        const int b1 = part(std::min(team, first + 2 * width));
        const int na = a1 - a0, nb = b1 - a1, total = na + nb;
        const int k0 = static_cast<int>(static_cast<long>(total) * me / team);
        const int k1 = static_cast<int>(static_cast<long>(total) * (me + 1) / team);
        int i = merge_rank(keys.data(), from + a0, na, from + a1, nb, k0);
        int j = k0 - i;
        const int i_end = merge_rank(keys.data(), from + a0, na, from + a1, nb, k1);
        const int j_end = k1 - i_end;
        int* out = to + a0 + k0;
        while (i < i_end && j < j_end)
          *out++ = keys[from[a1 + j]] < keys[from[a0 + i]] ? from[a1 + j++] : from[a0 + i++];
        while (i < i_end) *out++ = from[a0 + i++];
        while (j < j_end) *out++ = from[a1 + j++];
      }
      std::swap(from, to);
    }
#pragma omp barrier
#pragma omp single
    if (from != order_.data()) order_.swap(merged_);
  }
  return order_;
}

void order_clumps(const double* centres, const int* count, int nbody, const int* atom_body,
                  int natoms, MortonOrder& morton, ClumpOrder& out) {
  double lo[3] = {0, 0, 0}, extent[3] = {0, 0, 0};
  if (nbody > 0) {
    double hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = centres[a];
    for (int b = 1; b < nbody; ++b)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], centres[3 * b + a]);
        hi[a] = std::max(hi[a], centres[3 * b + a]);
      }
    for (int a = 0; a < 3; ++a) extent[a] = hi[a] - lo[a];
  }
  // NOTE: the sphere count is in the key because fix multisphere/pgs loops over each clump's
  // spheres (placement, clump sums), and the end of that loop is mispredicted whenever the
  // count changes. In a pure Morton order of the centres (hand runs 2026-12-23, bench bed, 1000
  // steps, one pinned core) the placement took 0.195 s against 0.171 s in insertion order and
  // the clump sums 0.146 against 0.134 s; with the count inside cells of 8 (or 64) per axis,
  // 0.171-0.173 and 0.134-0.136 s, the gather (0.061 against 0.070 s) and contacts gains kept.
  // 2^levels coarse cells per axis, 8^levels about nbody / 100; the key: the coarse cell's
  // Morton code (the top 3 levels bits of the point's), the sphere count (8 bits, larger counts
  // as 255), then the rest of the point's code.
  const int levels =
      nbody > 100
          ? std::min(7, static_cast<int>(std::lround(std::log(nbody / 100.0) / std::log(8.0))))
          : 0;
  const int coarse_bits = 3 * levels, fine_shift = 63 - coarse_bits;
  std::vector<std::uint64_t> keys(nbody);
  const std::array<int, 3> shift = out.shift = MortonOrder::axis_shifts(extent);
  for (int b = 0; b < nbody; ++b) {
    const std::uint64_t c = MortonOrder::code(centres + 3 * b, lo, extent, shift);
    const std::uint64_t coarse = coarse_bits > 0 ? c >> fine_shift : 0;
    const std::uint64_t fine = c & ((std::uint64_t{1} << fine_shift) - 1);
    const auto spheres = static_cast<std::uint64_t>(std::clamp(count[b], 0, 255));
    keys[b] = (coarse_bits > 0 ? coarse << (64 - coarse_bits) : 0) | spheres << (56 - coarse_bits) |
              fine >> 7;
  }
  out.bodies = morton.sort_keys(keys);
  std::vector<int> position(nbody), key(natoms);
  for (int k = 0; k < nbody; ++k) position[out.bodies[k]] = k;
  for (int i = 0; i < natoms; ++i) key[i] = atom_body[i] >= 0 ? position[atom_body[i]] : nbody;
  std::vector<int> start;
  group_by_key(key.data(), natoms, nbody + 1, start, out.atoms);
}

}  // namespace movbed::clump
