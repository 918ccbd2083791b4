// Locality orders of the clump core (liggghts_plugins/clump/src/spatial_order.cpp): the Morton
// order of points (the sorted grid's sphere order), the clump order of keyword sort, and the
// in-place permutation that applies it to the clump table and the atom arrays.
// Oracles: a stable std::sort by the documented code (Morton) and by the whole key (the radix
// sort); the serial counting sort for the threaded one; gathering into a copy
// (permutation); for the clump order its contract (a permutation, atoms grouped by their
// clump's new place in their old order, the others last) and its two purposes measured on a
// random bed: consecutive clumps much closer together than in a random order, and the sphere
// count changing between consecutive clumps far less often.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "movbed/clump/counting_sort.h"
#include "movbed/clump/spatial_order.h"

namespace movbed::clump {
namespace {

TEST(MortonOrder, SortsByCodeWithTiesInIndexOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 5000;
  std::vector<double> x(3 * n);
  for (double& c : x) c = u(rng);
  for (int i = 0; i < 200; ++i)  // duplicates: equal codes
    for (int a = 0; a < 3; ++a) x[3 * (n - 1 - i) + a] = x[3 * i + a];
  const double lo[3] = {0, 0, 0}, extent[3] = {1, 1, 1};
  const std::array<int, 3> cube = MortonOrder::axis_shifts(extent);  // the default of sort
  EXPECT_EQ(cube, (std::array<int, 3>{0, 1, 2}));
  MortonOrder m;
  const std::vector<int> got = m.sort(x.data(), n, 3, lo, extent);
  std::vector<int> want(n);
  std::iota(want.begin(), want.end(), 0);
  std::stable_sort(want.begin(), want.end(), [&](int a, int b) {
    return MortonOrder::code(&x[3 * a], lo, extent, cube) <
           MortonOrder::code(&x[3 * b], lo, extent, cube);
  });
  EXPECT_EQ(got, want);
  // the code interleaves the axes, in a cube x lowest: a step of one grid cell along z sets
  // bit 2
  const double origin[3] = {0, 0, 0}, z_cell[3] = {0, 0, 1.0 / 2097151.0 + 1e-15};
  EXPECT_EQ(MortonOrder::code(origin, lo, extent, cube), 0u);
  EXPECT_EQ(MortonOrder::code(z_cell, lo, extent, cube), 4u);
}

// The counting sort of the clump core on threads (each thread its range of the groups) gives
// the serial result: the groups' starts and their items in index order, keys < 0 left out,
// with many groups, few (fewer than threads) and one, and below the size where it threads.
TEST(GroupByKey, OnThreadsAsOnOne) {
  std::mt19937 rng(5);
  for (const int groups : {1000, 3, 1})
    for (const int n : {20000, 100}) {
      std::vector<int> key(n);
      for (int& k : key) k = static_cast<int>(rng() % (groups + 1)) - 1;  // -1: left out
      std::vector<int> start, items, want_start, want_items;
      group_by_key(key.data(), n, groups, want_start, want_items);
      int left_out = 0;
      for (int k : key) left_out += k < 0;
      ASSERT_EQ(static_cast<int>(want_items.size()), n - left_out);
      for (int g = 0; g < groups; ++g)
        for (int m = want_start[g]; m < want_start[g + 1]; ++m) {
          ASSERT_EQ(key[want_items[m]], g);
          if (m > want_start[g]) {
            ASSERT_LT(want_items[m - 1], want_items[m]);
          }
        }
      for (const int threads : {2, 3}) {
        start.assign(7, 99);  // stale contents
        items.assign(5, 99);
        group_by_key(key.data(), n, groups, start, items, threads);
        EXPECT_EQ(start, want_start) << groups << " groups, " << n << " items, " << threads;
        EXPECT_EQ(items, want_items) << groups << " groups, " << n << " items, " << threads;
      }
    }
}

// The radix sort takes the highest 33 bits in use and sorts keys equal in those by the whole
// key: runs of such keys, short (insertion) and long (more than 32), exact duplicates among
// them, and keys that use few bits (one pass, no runs), all against a stable sort; and on
// threads.
TEST(MortonOrder, SortKeysEqualsAStableSortOfTheWholeKey) {
  std::mt19937_64 rng(11);
  const auto check = [](const std::vector<std::uint64_t>& keys) {
    std::vector<int> want(keys.size());
    std::iota(want.begin(), want.end(), 0);
    std::stable_sort(want.begin(), want.end(), [&](int a, int b) { return keys[a] < keys[b]; });
    MortonOrder m;
    return m.sort_keys(keys) == want;
  };
  // on threads (parts sorted, then merged, ties to the earlier part) for enough keys: sorted
  // keys, keys in reverse (every merge step takes the later part), runs of ties that cross the
  // parts' bounds, and random keys; 2 to 5 threads (odd counts: a part merged with nothing)
  const auto check_threads = [](const std::vector<std::uint64_t>& keys) {
    std::vector<int> want(keys.size());
    std::iota(want.begin(), want.end(), 0);
    std::stable_sort(want.begin(), want.end(), [&](int a, int b) { return keys[a] < keys[b]; });
    for (int threads = 2; threads <= 5; ++threads) {
      MortonOrder m;
      if (m.sort_keys(keys, threads) != want) return false;
      if (m.sort_keys(keys, threads) != want) return false;  // again, scratch reused
    }
    return true;
  };
  std::vector<std::uint64_t> big(40000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = i;
  EXPECT_TRUE(check_threads(big));
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = big.size() - i;
  EXPECT_TRUE(check_threads(big));
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = (i / 7000) % 3 << 50 | (i % 11 == 0);
  EXPECT_TRUE(check_threads(big));
  for (std::uint64_t& k : big) k = rng() >> (rng() % 40);
  EXPECT_TRUE(check_threads(big));
  std::vector<std::uint64_t> keys;
  for (int i = 0; i < 4000; ++i) {
    const std::uint64_t high = rng() % 50;  // few distinct high parts: runs of about 80
    const std::uint64_t low = i % 7 == 0 ? 5 : rng() % (std::uint64_t{1} << 30);  // duplicates
    keys.push_back(high << 40 | low);
  }
  for (int i = 0; i < 300; ++i) keys.push_back(rng() % 3 << 62 | rng() % 4);  // short runs
  EXPECT_TRUE(check(keys));
  for (std::uint64_t& k : keys) k >>= 40;  // under 33 bits: the passes alone
  EXPECT_TRUE(check(keys));
  EXPECT_TRUE(check(std::vector<std::uint64_t>(100, 0)));
  EXPECT_TRUE(check({}));
}

// In a box longer along one axis that axis takes the highest bit of each triple (then the next
// longest), so that the first half of the order is the box's half along its longest axis: equal
// shares of it (the threads') are cut across that axis, the smallest cut.
TEST(MortonOrder, LongestAxisMostSignificant) {
  const double lo[3] = {0, 0, 0};
  const double step = 1.0 / 2097151.0 + 1e-15;
  // the bench bed (x longest, then y), a column (z, then x), y longest with x and z tied
  for (const std::array<double, 3>& extent :
       std::vector<std::array<double, 3>>{{1.2, 0.8, 0.3}, {0.3, 0.2, 2.0}, {0.5, 3.0, 0.5}}) {
    const std::array<int, 3> shift = MortonOrder::axis_shifts(extent.data());
    for (int a = 0; a < 3; ++a) {  // a step of one grid cell along axis a sets its bit
      double p[3] = {0, 0, 0};
      p[a] = step * extent[a];
      EXPECT_EQ(MortonOrder::code(p, lo, extent.data(), shift), std::uint64_t{1} << shift[a]);
    }
    const int longest =
        static_cast<int>(std::max_element(extent.begin(), extent.end()) - extent.begin());
    EXPECT_EQ(shift[longest], 2);
  }
  // shifts: the bench bed's x 2, y 1, z 0; equal extents keep the cube's (z 2, y 1, x 0)
  const double bed[3] = {1.2, 0.8, 0.3}, tie[3] = {0.5, 3.0, 0.5};
  EXPECT_EQ(MortonOrder::axis_shifts(bed), (std::array<int, 3>{2, 1, 0}));
  EXPECT_EQ(MortonOrder::axis_shifts(tie), (std::array<int, 3>{0, 2, 1}));
  // a uniform cloud in a 4 x 2 x 1 box: the first half of the order is the half x < 2
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 20000;
  const double box[3] = {4, 2, 1};
  std::vector<double> x(3 * n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) x[3 * i + a] = box[a] * u(rng);
  MortonOrder m;
  const std::vector<int>& order = m.sort(x.data(), n, 3, lo, box);
  int low = 0;
  for (int k = 0; k < n / 2; ++k) low += x[3 * order[k]] < 2.0;
  EXPECT_GT(low, static_cast<int>(0.99 * (n / 2)));
}

TEST(ApplyOrder, PermutesInPlaceAndLeavesFixedEntriesAlone) {
  std::mt19937 rng(5);
  for (int n : {1, 2, 7, 1000}) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    for (int k = 0; k < n; k += 3) {  // some entries in place
      const auto it = std::find(order.begin(), order.end(), k);
      std::swap(*it, order[k]);
    }
    std::vector<double> table(n + 1), want(n);
    for (int k = 0; k < n; ++k) table[k] = 10.0 * k + 0.5;
    for (int k = 0; k < n; ++k) want[k] = table[order[k]];
    int copies = 0, moved = 0;
    for (int k = 0; k < n; ++k) moved += order[k] != k;
    apply_order(order, n, [&](int from, int to) {
      ++copies;
      ASSERT_TRUE(from != to);
      table[to] = table[from];
    });
    table.pop_back();
    EXPECT_EQ(table, want) << n << " entries";
    // each cycle: its length + 1 copies, so at most 1.5 copies per entry moved
    EXPECT_LE(copies, moved + moved / 2) << n << " entries";
    if (moved == 0) {
      EXPECT_EQ(copies, 0);
    }
  }
}

struct Bed {
  std::vector<double> centres;  // 3 per clump
  std::vector<int> count;       // spheres per clump
  std::vector<int> atom_body;   // per atom: its clump, or -1
};

// n clumps at random in a 1.2 x 0.8 x 0.3 m box with 5..12 spheres each, their atoms in a
// random order with some free spheres (no clump) among them.
Bed random_bed(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Bed bed;
  for (int b = 0; b < n; ++b) {
    bed.centres.insert(bed.centres.end(), {1.2 * u(rng), 0.8 * u(rng), 0.3 * u(rng)});
    bed.count.push_back(5 + static_cast<int>(8 * u(rng)));
    for (int k = 0; k < bed.count.back(); ++k) bed.atom_body.push_back(b);
  }
  for (int k = 0; k < n / 10; ++k) bed.atom_body.push_back(-1);
  std::shuffle(bed.atom_body.begin(), bed.atom_body.end(), rng);
  return bed;
}

// The mean volume of the bounding box of `window` consecutive clumps, as a share of the
// bounding box of all.
double window_volume(const Bed& bed, const std::vector<int>& order, int window) {
  const auto box = [&](int first, int last) {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = bed.centres[3 * order[first] + a];
    for (int k = first; k < last; ++k)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], bed.centres[3 * order[k] + a]);
        hi[a] = std::max(hi[a], bed.centres[3 * order[k] + a]);
      }
    return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  };
  const int n = static_cast<int>(order.size());
  double sum = 0;
  int windows = 0;
  for (int first = 0; first + window <= n; first += window, ++windows)
    sum += box(first, first + window);
  return sum / windows / box(0, n);
}

