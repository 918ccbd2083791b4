// FSC pair table (liggghts_plugins/clump/src/pair_table.cpp).
// Oracles: a direct loop over the candidate pairs calling the Hertz-Mindlin kernel (itself
// checked against LIGGGHTS in clump.contact_law), Newton's third law, the 1-thread run (the
// threaded path must give bit-identical sphere forces), and the two history rules; for the
// history's pool of records, one list per atom.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "movbed/clump/contact_history.h"
#include "movbed/clump/pair_table.h"
#include "movbed/clump/thread_range.h"

namespace movbed::clump {
namespace {

struct Spheres {
  std::vector<double> x, v, omega, radius, mass;
  std::vector<int> type, tag;
  SphereData view() const {
    SphereData s;
    s.x = x.data();
    s.v = v.data();
    s.omega = omega.data();
    s.radius = radius.data();
    s.mass = mass.data();
    s.type = type.data();
    s.tag = tag.data();
    s.n = s.n_owned = static_cast<int>(radius.size());
    return s;
  }
};

// n spheres of radii 5-25 mm at solid fraction about 0.6 in a cube (many overlaps), random
// velocities and spins; tags in reverse order so that the table must re-orient pairs.
Spheres make_spheres(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Spheres s;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    s.radius.push_back(0.005 + 0.02 * u(rng));
    volume += 4.0 / 3.0 * M_PI * std::pow(s.radius.back(), 3);
    s.mass.push_back(2650.0 * 4.0 / 3.0 * M_PI * std::pow(s.radius.back(), 3));
    s.type.push_back(1);
    s.tag.push_back(n - i);
  }
  const double edge = std::cbrt(volume / 0.6);
  for (int i = 0; i < 3 * n; ++i) {
    s.x.push_back(edge * u(rng));
    s.v.push_back(u(rng) - 0.5);
    s.omega.push_back(10.0 * (u(rng) - 0.5));
  }
  return s;
}

// All pairs closer than r_i + r_j + skin.
std::vector<int> candidates(const Spheres& s, double skin) {
  std::vector<int> pairs;
  const int n = static_cast<int>(s.radius.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double rsq = 0;
      for (int a = 0; a < 3; ++a) rsq += std::pow(s.x[3 * i + a] - s.x[3 * j + a], 2);
      const double cut = s.radius[i] + s.radius[j] + skin;
      if (rsq < cut * cut) pairs.insert(pairs.end(), {i, j});
    }
  return pairs;
}

CoefficientTable coefficients() {
  CoefficientTable c(1);
  ContactCoefficients& k = c.at(1, 1);
  k.Y_eff = effective_youngs_modulus(5e7, 0.25, 5e7, 0.25);
  k.G_eff = effective_shear_modulus(5e7, 0.25, 5e7, 0.25);
  k.beta = damping_beta(0.5);
  k.mu = 0.5;
  return c;
}

struct Sums {
  std::vector<double> f, torque;
  explicit Sums(int n) : f(3 * n, 0.0), torque(3 * n, 0.0) {}
};

constexpr double kDt = 1e-5, kSkin = 0.004;

// Moves the spheres by v dt.
void advance(Spheres& s) {
  for (std::size_t k = 0; k < s.x.size(); ++k) s.x[k] += s.v[k] * kDt;
}

// The threaded deposit sends each sphere's contributions to the thread whose atom range holds
// it (thread_of, the inverse of thread_range's split).
TEST(ThreadRange, ThreadOfInvertsTheSplit) {
  for (int n = 1; n <= 40; ++n)
    for (int parts = 1; parts <= 7; ++parts)
      for (int t = 0; t < parts; ++t) {
        const int lo = static_cast<int>(static_cast<long>(n) * t / parts);
        const int hi = static_cast<int>(static_cast<long>(n) * (t + 1) / parts);
        for (int item = lo; item < hi; ++item)
          ASSERT_EQ(thread_of(item, n, parts), t) << n << " items, " << parts << " parts";
      }
}

// The pair loop's and the walls' ranges by measured cost (split_by_rate): shares in inverse
// proportion to the seconds per item; thread_range's equal split until every thread is timed.
TEST(ThreadRange, SplitByRateSharesByInverseCost) {
  std::vector<int> bounds;
  split_by_rate({1.0, 3.0}, 100, bounds);  // the second thread 3x slower per item: 75 / 25
  EXPECT_EQ(bounds, (std::vector<int>{0, 75, 100}));
  split_by_rate({2e-8, 2e-8, 2e-8}, 10, bounds);
  EXPECT_EQ(bounds, (std::vector<int>{0, 3, 7, 10}));
  split_by_rate({1.0, 0.0, 1.0}, 10, bounds);  // one thread not yet timed: equal shares
  EXPECT_EQ(bounds, (std::vector<int>{0, 3, 6, 10}));
  std::vector<long> big;
  split_by_rate({1e-9, 1e9}, 5000000000L, big);  // nearly all to the fast one, in order
  ASSERT_EQ(big.size(), 3u);
  EXPECT_EQ(big.front(), 0);
  EXPECT_EQ(big.back(), 5000000000L);
  EXPECT_GE(big[1], 4999999000L);
  EXPECT_LE(big[1], big[2]);
}

// StealingRanges on one thread, which takes every block: its own range's from the front, then
// the last block left of the range with the most left, the first such range on a tie (here:
// range 2 twice, then 1 and 2 in turn);
// every item once; the blocks taken from other ranges are each range's last ones.
TEST(ThreadRange, StealingRangesOwnFrontThenOthersBack) {
  const int bounds[] = {0, 10, 25, 47, 47};  // blocks of 4: 3, 4 and 6 blocks, the last empty
  StealingRanges share;
  share.reset(bounds, 4, 4);
  EXPECT_EQ(share.blocks(), 13);
  std::vector<int> seen(47, 0), ranges;
  StealingRanges::Block b;
  while (share.next(0, b)) {
    ranges.push_back(b.range);
    ASSERT_LE(bounds[b.range], b.first);
    ASSERT_LE(b.last, bounds[b.range + 1]);
    ASSERT_EQ(b.index, share.first_block(b.range) + (b.first - bounds[b.range]) / 4);
    for (int i = b.first; i < b.last; ++i) ++seen[i];
  }
  EXPECT_EQ(seen, std::vector<int>(47, 1));
  EXPECT_EQ(ranges, (std::vector<int>{0, 0, 0, 2, 2, 1, 2, 1, 2, 1, 2, 1, 2}));
  EXPECT_EQ(share.first_stolen(0), 3);  // none of range 0 taken by another
  EXPECT_EQ(share.first_stolen(1), 3);  // all of range 1 ...
  EXPECT_EQ(share.first_stolen(2), 7);  // ... and of range 2
  EXPECT_EQ(share.first_block(3), 13);
  EXPECT_EQ(share.first_block(4), 13);
  share.reset_equal(10, 3, 100);  // thread_range's shares, one block each
  std::vector<int> firsts;
  while (share.next(1, b)) firsts.push_back(b.first);
  EXPECT_EQ(firsts, (std::vector<int>{3, 0, 6}));  // its own, then range 0 (a tie with 2), 2
}

#ifdef _OPENMP
// On 4 threads with thread 0 held back: the others take its blocks from the back; every item
// once, and range 0's blocks another thread took are exactly those from first_stolen(0) on.
TEST(ThreadRange, StealingRangesLateThreadLosesItsLastBlocks) {
  const int n = 4000, parts = 4;
  StealingRanges share;
  share.reset_equal(n, parts, 50);
  std::vector<int> taken_by(n, -1), block_thread(share.blocks(), -1);
  int team = 1;
#pragma omp parallel num_threads(parts)
  {
    const int me = omp_get_thread_num();
#pragma omp single nowait
    team = omp_get_num_threads();
    if (me == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    StealingRanges::Block b;
    while (share.next(me, b)) {
      block_thread[b.index] = me;
      for (int i = b.first; i < b.last; ++i) taken_by[i] = me;
      if (me != 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  EXPECT_EQ(std::count(taken_by.begin(), taken_by.end(), -1), 0);
  const int stolen = share.first_stolen(0);
  if (team < 2) {  // (an OpenMP thread limit of 1) thread 0 alone: every block its own, none lost
    EXPECT_EQ(std::count(block_thread.begin(), block_thread.end(), 0), share.blocks());
    EXPECT_EQ(stolen, share.first_block(1));
    return;
  }
  EXPECT_LT(stolen, share.first_block(1)) << "thread 0, held back, lost no block";
  for (int k = share.first_block(0); k < share.first_block(1); ++k)
    EXPECT_EQ(block_thread[k] != 0, k >= stolen) << "block " << k;
}
#endif

// The history's lists in one pool (contact_history.h): a list copied to another atom (LIGGGHTS'
// copy_arrays) and then added to on either atom, cleared, unpacked or assigned anew keeps every
// other list as it was; pack and unpack round-trip. Oracle: one std::vector of records per atom.
TEST(ContactHistory, ListsInOnePoolBehaveAsSeparateLists) {
  const int n = 6;
  ContactHistory h;
  h.resize(n);
  std::vector<std::vector<std::vector<double>>> want(n);  // per atom: (partner, shear) records
  const auto add = [&](int i, int partner, double s) {
    const double shear[3] = {s, 2 * s, -s};
    h.add(i, partner, shear);
    want[i].push_back({static_cast<double>(partner), s, 2 * s, -s});
  };
  const auto check = [&](const char* when) {
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(h.count(i), static_cast<int>(want[i].size())) << when << ", atom " << i;
      std::vector<double> packed(h.packed_size(i));
      ASSERT_EQ(h.pack(i, packed.data()), h.packed_size(i));
      std::vector<double> expect = {static_cast<double>(want[i].size())};
      for (const auto& r : want[i]) expect.insert(expect.end(), r.begin(), r.end());
      EXPECT_EQ(packed, expect) << when << ", atom " << i;
      for (const auto& r : want[i]) {
        const HistoryRecord* found = h.find(i, static_cast<int>(r[0]));
        ASSERT_NE(found, nullptr) << when;
        EXPECT_EQ(found->shear[1], r[2]) << when;
      }
      EXPECT_EQ(h.find(i, 999), nullptr) << when;
    }
  };
  add(0, 10, 1.0);
  add(0, 11, 2.0);
  add(1, 12, 3.0);
  add(0, 13, 4.0);  // atom 0's list moves to the pool's end
  check("after adds");
  h.copy(0, 2);  // shared
  want[2] = want[0];
  add(2, 14, 5.0);
  add(0, 15, 6.0);
  check("after a copy and adds to both");
  h.clear(1);
  want[1].clear();
  std::vector<double> buf(h.packed_size(2));
  h.pack(2, buf.data());
  EXPECT_EQ(h.unpack(3, buf.data()), static_cast<int>(buf.size()));
  want[3] = want[2];
  check("after a clear and an unpack");
  // all lists at once: atoms 0 and 4 get records, every other atom none
  const std::vector<int> start = {0, 2, 2, 2, 2, 3};
  h.assign(
      5, start,
      [](int k, HistoryRecord& r) {
        r.partner = 20 + k;
        r.shear[0] = r.shear[1] = r.shear[2] = 0.5 * k;
      },
      2);
  for (auto& list : want) list.clear();
  want[0] = {{20, 0.0, 0.0, 0.0}, {21, 0.5, 0.5, 0.5}};
  want[4] = {{22, 1.0, 1.0, 1.0}};
  check("after assign");
  add(5, 30, 7.0);
  add(4, 31, 8.0);
  check("after adds to assigned lists");
}

TEST(PairTable, ForcesEqualDirectKernelLoop) {
  Spheres s = make_spheres(400, 11);
  const std::vector<int> cand = candidates(s, kSkin);
  const int n = static_cast<int>(s.radius.size());
  ContactHistory history;
  history.resize(n);
  PairTable table;
  table.rebuild(cand, s.view(), history, HistoryMode::reset);
  ASSERT_EQ(table.size(), static_cast<int>(cand.size() / 2));

  std::vector<double> shear(3 * table.size(), 0.0);  // the oracle's own history
  for (int step = 0; step < 3; ++step) {
    Sums got(n), want(n);
    const ContactStats stats =
        table.compute_forces(s.view(), coefficients(), kDt, true, HistoryMode::reset, 1,
                             {got.f.data(), got.torque.data()}, PairTable::kUnknownMotion);
    long touching = 0;
    for (int p = 0; p < table.size(); ++p) {
      int i = cand[2 * p], j = cand[2 * p + 1];
      if (s.tag[i] > s.tag[j]) std::swap(i, j);  // lower tag first, as the table
      ContactPair c;
      for (int a = 0; a < 3; ++a) c.delta[a] = s.x[3 * i + a] - s.x[3 * j + a];
      c.r_i = s.radius[i];
      c.r_j = s.radius[j];
      const double rsq =
          c.delta[0] * c.delta[0] + c.delta[1] * c.delta[1] + c.delta[2] * c.delta[2];
      if (!(rsq < (c.r_i + c.r_j) * (c.r_i + c.r_j))) {
        shear[3 * p] = shear[3 * p + 1] = shear[3 * p + 2] = 0.0;
        continue;
      }
      ++touching;
      c.m_i = s.mass[i];
      c.m_j = s.mass[j];
      c.v_i = &s.v[3 * i];
      c.v_j = &s.v[3 * j];
      c.w_i = &s.omega[3 * i];
      c.w_j = &s.omega[3 * j];
      ContactForce out;
      hertz_mindlin_force(c, coefficients().at(1, 1), kDt, true, &shear[3 * p], out);
      for (int a = 0; a < 3; ++a) {
        want.f[3 * i + a] += out.F[a];
        want.f[3 * j + a] -= out.F[a];
        want.torque[3 * i + a] += out.torque_i[a];
        want.torque[3 * j + a] += out.torque_j[a];
      }
      for (int a = 0; a < 3; ++a) EXPECT_EQ(table.shear(p)[a], shear[3 * p + a]) << "pair " << p;
    }
    EXPECT_EQ(stats.touching, touching);
    ASSERT_GT(touching, 100) << "the test packing should have many contacts";
    double total[3] = {0, 0, 0};
    for (int k = 0; k < 3 * n; ++k) {
      EXPECT_EQ(got.f[k], want.f[k]) << "sphere " << k / 3 << " step " << step;
      EXPECT_EQ(got.torque[k], want.torque[k]) << "sphere " << k / 3 << " step " << step;
      total[k % 3] += got.f[k];
    }
    double scale = 0;
    for (double fk : got.f) scale = std::max(scale, std::fabs(fk));
    for (double t : total) EXPECT_LE(std::fabs(t), 1e-12 * scale * n) << "sum of forces";
    advance(s);
  }
}

// Threads: each sphere's contributions go to the thread whose atom range holds it, or that
// thread adds them itself where all the sphere's pairs are its own (candidates in the order of
// their first end give both kinds of sphere); the thread counts `teams` in turn, step by step, so
// that the flags (and the threads' ranges of pairs, from their measured times) for each team are
// made again. Halfway, the history stored on the last team's threads holds the serial records.
// `stolen`: the blocks of pairs that changed threads (StealingRanges).
void threaded_against_serial(int nspheres, unsigned seed, int steps, const std::vector<int>& teams,
                             long& stolen) {
  Spheres s = make_spheres(nspheres, seed);
  const std::vector<int> cand = candidates(s, kSkin);
  const int n = static_cast<int>(s.radius.size());
  const int last = teams.back();
  ContactHistory history;
  history.resize(n);
  PairTable serial, threaded;
  serial.rebuild(cand, s.view(), history, HistoryMode::liggghts);
  threaded.rebuild(cand, s.view(), history, HistoryMode::liggghts, last);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int step = 0; step < steps; ++step) {
    if (step == steps / 2) {  // a rebuild from the stored shear (the threaded one threaded)
      ContactHistory hs, ht;
      hs.resize(n);
      ht.resize(n);
      serial.store_history(s.view(), HistoryMode::liggghts, hs);
      threaded.store_history(s.view(), HistoryMode::liggghts, ht, last);
      for (int i = 0; i < n; ++i) {  // the same records, in the same order
        ASSERT_EQ(hs.count(i), ht.count(i)) << "sphere " << i;
        std::vector<double> ps(hs.packed_size(i)), pt(ht.packed_size(i));
        hs.pack(i, ps.data());
        ht.pack(i, pt.data());
        ASSERT_EQ(ps, pt) << "sphere " << i;
      }
      const std::vector<int> now = candidates(s, kSkin);
      serial.rebuild(now, s.view(), hs, HistoryMode::liggghts);
      threaded.rebuild(now, s.view(), ht, HistoryMode::liggghts, last);
      ASSERT_EQ(serial.size(), threaded.size());
      int restored = 0;
      for (int p = 0; p < serial.size(); ++p) {
        ASSERT_EQ(serial.touching(p), threaded.touching(p)) << "pair " << p;
        for (int k = 0; k < 3; ++k) ASSERT_EQ(serial.shear(p)[k], threaded.shear(p)[k]);
        restored += serial.touching(p);
      }
      EXPECT_GT(restored, 0) << "no shear restored: the rebuild check checks nothing";
    }
    Sums a(n), b(n);
    if (step % 2 == 1)  // forces already on the spheres (other fixes): the pairs add to them
      for (int k = 0; k < 3 * n; ++k) {
        a.f[k] = b.f[k] = 1e-3 * u(rng);
        a.torque[k] = b.torque[k] = 1e-6 * u(rng);
      }
    serial.compute_forces(s.view(), coefficients(), kDt, true, HistoryMode::liggghts, 1,
                          {a.f.data(), a.torque.data()}, PairTable::kUnknownMotion);
    threaded.compute_forces(s.view(), coefficients(), kDt, true, HistoryMode::liggghts,
                            teams[step % teams.size()], {b.f.data(), b.torque.data()},
                            PairTable::kUnknownMotion);
    for (int k = 0; k < 3 * n; ++k) {
      ASSERT_EQ(a.f[k], b.f[k]) << "sphere " << k / 3 << " step " << step;
      ASSERT_EQ(a.torque[k], b.torque[k]) << "sphere " << k / 3 << " step " << step;
    }
    advance(s);  // pairs come into and out of contact
  }
  stolen = threaded.stolen_blocks();
}

TEST(PairTable, ThreadedBitIdenticalToSerial) {
  long stolen = 0;
  threaded_against_serial(600, 5, 20, {2, 2, 3}, stolen);
}

// The pair loop on more threads than cores (8 on the CI machine's 2): threads start late and
// lose blocks of their ranges of pairs to the others (StealingRanges), whose ends then go
// through lists of their own; the sphere forces keep the serial run's bits.
TEST(PairTable, StolenBlocksKeepTheSerialBits) {
  long stolen = 0;
  threaded_against_serial(4000, 17, 30, {8}, stolen);
#ifdef _OPENMP
  if (!HasFatalFailure() && omp_get_thread_limit() > 1) {
    EXPECT_GT(stolen, 0) << "no block changed threads: nothing was checked";
  }
#endif
}

// SphereForces::clear (fix multisphere/pgs clearing the atoms' forces in its contact pass
// instead of LIGGGHTS' Verlet): on arrays full of NaN, clearing first gives the bits of adding to
// zeros, on 1 and 3 threads, with and without spheres at rest (whose kept sums are added before
// the pair loop); an atom left uncleared stays NaN.
TEST(PairTable, ClearingFirstGivesTheForcesOnZeros) {
  Spheres s = make_spheres(600, 31);
  const std::vector<int> cand = candidates(s, kSkin);
  const int n = static_cast<int>(s.radius.size());
  std::vector<unsigned char> rest(n, 0);
  for (int i = 0; i < n; i += 2) {
    rest[i] = 1;
    for (int k = 0; k < 3; ++k) s.v[3 * i + k] = s.omega[3 * i + k] = 0.0;
  }
  for (const bool at_rest : {false, true}) {
    ContactHistory history;
    history.resize(n);
    PairTable added, cleared1, cleared3;
    added.rebuild(cand, s.view(), history, HistoryMode::reset);
    cleared1.rebuild(cand, s.view(), history, HistoryMode::reset);
    cleared3.rebuild(cand, s.view(), history, HistoryMode::reset, 3);
    SphereData view = s.view();
    if (at_rest) view.rest = rest.data();
    for (int step = 0; step < 4; ++step) {
      Sums zeros(n), nan1(n), nan3(n);
      for (Sums* g : {&nan1, &nan3}) {
        std::fill(g->f.begin(), g->f.end(), std::nan(""));
        std::fill(g->torque.begin(), g->torque.end(), std::nan(""));
      }
      const ContactStats st =
          added.compute_forces(view, coefficients(), kDt, true, HistoryMode::reset, 1,
                               {zeros.f.data(), zeros.torque.data()}, PairTable::kUnknownMotion);
      cleared1.compute_forces(view, coefficients(), kDt, true, HistoryMode::reset, 1,
                              {nan1.f.data(), nan1.torque.data(), true}, PairTable::kUnknownMotion);
      cleared3.compute_forces(view, coefficients(), kDt, true, HistoryMode::reset, 3,
                              {nan3.f.data(), nan3.torque.data(), true}, PairTable::kUnknownMotion);
      ASSERT_GT(st.touching, 0) << "no contact: the comparison compares zeros";
      if (at_rest && step > 0) {
        ASSERT_GT(st.reused, 0) << "no pair at rest reused";
      }
      for (int k = 0; k < 3 * n; ++k) {
        ASSERT_EQ(zeros.f[k], nan1.f[k]) << "sphere " << k / 3 << " step " << step;
        ASSERT_EQ(zeros.f[k], nan3.f[k]) << "sphere " << k / 3 << " step " << step;
        ASSERT_EQ(zeros.torque[k], nan1.torque[k]) << "sphere " << k / 3 << " step " << step;
        ASSERT_EQ(zeros.torque[k], nan3.torque[k]) << "sphere " << k / 3 << " step " << step;
      }
    }
  }
}

// Skipping pairs that are apart and cannot have closed their gap (compute_forces with the
// spheres' largest motion) gives the forces, torques, shear and touching flags of testing every
// pair, to the bit, while the spheres move fast enough for contacts to start and end; and it
// does skip pairs.
TEST(PairTable, SkippingFarPairsChangesNothing) {
  Spheres s = make_spheres(600, 17);
  const std::vector<int> cand = candidates(s, kSkin);
  const int n = static_cast<int>(s.radius.size());
  ContactHistory history;
  history.resize(n);
  PairTable all, skip;
  all.rebuild(cand, s.view(), history, HistoryMode::reset);
  skip.rebuild(cand, s.view(), history, HistoryMode::reset);
  long skipped = 0, started = 0;
  std::vector<char> was(all.size(), 0);
  double moved = 0.0;  // the first call after a rebuild: nothing moved since
  for (int step = 0; step < 200; ++step) {
    Sums a(n), b(n);
    const ContactStats sa =
        all.compute_forces(s.view(), coefficients(), kDt, true, HistoryMode::reset, 1,
                           {a.f.data(), a.torque.data()}, PairTable::kUnknownMotion);
    const ContactStats sb =
        skip.compute_forces(s.view(), coefficients(), kDt, true, HistoryMode::reset,
                            step % 3 == 2 ? 2 : 1, {b.f.data(), b.torque.data()}, moved);
    ASSERT_EQ(sa.tested, all.size());
    ASSERT_EQ(sa.touching, sb.touching) << "step " << step;
    skipped += all.size() - sb.tested;
    for (int p = 0; p < all.size(); ++p) {
      ASSERT_EQ(all.touching(p), skip.touching(p)) << "pair " << p << " step " << step;
      if (step > 0 && all.touching(p) && !was[p]) ++started;
      was[p] = all.touching(p);
      for (int k = 0; k < 3; ++k) ASSERT_EQ(all.shear(p)[k], skip.shear(p)[k]);
    }
    for (int k = 0; k < 3 * n; ++k) {
      ASSERT_EQ(a.f[k], b.f[k]) << "sphere " << k / 3 << " step " << step;
      ASSERT_EQ(a.torque[k], b.torque[k]) << "sphere " << k / 3 << " step " << step;
    }
    // move 30 times a time step (up to 0.15 mm): pairs close and open within the run
    const std::vector<double> before = s.x;
    for (std::size_t k = 0; k < s.x.size(); ++k) s.x[k] += s.v[k] * 30 * kDt;
    moved = 0.0;
    for (int i = 0; i < n; ++i) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(s.x[3 * i + k] - before[3 * i + k], 2);
      moved = std::max(moved, std::sqrt(d2));
    }
  }
  EXPECT_GT(started, 100) << "contacts should start during the run";
  EXPECT_GT(skipped, 50L * all.size()) << "far pairs should be skipped a quarter of the time";
  EXPECT_LT(skipped, 200L * all.size());
}

// Spheres held at rest (SphereData::rest: sleeping clumps): a pair with both ends at rest keeps
// the force of its first evaluation at rest and is not evaluated again while both stay at rest.
// run_at_rest: the spheres of make_spheres(600, seed) at rest except where awake(i) (resting
// ones get zero velocity and spin); at call 20 those where released(i) leave rest at velocity
// v_release; after each call the spheres not at rest move 30 time steps. The table is given the
// real motion (pairs apart wait, pairs at rest among them too) or kUnknownMotion (all tested).
// Oracle at every call: the same table evaluating every pair (the ends at rest do not move and
// have zero velocity and spin, so only the rounding of the shear's re-projection can differ),
// to 1e-12 of the largest sphere force; 2 threads give the serial forces to the bit.
struct AtRest {
  long reused_first = -1;      // pairs reused at the first call
  long reused = 0;             // summed over the calls
  long tested = 0, calls = 0;  // pairs tested, over the calls after the first and the release
  int pairs = 0;
};

template <class Awake, class Released>
AtRest run_at_rest(unsigned seed, Awake awake, Released released, const double v_release[3],
                   bool real_motion) {
  Spheres s = make_spheres(600, seed);
  const std::vector<int> cand = candidates(s, kSkin);
  const int n = static_cast<int>(s.radius.size());
  std::vector<unsigned char> rest(n, 0);
  for (int i = 0; i < n; ++i)
    if (!awake(i)) {
      rest[i] = 1;
      for (int k = 0; k < 3; ++k) s.v[3 * i + k] = s.omega[3 * i + k] = 0.0;
    }
  ContactHistory history;
  history.resize(n);
  PairTable every, held1, held2;
  every.rebuild(cand, s.view(), history, HistoryMode::reset);
  held1.rebuild(cand, s.view(), history, HistoryMode::reset);
  held2.rebuild(cand, s.view(), history, HistoryMode::reset);
  AtRest out;
  out.pairs = every.size();
  double moved = 0.0;  // the first call after a rebuild: nothing moved since
  for (int step = 0; step < 40; ++step) {
    if (step == 20)
      for (int i = 0; i < n; ++i)
        if (released(i)) {
          rest[i] = 0;
          for (int k = 0; k < 3; ++k) s.v[3 * i + k] = v_release[k];
        }
    SphereData held = s.view();
    held.rest = rest.data();
    held.rest_version = step >= 20 ? 1 : 0;
    const double motion = real_motion ? moved : PairTable::kUnknownMotion;
    Sums a(n), b(n), c(n);
    every.compute_forces(s.view(), coefficients(), kDt, true, HistoryMode::reset, 1,
                         {a.f.data(), a.torque.data()}, PairTable::kUnknownMotion);
    const ContactStats sb =
        held1.compute_forces(held, coefficients(), kDt, true, HistoryMode::reset, 1,
                             {b.f.data(), b.torque.data()}, motion);
    held2.compute_forces(held, coefficients(), kDt, true, HistoryMode::reset, 2,
                         {c.f.data(), c.torque.data()}, motion);
    if (step == 0) out.reused_first = sb.reused;
    out.reused += sb.reused;
    if (step > 0 && step != 20) out.tested += sb.tested, ++out.calls;
    double largest = 0.0;
    for (double f : a.f) largest = std::max(largest, std::abs(f));
    for (int k = 0; k < 3 * n; ++k) {
      EXPECT_NEAR(a.f[k], b.f[k], 1e-12 * largest) << "sphere " << k / 3 << " step " << step;
      EXPECT_NEAR(a.torque[k], b.torque[k], 1e-12 * largest * 0.025)
          << "sphere " << k / 3 << " step " << step;
      EXPECT_EQ(b.f[k], c.f[k]) << "sphere " << k / 3 << " step " << step;
      EXPECT_EQ(b.torque[k], c.torque[k]) << "sphere " << k / 3 << " step " << step;
      if (::testing::Test::HasFailure()) return out;
    }
    const std::vector<double> before = s.x;
    for (int i = 0; i < n; ++i)  // only the spheres not at rest move
      if (!rest[i])
        for (int k = 0; k < 3; ++k) s.x[3 * i + k] += s.v[3 * i + k] * 30 * kDt;
    moved = 0.0;
    for (int i = 0; i < n; ++i) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(s.x[3 * i + k] - before[3 * i + k], 2);
      moved = std::max(moved, std::sqrt(d2));
    }
  }
  return out;
}

// Two thirds at rest, a third of those released half-way: pairs do get reused, and a sphere
// released from rest gets its pairs evaluated again.
TEST(PairTable, PairsAtRestKeepTheirForce) {
  const double v[3] = {0.3, 0.3, 0.3};
  const AtRest r = run_at_rest(
      23, [](int i) { return i % 3 == 0; }, [](int i) { return i % 3 == 1; }, v, false);
  EXPECT_EQ(r.reused_first, 0) << "the first evaluation at rest is an evaluation";
  EXPECT_GT(r.reused, 30L * 50) << "pairs at rest should be reused";
}

// Nearly every sphere at rest (1 in 40 awake), the real motion given, spheres 100..199 released
// half-way: most groups of 64 pairs have no pair to visit, the few visited pairs among them still
// get their forces, pairs apart at rest are kept apart untested; most pairs are not tested.
TEST(PairTable, MostlyRestingPairsKeepTheirForce) {
  const double v[3] = {0.2, 0.2, -0.3};
  const AtRest r = run_at_rest(
      29, [](int i) { return i % 40 == 0; }, [](int i) { return i >= 100 && i < 200; }, v, true);
  EXPECT_LT(r.tested, r.calls * r.pairs / 4) << "pairs at rest should not be tested";
}

// Two spheres in contact with sliding, then pulled apart: history reset clears the shear at
// separation, history liggghts keeps it (stock keeps it until the next rebuild); the stored
// history holds the pair only while touching (reset) or once touched (liggghts).
TEST(PairTable, HistoryRulesAtSeparation) {
  for (HistoryMode mode : {HistoryMode::reset, HistoryMode::liggghts}) {
    Spheres s;
    s.x = {0, 0, 0, 0.019, 0, 0};
    s.v = {0, 0.1, 0, 0, -0.1, 0};
    s.omega = {0, 0, 0, 0, 0, 0};
    s.radius = {0.01, 0.01};
    s.mass = {0.01, 0.01};
    s.type = {1, 1};
    s.tag = {1, 2};
    ContactHistory history;
    history.resize(2);
    PairTable table;
    table.rebuild({0, 1}, s.view(), history, mode);
    Sums touching(2), f(2);
    table.compute_forces(s.view(), coefficients(), kDt, true, mode, 1,
                         {touching.f.data(), touching.torque.data()}, PairTable::kUnknownMotion);
    ASSERT_TRUE(table.touching(0));
    EXPECT_GT(std::fabs(table.shear(0)[1]), 0.0);
    const double kept = table.shear(0)[1];
    s.x[3] = 0.0205;  // apart, within the skin
    table.compute_forces(s.view(), coefficients(), kDt, true, mode, 1,
                         {f.f.data(), f.torque.data()}, PairTable::kUnknownMotion);
    EXPECT_FALSE(table.touching(0));
    for (double fk : f.f) EXPECT_EQ(fk, 0.0);
    table.store_history(s.view(), mode, history);
    if (mode == HistoryMode::reset) {
      EXPECT_EQ(table.shear(0)[1], 0.0);
      EXPECT_EQ(history.find(0, 2), nullptr);
    } else {
      EXPECT_EQ(table.shear(0)[1], kept);
      ASSERT_NE(history.find(0, 2), nullptr);
      EXPECT_EQ(history.find(0, 2)->shear[1], kept);
      ASSERT_NE(history.find(1, 1), nullptr);
    }
  }
}

}  // namespace
}  // namespace movbed::clump
