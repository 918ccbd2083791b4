// Locality orders of the clump core: points along a Morton (Z-order) curve (the sorted grid's
// sphere order, SortedGrid::locality_order), and a rank's clumps with their spheres in one
// spatial order (fix multisphere/pgs keyword sort), with the in-place permutation that applies
// such an order to tables that copy one entry at a time.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace movbed::clump {

class MortonOrder {
 public:
  // The 63-bit Morton code of point x on a 2^21 grid per axis over the box [lo, lo + extent]
  // (a point outside is clamped to it): bit 3 k + shift[a] is bit k of the grid coordinate on
  // axis a. axis_shifts(extent) gives 2 to the box's longest axis, 1 to the next, 0 to the
  // shortest (equal extents: z above y above x): the first half of the order is then about the
  // box's half along its longest axis, and equal shares of it (threads) are cut across that
  // axis, where the cut is smallest.
  static std::uint64_t code(const double* x, const double lo[3], const double extent[3],
                            const std::array<int, 3>& shift);
  static std::array<int, 3> axis_shifts(const double extent[3]);
  // The indices of n points (x + k * stride: 3 coordinates each) in increasing code, ties in
  // index order, the axes' shifts given (null: axis_shifts(extent)). The result stays valid
  // until the next call. `threads`: for the codes.
  const std::vector<int>& sort(const double* x, int n, int stride, const double lo[3],
                               const double extent[3], int threads = 1,
                               const std::array<int, 3>* shift = nullptr);
  // The indices 0 .. keys.size() - 1 in increasing key, ties in index order: a radix sort of
  // the highest 33 bits in use (3 stable counting sorts of 11 bits), then the keys equal in
  // those bits by the whole key. With threads (and enough keys) each thread sorts a contiguous
  // part of the indices so, and the parts are merged, ties to the earlier part: the same order.
  const std::vector<int>& sort_keys(const std::vector<std::uint64_t>& keys, int threads = 1);
  const std::vector<int>& order() const { return order_; }  // of the last sort

 private:
  struct Scratch {  // one thread's radix sort
    std::vector<int> order, digit, next, digit_start, grouped;
  };
  static void sort_part(const std::uint64_t* keys, int first, int count, int* out, Scratch& s);
  std::vector<std::uint64_t> codes_;
  std::vector<int> order_, merged_;
  std::vector<Scratch> scratch_;
};

// The clumps and spheres of one rank in one locality order. `bodies` lists the local bodies
// along a Morton curve through the cells of a coarse grid over their centres (3 per body, body
// after body; about 100 bodies per cell), the bodies of a cell by their number of spheres
// (count), then along the Morton curve: consecutive clumps lie close together, and mostly have
// as many spheres as the one before (the per-clump loops over their spheres then rarely
// mispredict where they end). `atoms` lists the atoms (0 .. natoms - 1) by the new position of
// their body (atom_body[i]: the local body of atom i, or < 0 for none), the atoms of a body in
// their present order, those without a local body last, also in their present order. The
// Morton curve's axes get MortonOrder::axis_shifts of the box of the centres (the longest axis
// first), returned in `shift`: given to the spheres' own order (SortedGrid::set_axis_shifts),
// both orders run along the same axis first, and equal shares of each (threads) fall in the
// same part of space.
struct ClumpOrder {
  std::vector<int> bodies, atoms;
  std::array<int, 3> shift = {0, 1, 2};
};
void order_clumps(const double* centres, const int* count, int nbody, const int* atom_body,
                  int natoms, MortonOrder& morton, ClumpOrder& out);

// Applies `order` to a table in place: afterwards entry k holds what entry order[k] held
// (order a permutation of 0 .. n - 1). copy(from, to) copies one entry; `spare` is an index
// outside 0 .. n - 1 that copy may use as scratch. A cycle of the permutation costs its length
// + 1 copies; entries already in place are not copied.
template <class Copy>
void apply_order(const std::vector<int>& order, int spare, Copy copy) {
  const int n = static_cast<int>(order.size());
  std::vector<char> done(n, 0);
  for (int start = 0; start < n; ++start) {
    if (done[start]) continue;
    done[start] = 1;
    if (order[start] == start) continue;
    copy(start, spare);
    int slot = start;
    for (int from = order[slot]; from != start; from = order[slot]) {
      copy(from, slot);
      slot = from;
      done[slot] = 1;
    }
    copy(spare, slot);
  }
}

}  // namespace movbed::clump