int count_changes(const Bed& bed, const std::vector<int>& order) {
  int changes = 0;
  for (std::size_t k = 1; k < order.size(); ++k)
    changes += bed.count[order[k]] != bed.count[order[k - 1]];
  return changes;
}

TEST(OrderClumps, KeepsTheContractAndOrdersClumpsInSpaceAndBySize) {
  const Bed bed = random_bed(5000, 11);
  const int nbody = static_cast<int>(bed.count.size());
  const int natoms = static_cast<int>(bed.atom_body.size());
  MortonOrder morton;
  ClumpOrder out;
  order_clumps(bed.centres.data(), bed.count.data(), nbody, bed.atom_body.data(), natoms, morton,
               out);
  std::vector<int> sorted = out.bodies;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> identity(nbody);
  std::iota(identity.begin(), identity.end(), 0);
  ASSERT_EQ(sorted, identity) << "bodies: not a permutation";
  ASSERT_EQ(static_cast<int>(out.atoms.size()), natoms);
  std::vector<int> place(nbody);
  for (int k = 0; k < nbody; ++k) place[out.bodies[k]] = k;
  for (int k = 1; k < natoms; ++k) {  // grouped by the clump's place, in the old atom order
    const int a = out.atoms[k - 1], b = out.atoms[k];
    const int pa = bed.atom_body[a] >= 0 ? place[bed.atom_body[a]] : nbody;
    const int pb = bed.atom_body[b] >= 0 ? place[bed.atom_body[b]] : nbody;
    ASSERT_TRUE(pa < pb || (pa == pb && a < b)) << "atoms " << a << ", " << b;
  }
  // any 100 clumps in a row lie in a small part of the bed (at random: in most of it)
  const double part = window_volume(bed, out.bodies, 100);
  EXPECT_LT(part, 0.2) << "100 clumps in a row span " << part << " of the bed's box, at random "
                       << window_volume(bed, identity, 100);
  const int changes = count_changes(bed, out.bodies), random_changes = count_changes(bed, identity);
  EXPECT_LT(changes, random_changes / 5)
      << "sphere count changes " << changes << " times, at random " << random_changes;
  // equal halves (two threads' shares) fall in the two halves of the bed along its longest axis
  // (x here), as the spheres' own order does; the axes' shifts it used are returned (for the
  // spheres' order: SortedGrid::set_axis_shifts)
  int below = 0;  // of the first half, below the middle of x
  for (int k = 0; k < nbody / 2; ++k) below += bed.centres[3 * out.bodies[k]] < 0.6;
  EXPECT_GT(below, 0.97 * (nbody / 2));
  EXPECT_EQ(out.shift, (std::array<int, 3>{2, 1, 0}));
}

TEST(OrderClumps, FewOrNoClumps) {
  MortonOrder morton;
  ClumpOrder out;
  const int free_atoms[3] = {-1, -1, -1};
  order_clumps(nullptr, nullptr, 0, free_atoms, 3, morton, out);
  EXPECT_TRUE(out.bodies.empty());
  EXPECT_EQ(out.atoms, (std::vector<int>{0, 1, 2}));
  const double centre[3] = {0.1, 0.2, 0.3};
  const int count = 4, atoms[2] = {0, -1};
  order_clumps(centre, &count, 1, atoms, 2, morton, out);
  EXPECT_EQ(out.bodies, (std::vector<int>{0}));
  EXPECT_EQ(out.atoms, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace movbed::clump
