// PGS sorted-grid pair search (liggghts_plugins/clump/src/sorted_grid.cpp).
// Oracle: brute force over all pairs. On random polydisperse sets (size ratios 1, 5, 10, 100),
// with spheres grouped into bodies and only some owned, the grid must return exactly the
// brute-force set of pairs (different bodies, at least one owned, |dx| < r_i + r_j + skin),
// each pair once. The distance test over runs of spheres (near_mask.h): every kernel this CPU
// has gives the spheres of the formula written out, in order, for runs of every length and
// offset, several per call, with spheres exactly at reach and non-finite ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "movbed/clump/near_mask.h"
#include "movbed/clump/sorted_grid.h"
#include "pair_oracle.h"

namespace movbed::clump {
namespace {

using RandomSpheres = movbed::testing::SphereArrays;

// n spheres with radii log-uniform in [r_min, r_min * ratio], in a box sized for a dense
// packing, grouped in bodies of 1..8 neighbouring spheres.
RandomSpheres make_spheres(int n, double r_min, double ratio, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomSpheres s;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    s.r.push_back(r_min * std::pow(ratio, u(rng)));
    volume += 4.0 / 3.0 * 3.14159 * std::pow(s.r.back(), 3);
  }
  const double edge = std::cbrt(volume / 0.3);
  int b = 0, left = 0;
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) s.x.push_back(edge * u(rng));
    if (left == 0) {
      ++b;
      left = 1 + static_cast<int>(8 * u(rng));
    }
    s.body.push_back(u(rng) < 0.1 ? -1 : b);  // some free spheres
    --left;
  }
  return s;
}

void expect_same_pairs(const RandomSpheres& spheres, int n_owned, double skin,
                       const std::string& what) {
  const SphereSet s = spheres.view(n_owned);
  SortedGrid grid;
  grid.build(s, skin);
  std::vector<int> found;
  grid.find_pairs(found);
  std::multiset<std::pair<int, int>> got;
  for (std::size_t k = 0; k < found.size(); k += 2)
    got.insert({std::min(grid.order()[found[k]], grid.order()[found[k + 1]]),
                std::max(grid.order()[found[k]], grid.order()[found[k + 1]])});
  const std::set<std::pair<int, int>> want = movbed::testing::brute_force_pairs(s, skin);
  EXPECT_EQ(got.size(), want.size()) << what << ": duplicates or misses";
  EXPECT_TRUE(std::equal(got.begin(), got.end(), want.begin(), want.end())) << what;
  EXPECT_GT(want.size(), 0u) << what << ": the test set has no pairs";
}

TEST(SortedGrid, MatchesBruteForceMonodisperse) {
  expect_same_pairs(make_spheres(1500, 0.01, 1.0, 1), 1500, 0.002, "ratio 1");
}

TEST(SortedGrid, MatchesBruteForceSizeRatio5) {
  const RandomSpheres s = make_spheres(2000, 0.005, 5.0, 2);
  expect_same_pairs(s, 2000, 0.001, "ratio 5, all owned");
  expect_same_pairs(s, 1200, 0.001, "ratio 5, ghosts");
}

TEST(SortedGrid, MatchesBruteForceSizeRatio10) {
  expect_same_pairs(make_spheres(2500, 0.004, 10.0, 3), 1800, 0.0008, "ratio 10");
}

TEST(SortedGrid, MatchesBruteForceSizeRatio100) {
  expect_same_pairs(make_spheres(2500, 0.001, 100.0, 4), 2500, 0.0002, "ratio 100");
}

// Threads: the same pairs in the same order as one thread (the pair table's order, and so the
// order in which each sphere's forces are added, depends on it), on every level structure.
TEST(SortedGrid, ThreadsFindTheSamePairsInTheSameOrder) {
  const RandomSpheres sets[] = {make_spheres(2000, 0.005, 5.0, 8),
                                make_spheres(2500, 0.001, 100.0, 9)};
  for (const RandomSpheres& spheres : sets) {
    SortedGrid grid;
    grid.build(spheres.view(1500), 0.001);
    std::vector<int> serial;
    grid.find_pairs(serial, 1);
    ASSERT_GT(grid.level_count(), 1);
    ASSERT_GT(serial.size(), 0u);
    for (int threads : {2, 3, 7}) {
      std::vector<int> threaded;
      grid.find_pairs(threaded, threads);
      EXPECT_EQ(threaded, serial) << threads << " threads, " << grid.level_count() << " levels";
      // a grid built on threads: the same sorted order, locality order and pairs
      SortedGrid built;
      built.build(spheres.view(1500), 0.001, threads);
      EXPECT_EQ(built.order(), grid.order()) << threads << " threads";
      EXPECT_EQ(built.locality_order(), grid.locality_order()) << threads << " threads";
      std::vector<int> again;
      built.find_pairs(again, threads);
      EXPECT_EQ(again, serial) << threads << " threads, grid built on them";
    }
  }
}

