// Candidate pairs found again only where spheres moved (liggghts_plugins/clump/src/
// candidate_pairs.cpp). Oracle: brute force over all pairs at the current positions (as for the
// sorted grid). A polydisperse bed of clumps, some ghosts, searched in full once; then most
// spheres jitter by less than the margin and a falling few move by more (some by more than the
// whole skin), through several rebuilds: every rebuild must give exactly the brute-force set,
// each pair once, from the kept list and the search of the moving spheres (not a full search);
// many moving spheres, or other spheres, give a full search again. Threads give the same pairs
// in the same order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "movbed/clump/candidate_pairs.h"
#include "pair_oracle.h"

namespace movbed::clump {
namespace {

using Bed = movbed::testing::SphereArrays;

Bed make_bed(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Bed b;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    b.r.push_back(0.004 * std::pow(8.0, u(rng)));  // 4-32 mm: three grid levels
    volume += 4.0 / 3.0 * 3.14159 * std::pow(b.r.back(), 3);
  }
  const double edge = std::cbrt(volume / 0.3);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) b.x.push_back(edge * u(rng));
    b.body.push_back(u(rng) < 0.1 ? -1 : i / 6);  // clumps of up to 6, some free spheres
  }
  return b;
}

// the brute-force set as a multiset, to compare with as_set's (which keeps duplicates)
std::multiset<std::pair<int, int>> brute_force(const SphereSet& s, double skin) {
  const std::set<std::pair<int, int>> pairs = movbed::testing::brute_force_pairs(s, skin);
  return {pairs.begin(), pairs.end()};
}

std::multiset<std::pair<int, int>> as_set(const std::vector<int>& pairs) {
  std::multiset<std::pair<int, int>> s;
  for (std::size_t k = 0; k < pairs.size(); k += 2)
    s.insert({std::min(pairs[k], pairs[k + 1]), std::max(pairs[k], pairs[k + 1])});
  return s;
}

TEST(CandidatePairs, RebuildsWithFewMovingSpheresGiveTheFullSearchSet) {
  Bed bed = make_bed(3000, 21);
  const int n_owned = 2400;
  const double skin = 0.002;
  CandidatePairs c;
  SortedGrid grid;
  std::vector<int> pairs;
  c.find(bed.view(n_owned), skin, false, grid, pairs);
  EXPECT_TRUE(c.last_full());
  EXPECT_EQ(as_set(pairs), brute_force(bed.view(n_owned), skin));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> velocity(bed.x.size(), 0.0);
  for (int i = 0; i < 3000; i += 20)  // one sphere in 20 falls: 3 skins over the rebuilds
    velocity[3 * i + 2] = -0.6 * skin;
  for (int rebuild = 1; rebuild <= 5; ++rebuild) {
    for (std::size_t k = 0; k < bed.x.size(); ++k)  // the others jitter well within the margin
      bed.x[k] += velocity[k] + 0.02 * CandidatePairs::kMargin * skin * u(rng);
    CandidatePairs twin = c;  // the same state, searched with threads
    std::vector<int> threaded;
    SortedGrid grid2;
    twin.find(bed.view(n_owned), skin, true, grid2, threaded, 3);
    c.find(bed.view(n_owned), skin, true, grid, pairs);
    EXPECT_FALSE(c.last_full()) << "rebuild " << rebuild;
    EXPECT_EQ(threaded, pairs) << "rebuild " << rebuild << ": 3 threads, other pairs or order";
    const auto got = as_set(pairs), want = brute_force(bed.view(n_owned), skin);
    EXPECT_EQ(got.size(), want.size()) << "rebuild " << rebuild << ": duplicates or misses";
    EXPECT_TRUE(got == want) << "rebuild " << rebuild;
    ASSERT_GT(want.size(), 0u);
  }
  EXPECT_EQ(c.full_searches(), 1);
  // a quarter of the spheres and more moving: a full search again, the same set
  for (int i = 0; i < 3000; i += 3) bed.x[3 * i] += 2.0 * skin;
  c.find(bed.view(n_owned), skin, true, grid, pairs);
  EXPECT_TRUE(c.last_full());
  EXPECT_TRUE(as_set(pairs) == brute_force(bed.view(n_owned), skin));
  // other spheres (the caller says so): a full search, with the skin itself (the spheres are
  // likely to change again); the next rebuild on the same spheres searches everything again,
  // widened, and the one after it only the moving spheres
  c.find(bed.view(n_owned), skin, false, grid, pairs);
  EXPECT_TRUE(c.last_full());
  EXPECT_EQ(c.full_searches(), 3);
  EXPECT_TRUE(as_set(pairs) == brute_force(bed.view(n_owned), skin));
  for (int round = 0; round < 2; ++round) {
    for (std::size_t k = 0; k < bed.x.size(); ++k) bed.x[k] += velocity[k];
    c.find(bed.view(n_owned), skin, true, grid, pairs);
    EXPECT_EQ(c.last_full(), round == 0) << "after the change, rebuild " << round + 1;
    EXPECT_TRUE(as_set(pairs) == brute_force(bed.view(n_owned), skin)) << round + 1;
  }
  EXPECT_EQ(c.full_searches(), 4);
  // only full searches (a cross-check): the set of the plain grid search
  std::vector<int> plain;
  grid.build(bed.view(n_owned), skin);
  grid.find_pairs(plain);
  for (int& p : plain) p = grid.order()[p];
  c.find(bed.view(n_owned), skin, true, grid, pairs, 1, true);
  EXPECT_TRUE(c.last_full());
  EXPECT_EQ(pairs, plain);
}

}  // namespace
}  // namespace movbed::clump
