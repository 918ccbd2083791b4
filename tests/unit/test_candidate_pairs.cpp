// Candidate pairs found again only where spheres moved (liggghts_plugins/clump/src/
// candidate_pairs.cpp). Oracle: brute force over all pairs at the current positions (as for the
// sorted grid). A polydisperse bed of clumps, some ghosts, searched in full once; then most
// spheres jitter by less than the margin and a falling few move by more (some by more than the
// whole skin), through several rebuilds: every rebuild must give exactly the brute-force set,
// each pair once, from the kept list and the search of the moving spheres (not a full search);
// many moving spheres, or spheres not known, give a full search again. Threads give the same
// pairs in the same order. The spheres of a later rebuild may be others in another order (as
// LIGGGHTS' atoms after a migration, new ghosts or a sort): matched to those of the full
// search by index, some gone, some new, some claimed twice, ghosts that are owned now and owned
// spheres that are ghosts now, the pairs are again exactly the brute-force set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>
#include <string>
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

std::vector<int> identity(int n) {
  std::vector<int> index(n);
  for (int i = 0; i < n; ++i) index[i] = i;
  return index;
}

// One rebuild that must not be a full search: the brute-force set, each pair once, and the same
// pairs in the same order with 3 and 8 threads (copies of the state, searched with them; 8 on the
// 2 cores hand the chunks to the threads out of order). Returns the number of pairs.
std::size_t expect_search_of_moving(CandidatePairs& c, const SphereSet& s, double skin,
                                    const int* previous, SortedGrid& grid, std::vector<int>& pairs,
                                    const std::string& what) {
  std::vector<std::vector<int>> threaded;
  for (const int threads : {3, 8}) {
    CandidatePairs twin = c;
    SortedGrid grid2;
    threaded.emplace_back();
    twin.find(s, skin, previous, grid2, threaded.back(), threads);
  }
  c.find(s, skin, previous, grid, pairs);
  EXPECT_FALSE(c.last_full()) << what;
  EXPECT_EQ(threaded[0], pairs) << what << ": 3 threads, other pairs or order";
  EXPECT_EQ(threaded[1], pairs) << what << ": 8 threads, other pairs or order";
  const auto got = as_set(pairs), want = brute_force(s, skin);
  EXPECT_EQ(got.size(), want.size()) << what << ": duplicates or misses";
  EXPECT_TRUE(got == want) << what;
  return want.size();
}

TEST(CandidatePairs, RebuildsWithFewMovingSpheresGiveTheFullSearchSet) {
  Bed bed = make_bed(3000, 21);
  const std::vector<int> same = identity(3000);
  const int n_owned = 2400;
  const double skin = 0.002;
  CandidatePairs c;
  SortedGrid grid;
  std::vector<int> pairs;
  c.find(bed.view(n_owned), skin, nullptr, grid, pairs);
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
    ASSERT_GT(expect_search_of_moving(c, bed.view(n_owned), skin, same.data(), grid, pairs,
                                      "rebuild " + std::to_string(rebuild)),
              0u);
  }
  EXPECT_EQ(c.full_searches(), 1);
  // a quarter of the spheres and more moving: a full search again, the same set
  for (int i = 0; i < 3000; i += 3) bed.x[3 * i] += 2.0 * skin;
  c.find(bed.view(n_owned), skin, same.data(), grid, pairs);
  EXPECT_TRUE(c.last_full());
  EXPECT_TRUE(as_set(pairs) == brute_force(bed.view(n_owned), skin));
  // spheres not known (the set-up of a run): a full search, with the skin itself; the next
  // rebuild searches everything again, widened, and the one after it only the moving spheres
  c.find(bed.view(n_owned), skin, nullptr, grid, pairs);
  EXPECT_TRUE(c.last_full());
  EXPECT_EQ(c.full_searches(), 3);
  EXPECT_TRUE(as_set(pairs) == brute_force(bed.view(n_owned), skin));
  for (int round = 0; round < 2; ++round) {
    for (std::size_t k = 0; k < bed.x.size(); ++k) bed.x[k] += velocity[k];
    c.find(bed.view(n_owned), skin, same.data(), grid, pairs);
    EXPECT_EQ(c.last_full(), round == 0) << "after the change, rebuild " << round + 1;
    EXPECT_TRUE(as_set(pairs) == brute_force(bed.view(n_owned), skin)) << round + 1;
  }
  EXPECT_EQ(c.full_searches(), 4);
  // only full searches (a cross-check): the set of the plain grid search
  std::vector<int> plain;
  grid.build(bed.view(n_owned), skin);
  grid.find_pairs(plain);
  for (int& p : plain) p = grid.order()[p];
  c.find(bed.view(n_owned), skin, same.data(), grid, pairs, 1, true);
  EXPECT_TRUE(c.last_full());
  EXPECT_EQ(pairs, plain);
}

