// PGS contact detection: spheres sorted into a hierarchy of uniform grids by counting sort,
// and the candidate pairs of spheres found from the sorted cells.
//
// Level 0 has the cell edge h_0 = 2 r_max + skin (the largest sphere diameter plus the skin);
// level l has h_l = h_0 / 2^l. A sphere lives on the finest level whose cell still holds its
// diameter plus the skin (2 r + skin <= h_l), so every cell of every level contains O(1)
// spheres whatever the size ratio. A level with many more cells than spheres (fines scattered
// in a large box) keeps only its occupied cells, so memory stays O(spheres) per level. Candidate
// pairs (|x_i - x_j| < r_i + r_j + skin) are searched
//   - on one level: in the cells that meet the box of half-width r_i + r_max(level) + skin
//     <= h_l around the sphere (per axis the cell of the centre and at most one on each side),
//     later spheres in sorted order only;
//   - across levels: from the finer sphere, in the cells of each coarser level that meet the
//     box of half-width r_i + r_max(coarse) + skin < h_coarse (likewise);
// so each pair is found exactly once. Per level the spheres are stored in cell order (the
// sorted index range of cell c is [cell_start[c], cell_start[c+1])), with positions and radii
// copied into that order for the search.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "movbed/clump/near_mask.h"
#include "movbed/clump/spatial_order.h"
#include "movbed/clump/thread_range.h"

namespace movbed::clump {

// The spheres of one rank: owned first, then ghosts (LIGGGHTS order).
struct SphereSet {
  const double* x = nullptr;       // 3 n interleaved positions, m
  const double* radius = nullptr;  // n radii, m
  const int* body = nullptr;       // n body ids; two spheres of one body never pair; < 0: none
  int n = 0;                       // owned + ghost spheres
  int n_owned = 0;                 // spheres [0, n_owned) are owned by this rank
};

class SortedGrid {
 public:
  static constexpr int kMaxLevels = 10;  // size ratios up to 2^9 get their own level

  // Sorts `spheres` into levels and cells (on `threads` OpenMP threads but the sparse levels'
  // sorts by cell; the same grid and locality order at any thread count). Throws
  // std::invalid_argument for a radius <= 0 or a non-finite position (naming the first such
  // sphere index).
  void build(const SphereSet& spheres, double skin, int threads = 1);

  // Appends each pair of spheres of different bodies, at least one owned, with
  // |x_i - x_j| < r_i + r_j + skin to `pairs` exactly once, as two positions in sorted order
  // (order()[position] is the sphere index). Uses the spheres given to the last build().
  // The pairs and their order do not depend on the number of OpenMP threads.
  void find_pairs(std::vector<int>& pairs, int threads = 1) const;

  // As find_pairs, only the pairs with at least one sphere i with moving[i] set (sphere
  // indices), each once: each such sphere searched against every level. The moving spheres at
  // the sorted positions positions[0, count) only, increasing (moving_positions; threads: each
  // a contiguous part of that list, the parts joined in order give the pairs of the whole list
  // in the same order).
  void find_pairs_of(const std::vector<char>& moving, const int* positions, int count,
                     std::vector<int>& pairs) const;
  // The sorted positions of the spheres with moving[i] set, increasing, into `positions`.
  void moving_positions(const std::vector<char>& moving, std::vector<int>& positions) const;

  // Sphere indices in sorted order (level by level, cell by cell).
  const std::vector<int>& order() const { return order_; }
  // Sphere indices along a Morton (Z-order) curve through all levels: neighbours in space
  // are mostly neighbours in this order, whatever their size. Computed by build().
  const std::vector<int>& locality_order() const { return morton_.order(); }
  // The shifts of the locality order's axes (MortonOrder::code) at the builds from now on:
  // given (the clump order's, ClumpOrder::shift), or null: at each build those of its own box
  // (MortonOrder::axis_shifts), the default.
  void set_axis_shifts(const std::array<int, 3>* shift);
  int level_count() const { return static_cast<int>(levels_.size()); }
  double cell_edge(int level) const { return levels_[level].h; }
  std::int64_t cell_count(int level) const { return levels_[level].cells(); }
  int spheres_on_level(int level) const { return levels_[level].end - levels_[level].begin; }
  bool dense(int level) const { return levels_[level].dense; }

