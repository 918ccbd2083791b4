// PGS sorted-grid contact detection (see sorted_grid.h).
#include "movbed/clump/sorted_grid.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "movbed/clump/counting_sort.h"
#include "movbed/clump/thread_range.h"

namespace movbed::clump {
namespace {

// Finest level whose cell edge h_0 / 2^l still holds 2 r + skin.
int level_of(double r, double skin, double h0, int max_levels) {
  const double need = 2.0 * r + skin;
  int l = 0;
  while (l + 1 < max_levels && h0 / double(1 << (l + 1)) >= need) ++l;
  return l;
}

// A level keeps dense per-cell offsets (counting sort) unless it has far more cells than
// spheres; then it keeps only its occupied cells, sorted, and finds a cell by binary search.
constexpr std::int64_t kDenseCellsPerSphere = 8;

}  // namespace

std::int64_t SortedGrid::Level::key(int cx, int cy, int cz) const {
  return (static_cast<std::int64_t>(cz) * n[1] + cy) * n[0] + cx;
}

// Cells (lo .. hi, cy, cz) of one row are consecutive keys, so their spheres are one range of
// sorted positions, in the order the cells give them one by one.
std::pair<int, int> SortedGrid::Level::row_range(int lo, int hi, int cy, int cz) const {
  const std::int64_t first = key(lo, cy, cz), last = key(hi, cy, cz);
  if (dense) return {cell_start[first], cell_start[last + 1]};
  const auto a = std::lower_bound(keys.begin(), keys.end(), first);
  const auto b = std::upper_bound(a, keys.end(), last);
  return {cell_start[static_cast<std::size_t>(a - keys.begin())],
          cell_start[static_cast<std::size_t>(b - keys.begin())]};
}

// (x - lo) / h as a product with 1 / h, the same for the spheres' cells and for the reach boxes:
// non-decreasing in x, so a box from x - reach to x + reach holds every sphere centre between.
int SortedGrid::cell_coord(const Level& level, int axis, double x) const {
  const int c = static_cast<int>((x - lo_[axis]) * level.inv_h);
  return std::clamp(c, 0, level.n[axis] - 1);
}

double SortedGrid::set_bounds(const SphereSet& s, double skin, int threads) {
  double lo[3], hi[3], r_max = 0.0;
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = s.x[a];
  int bad = s.n;  // the first sphere with radius <= 0 or a non-finite position
  // clang-format off
#pragma omp parallel for schedule(static) num_threads(threads) \
    reduction(min : lo[:3], bad) reduction(max : hi[:3], r_max)
  // clang-format on
  for (int i = 0; i < s.n; ++i) {
    const double* xi = s.x + 3 * i;
    if (!(s.radius[i] > 0.0) || !std::isfinite(xi[0] + xi[1] + xi[2])) bad = std::min(bad, i);
    r_max = std::max(r_max, s.radius[i]);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], xi[a]);
      hi[a] = std::max(hi[a], xi[a]);
    }
  }
  if (bad < s.n)
    throw std::invalid_argument("sorted grid: sphere " + std::to_string(bad) +
                                " has radius <= 0 or a non-finite position");
  for (int a = 0; a < 3; ++a) {
    lo_[a] = lo[a];
    extent_[a] = hi[a] - lo[a];
  }
  return 2.0 * r_max + skin;
}