TEST(CandidatePairs, SpheresMatchedByIndexAfterAChangeGiveTheFullSearchSet) {
  const Bed bed = make_bed(3000, 33);
  const int n_owned = 2400;  // the last 600 are ghosts at the full search
  const double skin = 0.002;
  CandidatePairs c;
  SortedGrid grid;
  std::vector<int> pairs;
  c.find(bed.view(n_owned), skin, nullptr, grid, pairs);
  ASSERT_TRUE(c.last_full());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Bed moved = bed;
  for (int round = 1; round <= 3; ++round) {
    for (std::size_t k = 0; k < moved.x.size(); ++k)  // jitter within the margin
      moved.x[k] += 0.1 * CandidatePairs::kMargin * skin * (u(rng) - 0.5);
    for (int i = 0; i < 3000; i += 40) moved.x[3 * i + 2] -= 0.7 * skin;  // a few fall
    // the spheres now: 4 % gone, the others shuffled; owned now: 2300 of the spheres owned then
    // and 100 that were ghosts; 40 new spheres, and 10 images of spheres there then
    std::vector<int> then;
    for (int i = 0; i < 3000; ++i)
      if (u(rng) >= 0.04) then.push_back(i);
    std::shuffle(then.begin(), then.end(), rng);
    std::stable_partition(then.begin(), then.end(), [](int i) { return i < 2300; });
    std::stable_partition(then.begin(), then.end(),
                          [&](int i) { return i < 2300 || (i >= n_owned && i < n_owned + 100); });
    int owned_now = 0;
    for (const int i : then) owned_now += i < 2300 || (i >= n_owned && i < n_owned + 100);
    Bed now;
    std::vector<int> previous;
    const auto add = [&](const double* x, double r, int body, int index) {
      now.x.insert(now.x.end(), x, x + 3);
      now.r.push_back(r);
      now.body.push_back(body);
      previous.push_back(index);
    };
    for (const int i : then) add(&moved.x[3 * i], moved.r[i], moved.body[i], i);
    for (int k = 0; k < 40; ++k) {
      const int near = then[static_cast<std::size_t>(u(rng) * 2000)];
      const double x[3] = {moved.x[3 * near] + 0.01, moved.x[3 * near + 1], moved.x[3 * near + 2]};
      add(x, 0.006, 100000 + k, -1);
    }
    for (int k = 0; k < 10; ++k) {  // an image one box further: the same index claimed twice
      const int i = then[static_cast<std::size_t>(k) * 97];
      const double x[3] = {moved.x[3 * i] + 0.5, moved.x[3 * i + 1], moved.x[3 * i + 2]};
      add(x, moved.r[i], moved.body[i], i);
    }
    ASSERT_GT(expect_search_of_moving(c, now.view(owned_now), skin, previous.data(), grid, pairs,
                                      "round " + std::to_string(round)),
              1000u);
  }
  EXPECT_EQ(c.full_searches(), 1);
}