 private:
  struct Level {
    double h = 0;                    // cell edge
    double inv_h = 0;                // 1 / h (cell_coord multiplies: no division per query)
    double r_max = 0;                // largest radius of the level's spheres
    int n[3] = {0, 0, 0};            // cells per axis (on the bounding box of all spheres)
    int begin = 0, end = 0;          // range of this level's spheres in order_
    bool dense = true;               // per-cell offsets for every cell, else occupied cells only
    std::vector<int> cell_start;     // dense: cells()+1 offsets; sparse: keys.size()+1
    std::vector<std::int64_t> keys;  // sparse: occupied cells, ascending
    std::int64_t cells() const { return static_cast<std::int64_t>(n[0]) * n[1] * n[2]; }
    std::int64_t key(int cx, int cy, int cz) const;
    // sorted positions of the spheres in cells (lo .. hi, cy, cz) of one row
    std::pair<int, int> row_range(int lo, int hi, int cy, int cz) const;
  };
  double set_bounds(const SphereSet& s, double skin, int threads);  // returns h_0
  void sort_level(Level& level, int threads);
  void gather_sorted(const SphereSet& s, int threads);
  int cell_coord(const Level& level, int axis, double x) const;
  NearQuery query(int p) const;  // sorted sphere p as the centre of a search
  bool pairable(bool p_owned, int p_body, int q) const;
  template <class Hit>
  void for_near(const NearQuery& query, const NearRange* ranges, int count, Hit&& hit) const;
  void reach_box(const Level& level, const NearQuery& centre, double reach, int lo[3],
                 int hi[3]) const;
  int add_rows(const Level& level, const NearQuery& centre, double reach, int from,
               std::vector<NearRange>& ranges, int count) const;
  // The searches from sorted positions [begin, end) of the level (of level `fine`).
  void search_own_level(const Level& level, int begin, int end, std::vector<int>& pairs) const;
  void search_coarser_levels(int fine, int begin, int end, std::vector<int>& pairs) const;

  double skin_ = 0;
  double lo_[3] = {0, 0, 0}, extent_[3] = {0, 0, 0};
  std::vector<Level> levels_;
  std::vector<int> order_;                  // sorted position -> sphere index
  std::vector<int> level_;                  // build: sphere index -> its level
  std::vector<int> level_start_;            // build: the levels' first sorted positions
  std::vector<std::int64_t> cell_;          // build: sphere index -> its cell on that level
  std::vector<int> cell_key_;               // build: sorted position -> cell if on a dense level
  std::vector<int> level_items_;            // build: a dense level's positions, by cell
  std::vector<int> by_cell_;                // build: order_ sorted by cell within each level
  MortonOrder morton_;                      // locality order: Morton rank -> sphere index
  std::optional<std::array<int, 3>> axes_;  // its axes' shifts, where given (set_axis_shifts)
  std::vector<std::int64_t> cell_of_;       // sorted position -> cell on its level
  std::vector<double> xs_, ys_, zs_, rs_;   // positions (one array per axis) and radii, sorted
  NearListFn near_ = near_list();           // the distance test over the runs near a sphere
  std::vector<int> bodies_;                 // body ids, sorted
  std::vector<char> owned_;                 // 1 if owned, sorted
  // find_pairs with threads: the chunks of sorted spheres (kChunk of one phase each), run as
  // threads come free and joined in order
  struct Chunk {
    int phase = 0, begin = 0, end = 0;
  };
  static constexpr int kChunk = 256;
  mutable std::vector<Chunk> chunks_;
  mutable std::vector<int> chunk_owner_;  // the thread of each chunk's gather (gather_sorted)
  mutable std::vector<int> owner_start_, owner_chunks_;  // the chunks grouped by that thread
  mutable OrderedChunks chunked_;
};

}  // namespace movbed::clump