void SortedGrid::build(const SphereSet& s, double skin, int threads) {
  skin_ = skin;
  order_.clear();
  morton_.sort(s.x, 0, 3, lo_, extent_);  // empty until the spheres are sorted
  cell_of_.clear();
  if (s.n == 0) {
    levels_.clear();
    return;
  }
  const double h0 = set_bounds(s, skin, threads);
  level_.resize(s.n);
  int top = 0;
  double r_max[kMaxLevels] = {};
  // clang-format off
#pragma omp parallel for schedule(static) num_threads(threads) \
    reduction(max : top, r_max[:kMaxLevels])
  // clang-format on
  for (int i = 0; i < s.n; ++i) {
    level_[i] = level_of(s.radius[i], skin, h0, kMaxLevels);
    top = std::max(top, level_[i]);
    r_max[level_[i]] = std::max(r_max[level_[i]], s.radius[i]);
  }
  // the spheres level by level, each level's in index order (then sorted by cell below); the
  // levels keep their cell offsets' storage from the build before. On one thread, as the cells'
  // counting sorts below and the pair sort of fix multisphere/pgs.
  // NOTE: group_by_key on 2 threads reads every key on each (NOTE at its definition). Hand runs
  // 2026-12-25 (bench rain, 2000 steps, history liggghts, 2 threads, the cores 383-445 ns apart,
  // 2 pairs alternating, sub-stages timed in a probe build): with these three counting sorts
  // (and the others) on one thread the levels' took 0.021 s against 0.038 s, the cells' 0.030
  // against 0.041 s, the pair sort 0.053-0.054 against 0.088-0.089 s; the pair rebuild 1.40 s
  // against 1.47-1.49 s, the loop 3.53-3.55 against 3.62-3.64 s.
  group_by_key(level_.data(), s.n, top + 1, level_start_, order_, 1);
  levels_.resize(top + 1);
  for (int l = 0; l <= top; ++l) {
    Level& L = levels_[l];
    L.h = h0 / double(1 << l);
    L.inv_h = 1.0 / L.h;
    L.r_max = r_max[l];
    for (int a = 0; a < 3; ++a) L.n[a] = static_cast<int>(extent_[a] / L.h) + 1;
    L.begin = level_start_[l];
    L.end = level_start_[l + 1];
    L.dense = L.cells() <= kDenseCellsPerSphere * (L.end - L.begin) + 1024;
  }
  // each sphere's cell on its level, and the dense levels' cells as the keys of their counting
  // sorts, by sorted position
  cell_.resize(s.n);
  cell_key_.resize(s.n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int p = 0; p < s.n; ++p) {
    const int i = order_[p];
    const Level& L = levels_[level_[i]];
    const double* xi = s.x + 3 * i;
    cell_[i] = L.key(cell_coord(L, 0, xi[0]), cell_coord(L, 1, xi[1]), cell_coord(L, 2, xi[2]));
    cell_key_[p] = L.dense ? static_cast<int>(cell_[i]) : -1;
  }
  // Level by level: counting sort (dense) or sort by key (sparse), into by_cell_.
  by_cell_.resize(s.n);
  for (Level& L : levels_) sort_level(L, threads);
  order_.swap(by_cell_);
  cell_of_.resize(s.n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int p = 0; p < s.n; ++p) cell_of_[p] = cell_[order_[p]];
  gather_sorted(s, threads);
  morton_.sort(s.x, s.n, 3, lo_, extent_, threads, axes_ ? &*axes_ : nullptr);
}

void SortedGrid::set_axis_shifts(const std::array<int, 3>* shift) {
  axes_ = shift ? std::optional<std::array<int, 3>>(*shift) : std::nullopt;
}

// Writes order_[L.begin, L.end) sorted by cell (stable) to by_cell_[L.begin, L.end) and fills
// the level's cell offsets.
void SortedGrid::sort_level(Level& L, int threads) {
  const int count = L.end - L.begin;
  if (L.dense) {
    const int cells = static_cast<int>(L.cells());
    group_by_key(cell_key_.data() + L.begin, count, cells, L.cell_start, level_items_, 1);
#pragma omp parallel num_threads(threads)
    {
#pragma omp for schedule(static) nowait
      for (int j = 0; j < count; ++j) by_cell_[L.begin + j] = order_[L.begin + level_items_[j]];
#pragma omp for schedule(static)
      for (int c = 0; c <= cells; ++c) L.cell_start[c] += L.begin;
    }
    return;
  }
  auto first = by_cell_.begin() + L.begin, last = by_cell_.begin() + L.end;
  std::copy(order_.begin() + L.begin, order_.begin() + L.end, first);
  std::stable_sort(first, last, [&](int a, int b) { return cell_[a] < cell_[b]; });
  L.keys.clear();
  L.cell_start.clear();
  for (auto it = first; it != last; ++it)
    if (L.keys.empty() || L.keys.back() != cell_[*it]) {
      L.keys.push_back(cell_[*it]);
      L.cell_start.push_back(L.begin + static_cast<int>(it - first));
    }
  L.cell_start.push_back(L.end);
}