// Levels of more than 4,096 spheres: each dense level's counting sort by cell runs on the
// threads (clump::group_by_key above its serial threshold), and gives one thread's order.
TEST(SortedGrid, LargeDenseLevelsSortOnThreadsAsOnOne) {
  const RandomSpheres spheres = make_spheres(20000, 0.004, 2.0, 21);
  SortedGrid grid;
  grid.build(spheres.view(20000), 0.001);
  int large_dense = 0;
  for (int l = 0; l < grid.level_count(); ++l)
    if (grid.dense(l) && grid.spheres_on_level(l) > 4096) ++large_dense;
  ASSERT_GT(large_dense, 0);
  std::vector<int> serial;
  grid.find_pairs(serial, 1);
  for (int threads : {2, 3}) {
    SortedGrid built;
    built.build(spheres.view(20000), 0.001, threads);
    EXPECT_EQ(built.order(), grid.order()) << threads << " threads";
    std::vector<int> pairs;
    built.find_pairs(pairs, threads);
    EXPECT_EQ(pairs, serial) << threads << " threads";
  }
}

// The locality order: the Morton order of the centres over their box, its axes ranked by that
// box (MortonOrder::axis_shifts) or given (set_axis_shifts: the clump order's).
TEST(SortedGrid, LocalityOrderWithItsOwnOrGivenAxes) {
  const RandomSpheres spheres = make_spheres(2000, 0.005, 5.0, 12);
  const SphereSet set = spheres.view(2000);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = set.x[a];
  for (int i = 0; i < set.n; ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], set.x[3 * i + a]);
      hi[a] = std::max(hi[a], set.x[3 * i + a]);
    }
  const double extent[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const auto morton = [&](const std::array<int, 3>& shift) {
    std::vector<int> want(set.n);
    std::iota(want.begin(), want.end(), 0);
    std::stable_sort(want.begin(), want.end(), [&](int a, int b) {
      return MortonOrder::code(&set.x[3 * a], lo, extent, shift) <
             MortonOrder::code(&set.x[3 * b], lo, extent, shift);
    });
    return want;
  };
  SortedGrid grid;
  grid.build(set, 0.001);
  EXPECT_EQ(grid.locality_order(), morton(MortonOrder::axis_shifts(extent)));
  for (const std::array<int, 3>& shift :
       {std::array<int, 3>{2, 1, 0}, std::array<int, 3>{0, 2, 1}}) {
    grid.set_axis_shifts(&shift);
    grid.build(set, 0.001, 2);
    EXPECT_EQ(grid.locality_order(), morton(shift));
  }
  grid.set_axis_shifts(nullptr);
  grid.build(set, 0.001);
  EXPECT_EQ(grid.locality_order(), morton(MortonOrder::axis_shifts(extent)));
}

TEST(SortedGrid, LevelsKeepCellsSmallForFineSpheres) {
  const RandomSpheres s = make_spheres(3000, 0.001, 64.0, 5);
  SortedGrid grid;
  grid.build(s.view(3000), 0.0002);
  ASSERT_GE(grid.level_count(), 6);  // 64:1 spans six halvings of the cell edge
  int total = 0;
  for (int l = 0; l < grid.level_count(); ++l) {
    total += grid.spheres_on_level(l);
    EXPECT_NEAR(grid.cell_edge(l), grid.cell_edge(0) / std::pow(2.0, l), 1e-15);
  }
  EXPECT_EQ(total, 3000);
  EXPECT_TRUE(grid.dense(0));
  EXPECT_FALSE(grid.dense(grid.level_count() - 1));  // few fines in a big box: sparse cells
  EXPECT_EQ(grid.order().size(), 3000u);
}