// The ghosts out of reach (spheres_within_reach): the owned spheres of a sub-box (some up to
// half the skin outside it, as between two rebuilds) and the others as ghosts; every sphere in
// a brute-force pair within the wide skin of the kept list is kept, every owned sphere is kept,
// the search over the kept spheres gives the same pairs, and the rule leaves some ghosts out.
TEST(SpheresWithinReach, KeepsEveryGhostOfAPair) {
  const double skin = 0.004, wide = skin * (1.0 + 2.0 * CandidatePairs::kMargin);
  Bed all = make_bed(4000, 11);
  double top = 0;
  for (std::size_t i = 0; i < all.r.size(); ++i) top = std::max(top, all.x[3 * i]);
  const double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.5 * top, 1e9, 1e9};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Bed bed;  // owned (x < hi, some moved out by up to half the skin) first, then the ghosts
  for (const bool owned : {true, false})
    for (std::size_t i = 0; i < all.r.size(); ++i) {
      if ((all.x[3 * i] < hi[0]) != owned) continue;
      double x[3] = {all.x[3 * i], all.x[3 * i + 1], all.x[3 * i + 2]};
      if (owned && x[0] > hi[0] - 0.01 && u(rng) < 0.5) x[0] = hi[0] + 0.5 * skin * u(rng);
      bed.x.insert(bed.x.end(), x, x + 3);
      bed.r.push_back(all.r[i]);
      bed.body.push_back(all.body[i]);
    }
  int n_owned = 0;
  for (std::size_t i = 0; i < all.r.size(); ++i) n_owned += all.x[3 * i] < hi[0];
  const SphereSet s = bed.view(n_owned);
  std::vector<int> keep;
  spheres_within_reach(s, lo, hi, skin, keep);
  const std::set<int> kept(keep.begin(), keep.end());
  ASSERT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  for (int i = 0; i < n_owned; ++i) EXPECT_TRUE(kept.count(i)) << "owned sphere " << i;
  int paired_ghosts = 0;
  std::set<int> paired;
  for (const auto& [i, j] : movbed::testing::brute_force_pairs(s, wide))
    for (const int k : {i, j})
      if (k >= n_owned) paired.insert(k);
  for (const int k : paired) {
    EXPECT_TRUE(kept.count(k)) << "ghost " << k << " of a pair left out";
    ++paired_ghosts;
  }
  const int ghosts = s.n - n_owned, kept_ghosts = static_cast<int>(keep.size()) - n_owned;
  EXPECT_GT(paired_ghosts, 50);
  EXPECT_LT(kept_ghosts, ghosts);  // the rule leaves ghosts out: the test is not empty
  // the search over the kept spheres: the same pairs, mapped back
  Bed reduced;
  for (const int i : keep) {
    reduced.x.insert(reduced.x.end(), &bed.x[3 * static_cast<std::size_t>(i)],
                     &bed.x[3 * static_cast<std::size_t>(i)] + 3);
    reduced.r.push_back(bed.r[i]);
    reduced.body.push_back(bed.body[i]);
  }
  std::multiset<std::pair<int, int>> mapped;
  for (const auto& [i, j] : brute_force(reduced.view(n_owned), skin))
    mapped.insert({keep[i], keep[j]});
  EXPECT_EQ(mapped, brute_force(s, skin));
  std::printf("spheres within reach: %d owned, %d of %d ghosts kept, %d in a pair\n", n_owned,
              kept_ghosts, ghosts, paired_ghosts);
}

// The extreme pair the margin is made for: the largest owned sphere half a skin (less a little)
// outside the box, a ghost beyond it just within the wide skin of the kept list.
TEST(SpheresWithinReach, KeepsTheFarthestGhostOfAPair) {
  const double skin = 0.004, wide = skin * (1.0 + 2.0 * CandidatePairs::kMargin);
  const double r_max = 0.03, r_g = 0.005;
  const double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {1.0, 1.0, 1.0};
  Bed bed;
  const double owned_x = hi[0] + 0.499 * skin;
  for (const double x : {owned_x, 0.5}) {  // the largest owned sphere, and a small one
    bed.x.insert(bed.x.end(), {x, 0.5, 0.5});
    bed.r.push_back(x == 0.5 ? 0.004 : r_max);
    bed.body.push_back(static_cast<int>(bed.body.size()));
  }
  const double ghost_x = owned_x + r_max + r_g + 0.999 * wide;
  bed.x.insert(bed.x.end(), {ghost_x, 0.5, 0.5});
  bed.r.push_back(r_g);
  bed.body.push_back(7);
  const SphereSet s = bed.view(2);
  ASSERT_EQ(movbed::testing::brute_force_pairs(s, wide).size(), 1u);
  std::vector<int> keep;
  spheres_within_reach(s, lo, hi, skin, keep);
  EXPECT_EQ(keep, (std::vector<int>{0, 1, 2}));
  bed.x[6] += 0.01;  // farther: out of reach
  spheres_within_reach(bed.view(2), lo, hi, skin, keep);
  EXPECT_EQ(keep, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace movbed::clump