// Copies positions (one array per axis), radii, bodies and ownership into sorted order for the
// search loops.
// NOTE: unlike the counting sorts (build), this and the loop before it are faster on the
// threads: on one thread, with the cores far apart, the rain's 156 copies took 0.068-0.070 s
// against 0.038-0.039 s on two (hand runs 2026-12-25, bench rain, 2000 steps, probe build).
void SortedGrid::gather_sorted(const SphereSet& s, int threads) {
  for (std::vector<double>* column : {&xs_, &ys_, &zs_, &rs_}) column->resize(s.n);
  bodies_.resize(s.n);
  owned_.resize(s.n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int p = 0; p < s.n; ++p) {
    const int i = order_[p];
    xs_[p] = s.x[3 * i];
    ys_[p] = s.x[3 * i + 1];
    zs_[p] = s.x[3 * i + 2];
    rs_[p] = s.radius[i];
    bodies_[p] = s.body ? s.body[i] : -1;
    owned_[p] = i < s.n_owned;
  }
}

NearQuery SortedGrid::query(int p) const {
  return {xs_[p], ys_[p], zs_[p], rs_[p], skin_};
}

// Of two sorted spheres within reach, the query (ownership p_owned, body p_body: read once per
// query, since every store of a pair may alias the byte-wide flags) and q: a candidate pair (see
// find_pairs) unless both are ghosts or both belong to one body.
inline bool SortedGrid::pairable(bool p_owned, int p_body, int q) const {
  if (!(p_owned || owned_[q])) return false;
  return p_body < 0 || p_body != bodies_[q];
}

// Calls hit(q) for each sorted sphere q of the runs ranges[0, count) within reach of the query,
// run by run, each in increasing q: the distance test over all of them in one call
// (near_mask.h).
template <class Hit>
inline void SortedGrid::for_near(const NearQuery& query, const NearRange* ranges, int count,
                                 Hit&& hit) const {
  thread_local std::vector<int> found;
  std::size_t total = kNearSlack;
  for (int k = 0; k < count; ++k)
    total += static_cast<std::size_t>(std::max(0, ranges[k].last - ranges[k].first));
  if (found.size() < total) found.resize(total);
  const SphereColumns columns{xs_.data(), ys_.data(), zs_.data(), rs_.data()};
  const int n = near_(columns, ranges, count, query, found.data());
  for (int k = 0; k < n; ++k) hit(found[k]);
}

// Cells of `level` that can hold the centre of a sphere within `reach` of x, per axis.
inline void SortedGrid::reach_box(const Level& level, const NearQuery& centre, double reach,
                                  int lo[3], int hi[3]) const {
  const double x[3] = {centre.x, centre.y, centre.z};
  for (int a = 0; a < 3; ++a) {
    lo[a] = cell_coord(level, a, x[a] - reach);
    hi[a] = cell_coord(level, a, x[a] + reach);
  }
}

// The rows of the reach box of `level` around the query (reach_box) as runs of sorted
// positions from `from` on, written to ranges[count, ...) (the storage grows where it must, and
// is never shrunk); returns the runs' new count.
// NOTE: until 2026-12-25 the runs were push_back'ed into the vector: the compiler built each run
// on the stack with two 4-byte stores and copied it with one 8-byte load, which the store buffer
// cannot forward (perf put 22 and 36 % of the two search functions' own time just after that
// load). The rain's search (its dump after 22,002 steps: 48,982 spheres, 97,021 pairs; a
// stand-alone program on the clump core, one thread, mean of 200 calls, 3 runs alternating)
// took 11.18-11.21 ms with the runs written in place against 11.42-11.57 ms (little: most of
// what perf put there was the wait for the cell offsets loaded just before); 9.17-9.21 ms with
// the two changes after it (near_mask.cpp: the NOTE at near_avx512; cell_coord multiplies by
// 1 / h), 8.36-8.42 ms with the query's flags read once per query (pairable) and the distance
// test's column pointers in locals and its lanes' mask without a branch: the same pairs in the
// same order on the bench's bed and rain dumps. In the bench rain (2000 steps, history
// liggghts, 2 alternating pairs, the cores 113 ns apart) the pair rebuild then took 2.41-2.49 s
// against 2.80-2.92 s on one thread, 1.32-1.36 s against 1.56-1.59 s on two.
inline int SortedGrid::add_rows(const Level& level, const NearQuery& centre, double reach, int from,
                                std::vector<NearRange>& ranges, int count) const {
  int lo[3], hi[3];
  reach_box(level, centre, reach, lo, hi);
  const std::size_t most =
      static_cast<std::size_t>(count) +
      static_cast<std::size_t>(hi[1] - lo[1] + 1) * static_cast<std::size_t>(hi[2] - lo[2] + 1);
  if (ranges.size() < most) ranges.resize(most);
  NearRange* out = ranges.data();
  for (int nz = lo[2]; nz <= hi[2]; ++nz)
    for (int ny = lo[1]; ny <= hi[1]; ++ny) {
      const std::pair<int, int> r = level.row_range(lo[0], hi[0], ny, nz);
      const int first = std::max(r.first, from);
      if (first < r.second) {
        out[count].first = first;
        out[count].last = r.second;
        ++count;
      }
    }
  return count;
}