TEST(SortedGrid, RejectsBadSpheres) {
  RandomSpheres s = make_spheres(1000, 0.01, 1.0, 6);
  s.r[703] = 0.0;
  s.x[3 * 401 + 1] = std::numeric_limits<double>::quiet_NaN();
  for (int threads : {1, 2, 3}) {  // the first bad sphere named, whichever thread found it
    SortedGrid grid;
    try {
      grid.build(s.view(1000), 0.001, threads);
      ADD_FAILURE() << threads << " threads: no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("sphere 401 "), std::string::npos)
          << threads << " threads: " << e.what();
    }
  }
}

TEST(SortedGrid, EmptyAndSingle) {
  SortedGrid grid;
  std::vector<int> pairs;
  for (int threads : {1, 2}) {  // (no spheres yet: a run before the first insertion)
    grid.build(SphereSet{}, 0.001);
    grid.find_pairs(pairs, threads);
    EXPECT_TRUE(pairs.empty()) << threads << " threads";
    const RandomSpheres s = make_spheres(1, 0.01, 1.0, 7);
    grid.build(s.view(1), 0.001);
    grid.find_pairs(pairs, threads);
    EXPECT_TRUE(pairs.empty()) << threads << " threads";
  }
}

TEST(NearList, EveryKernelGivesTheSpheresOfTheFormula) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  const int n = 200;
  std::vector<double> x(n), y(n), z(n), r(n);
  // binary fractions: the spheres placed at reach below are at reach to the bit
  const NearQuery query{0.0, 0.0, 0.0, 0.0078125, 0.001953125};
  for (int q = 0; q < n; ++q) {
    x[q] = u(rng), y[q] = u(rng), z[q] = u(rng);
    r[q] = 0.004 + 0.1 * std::abs(u(rng));
  }
  // exactly at reach along x (not within: the test is strict), just inside, and not finite
  for (int q = 5; q < n; q += 23) {
    y[q] = query.y, z[q] = query.z;
    r[q] = 0.00390625;
    x[q] = query.x - (query.r + r[q] + query.skin);
  }
  for (int q = 9; q < n; q += 31) {
    y[q] = query.y, z[q] = query.z;
    x[q] = query.x + std::nextafter(query.r + r[q] + query.skin, 0.0);
  }
  x[40] = std::numeric_limits<double>::quiet_NaN();
  y[41] = std::numeric_limits<double>::infinity();
  const SphereColumns columns{x.data(), y.data(), z.data(), r.data()};
  const auto within = [&](int q) {
    const double dx = query.x - x[q], dy = query.y - y[q], dz = query.z - z[q];
    const double reach = query.r + r[q] + query.skin;
    return dx * dx + dy * dy + dz * dz < reach * reach;
  };
  // runs of every length from 0 to 40 at every offset, one to three runs per call (apart,
  // touching, or out of order: each run is taken as given)
  std::vector<std::vector<NearRange>> calls;
  for (int first = 0; first + 40 <= n; first += 7)
    for (int length = 0; length <= 40; ++length) {
      calls.push_back({{first, first + length}});
      calls.push_back({{first, first + length}, {first + length + 3, first + length + 11}});
      calls.push_back({{n - 9, n}, {first, first + length}, {first, first + length / 2}});
    }
  int kernels = 0, hits = 0;
  for (const NearMaskIsa isa : {NearMaskIsa::scalar, NearMaskIsa::avx2, NearMaskIsa::avx512}) {
    const NearListFn kernel = near_list_kernel(isa);
    if (!kernel) continue;
    ++kernels;
    for (const std::vector<NearRange>& ranges : calls) {
      std::vector<int> want;
      int total = 0;
      for (const NearRange& run : ranges) {
        total += run.last - run.first;
        for (int q = run.first; q < run.last; ++q)
          if (within(q)) want.push_back(q);
      }
      std::vector<int> got(static_cast<std::size_t>(total + kNearSlack), -1);
      const int count =
          kernel(columns, ranges.data(), static_cast<int>(ranges.size()), query, got.data());
      got.resize(static_cast<std::size_t>(std::max(count, 0)));
      ASSERT_EQ(got, want) << "kernel " << static_cast<int>(isa) << ", " << ranges.size()
                           << " runs from " << ranges[0].first;
      hits += count;
    }
  }
  EXPECT_GE(kernels, 1);
  EXPECT_GT(hits, 0);
  EXPECT_NE(near_list(), nullptr);
  // the spheres exactly at reach are out, those just inside in
  EXPECT_FALSE(within(5));
  EXPECT_TRUE(within(9));
}

}  // namespace
}  // namespace movbed::clump