// On one level: candidates lie within r_p + r_max(level) + skin <= h of the sphere, so in the
// at most 3 x 3 x 3 cells of its reach box (a half-width of at most one cell); later sorted
// positions only, so each pair once.
void SortedGrid::search_own_level(const Level& L, int begin, int end,
                                  std::vector<int>& pairs) const {
  thread_local std::vector<NearRange> ranges;
  for (int p = begin; p < end; ++p) {
    const NearQuery centre = query(p);
    const int runs = add_rows(L, centre, rs_[p] + L.r_max + skin_, p + 1, ranges, 0);
    const bool p_owned = owned_[p] != 0;
    const int p_body = bodies_[p];
    for_near(centre, ranges.data(), runs, [&](int q) {
      if (pairable(p_owned, p_body, q)) {
        pairs.push_back(p);
        pairs.push_back(q);
      }
    });
  }
}

// From each finer sphere to each coarser level: candidates within r_p + r_max(coarse) + skin,
// at most 3 x 3 x 3 coarse cells; every cross-level pair is found from its finer sphere only.
void SortedGrid::search_coarser_levels(int fine, int begin, int end,
                                       std::vector<int>& pairs) const {
  thread_local std::vector<NearRange> ranges;
  for (int p = begin; p < end; ++p) {
    const NearQuery centre = query(p);
    int runs = 0;
    for (int m = 0; m < fine; ++m) {
      const Level& C = levels_[m];
      if (C.end > C.begin) runs = add_rows(C, centre, rs_[p] + C.r_max + skin_, 0, ranges, runs);
    }
    const bool p_owned = owned_[p] != 0;
    const int p_body = bodies_[p];
    for_near(centre, ranges.data(), runs, [&](int q) {
      if (pairable(p_owned, p_body, q)) {
        pairs.push_back(p);
        pairs.push_back(q);
      }
    });
  }
}

void SortedGrid::moving_positions(const std::vector<char>& moving,
                                  std::vector<int>& positions) const {
  positions.clear();
  for (int p = 0; p < static_cast<int>(order_.size()); ++p)
    if (moving[order_[p]]) positions.push_back(p);
}

void SortedGrid::find_pairs_of(const std::vector<char>& moving, const int* positions, int count,
                               std::vector<int>& pairs) const {
  thread_local std::vector<NearRange> ranges;
  for (int k = 0; k < count; ++k) {
    const int p = positions[k];
    const NearQuery centre = query(p);
    int runs = 0;
    for (const Level& L : levels_)  // every level, finer ones too (reach over more cells)
      if (L.end > L.begin) runs = add_rows(L, centre, rs_[p] + L.r_max + skin_, 0, ranges, runs);
    const bool p_owned = owned_[p] != 0;
    const int p_body = bodies_[p];
    for_near(centre, ranges.data(), runs, [&](int q) {
      // a pair of two moving spheres from the lower sorted position only
      if (q == p || (q < p && moving[order_[q]])) return;
      if (pairable(p_owned, p_body, q)) {
        pairs.push_back(order_[p]);
        pairs.push_back(order_[q]);
      }
    });
  }
}

// The searches in a fixed order of phases (each level on its own, then each level against the
// coarser ones), each phase over its spheres in sorted order. With threads, each phase's spheres
// are cut into chunks of kChunk, each into its own list, and the chunks are joined in order: the
// same pairs in the same order as one thread finds them. A chunk goes first to the thread that
// copied its spheres into sorted order (gather_sorted: static shares of the sorted positions),
// which then reads lines in its own cache; a thread done with its own chunks takes the others'
// from the back (OrderedChunks::run_owned), since a search costs more in a dense bed than in a
// cloud above it and equal shares would leave one thread waiting.
// NOTE: until 2026-12-24 each thread took a contiguous part of every phase. On 2 threads perf
// (bench rain, 1000 steps, history liggghts, 400 samples per second with call graphs) then found
// the master waiting at the end of this search for the other thread in 30 of its samples, about
// 75 ms of the 3.3 s loop. From then until 2026-12-25 the threads took the chunks as they came
// free (dynamic): perf on the bench rain (busy host) counted 1.2-1.4 times the CPU time of one
// thread in the search's own functions on two. Hand runs 2026-12-25 (busy host): a build and a
// search of the rain's 48,982 spheres repeated in one process, the two ways alternating, 40
// times each: the search took 1.02-1.08 times longer with dynamic chunks than with owned ones
// (median ratio in each of 4 runs; 9-13 ms on 2 threads, 14-19 ms on 1).
// NOTE: hand runs 2026-12-25 (bench rain, 2000 steps, history liggghts, the cores 424 ns apart,
// alternating): each chunk owned (gathered, then searched first) by the thread whose half of the
// cells along the box's longest axis holds it, instead of halves of the sorted order (which run
// z slowest, so cut across z): loop 4.32 and 4.39 s against 4.31 and 4.26 s, the rebuild 2.02
// and 2.04 s against 1.98 and 1.95 s. Not kept. With the sub-stages timed (the same day, the
// cores 416 ns apart) the rebuild took 2.73 s on one thread and 1.95-2.00 s on two: the search
// 2.05 against 1.43-1.48 s (the grid build in it 0.29 against 0.24 s), the pair table's rebuild
// 0.34 against 0.19 s, the sort of the pairs 0.045 against 0.09 s.
void SortedGrid::find_pairs(std::vector<int>& pairs, int threads) const {
  const int levels = level_count();
  if (levels == 0) return;            // no spheres
  const int phases = 2 * levels - 1;  // own levels 0..L-1, then coarser searches from 1..L-1
  const auto search = [&](int phase, int begin, int end, std::vector<int>& out) {
    if (phase < levels)
      search_own_level(levels_[phase], begin, end, out);
    else
      search_coarser_levels(phase - levels + 1, begin, end, out);
  };
  const auto phase_level = [&](int phase) -> const Level& {
    return levels_[phase < levels ? phase : phase - levels + 1];
  };
  if (threads <= 1) {
    for (int k = 0; k < phases; ++k) search(k, phase_level(k).begin, phase_level(k).end, pairs);
    return;
  }
  chunks_.clear();
  chunk_owner_.clear();
  const int n = static_cast<int>(order_.size());
  for (int k = 0; k < phases; ++k) {
    const Level& L = phase_level(k);
    for (int b = L.begin; b < L.end; b += kChunk) {
      Chunk c;
      c.phase = k, c.begin = b, c.end = std::min(b + kChunk, L.end);
      chunks_.push_back(c);
      chunk_owner_.push_back(thread_of(b, n, threads));  // the thread that gathered it
    }
  }
  // the chunks grouped by their thread, in chunk order within each
  group_by_key(chunk_owner_.data(), static_cast<int>(chunk_owner_.size()), threads, owner_start_,
               owner_chunks_, 1);
  chunked_.run_owned(
      owner_chunks_, owner_start_, threads,
      [&](int c, std::vector<int>& out) {
        search(chunks_[c].phase, chunks_[c].begin, chunks_[c].end, out);
      },
      pairs);
}

}  // namespace movbed::clump
