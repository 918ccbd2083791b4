// movbed's clump integrator (liggghts_plugins/clump/include/movbed/clump/rigid_body.h) against
// stock LIGGGHTS fix multisphere's arithmetic as oracle: the Debian library's own
// MathExtra::angmom_to_omega, richardson, q_to_exyz and matvec, called in the order of stock's
// FixMultisphere::initial_integrate, final_integrate, set_xv and set_v (fix_multisphere.cpp).
// Random bodies (masses, inertia with zero components, frozen force and torque components,
// bodies still streaming in), in stock's body-table layout, 300 chained steps, 1 and 2
// threads: every value must be equal to the bit (memcmp). A fused multiply-add anywhere in the
// kernels fails it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "math_extra.h"
#include "movbed/clump/rigid_body.h"

namespace movbed::testing {
namespace {

constexpr int kBodies = 400;
constexpr int kMembers = 6;  // spheres per body

// The stock body table: [body][component], as LIGGGHTS' containers hold it.
struct Stock {
  std::vector<std::array<double, 3>> x, v, f, t, m, w, inertia, ex, ey, ez, v_stream;
  std::vector<std::array<double, 4>> q;
  std::vector<double> mass, density;
  std::vector<std::array<bool, 3>> fflag, tflag;
  std::vector<int> start_step;
};

Stock random_bodies(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.1, 1.0);
  Stock s;
  for (int b = 0; b < kBodies; ++b) {
    s.x.push_back({u(rng), u(rng), u(rng)});
    s.v.push_back({u(rng), u(rng), u(rng)});
    s.m.push_back({1e-4 * u(rng), 1e-4 * u(rng), 1e-4 * u(rng)});
    std::array<double, 3> inertia = {1e-5 * pos(rng), 1e-5 * pos(rng), 1e-5 * pos(rng)};
    if (b % 17 == 0) inertia[b % 3] = 0.0;  // a rod-like body: stock zeroes that spin
    s.inertia.push_back(inertia);
    double q[4] = {u(rng), u(rng), u(rng), u(rng)};
    MathExtra::qnormalize(q);
    s.q.push_back({q[0], q[1], q[2], q[3]});
    std::array<double, 3> ex, ey, ez;
    MathExtra::q_to_exyz(q, ex.data(), ey.data(), ez.data());
    s.ex.push_back(ex), s.ey.push_back(ey), s.ez.push_back(ez);
    s.w.push_back({0, 0, 0});
    s.f.push_back({0, 0, 0}), s.t.push_back({0, 0, 0});
    s.v_stream.push_back({u(rng), u(rng), u(rng)});
    s.mass.push_back(0.01 * pos(rng));
    s.density.push_back(2650.0 * pos(rng));
    s.fflag.push_back({b % 5 != 1, true, b % 7 != 2});
    s.tflag.push_back({true, b % 11 != 3, b % 5 != 1});
    s.start_step.push_back(b % 13 == 0 ? 150 : 0);  // these stream in until step 150
  }
  return s;
}

// movbed's view of a body table laid out as stock's (one record per body).
clump::BodySet view_of(Stock& s) {
  clump::BodySet o;
  o.n = static_cast<int>(s.mass.size());
  o.x = s.x[0].data(), o.v = s.v[0].data(), o.angmom = s.m[0].data(), o.omega = s.w[0].data();
  o.ex = s.ex[0].data(), o.ey = s.ey[0].data(), o.ez = s.ez[0].data(), o.quat = s.q[0].data();
  o.f = s.f[0].data(), o.torque = s.t[0].data(), o.inertia = s.inertia[0].data();
  o.v_stream = s.v_stream[0].data(), o.mass = s.mass.data(), o.density = s.density.data();
  o.free_force = s.fflag[0].data(), o.free_torque = s.tflag[0].data();
  o.start_step = s.start_step.data();
  return o;
}

// Stock's initial_integrate body loop (fix_multisphere.cpp), with the library's MathExtra.
void stock_first_half(Stock& s, const clump::StepConstants& c) {
  for (int b = 0; b < kBodies; ++b) {
    if (c.stream && c.step < s.start_step[b]) {
      s.v[b] = s.v_stream[b];
      for (int k = 0; k < 3; ++k) s.x[b][k] += c.dtv * s.v[b][k];
      continue;
    }
    const double add = 1.0 + c.added_mass / s.density[b];
    const double dtfm = c.dtf / (s.mass[b] * add);
    for (int k = 0; k < 3; ++k)
      if (s.fflag[b][k]) s.v[b][k] += dtfm * s.f[b][k];
    for (int k = 0; k < 3; ++k) s.x[b][k] += c.dtv * s.v[b][k];
    const double dtt = c.dtf / add;
    for (int k = 0; k < 3; ++k)
      if (s.tflag[b][k]) s.m[b][k] += dtt * s.t[b][k];
    MathExtra::angmom_to_omega(s.m[b].data(), s.ex[b].data(), s.ey[b].data(), s.ez[b].data(),
                               s.inertia[b].data(), s.w[b].data());
    MathExtra::richardson(s.q[b].data(), s.m[b].data(), s.w[b].data(), s.inertia[b].data(), c.dtq);
    MathExtra::q_to_exyz(s.q[b].data(), s.ex[b].data(), s.ey[b].data(), s.ez[b].data());
  }
}

// Stock's final_integrate body loop.
void stock_second_half(Stock& s, const clump::StepConstants& c) {
  for (int b = 0; b < kBodies; ++b) {
    if (c.stream && c.step < s.start_step[b]) continue;
    const double add = 1.0 + c.added_mass / s.density[b];
    const double dtfm = c.dtf / (s.mass[b] * add);
    for (int k = 0; k < 3; ++k)
      if (s.fflag[b][k]) s.v[b][k] += dtfm * s.f[b][k];
    const double dtt = c.dtf / add;
    for (int k = 0; k < 3; ++k)
      if (s.tflag[b][k]) s.m[b][k] += dtt * s.t[b][k];
    MathExtra::angmom_to_omega(s.m[b].data(), s.ex[b].data(), s.ey[b].data(), s.ez[b].data(),
                               s.inertia[b].data(), s.w[b].data());
  }
}

// Stock's set_xv (positions) or set_v for atom i of body b with image shift `shift`.
void stock_place(const Stock& s, int b, const double* d, const double* shift, bool positions,
                 double* x, double* v, double* w) {
  double p[3];
  MathExtra::matvec(s.ex[b].data(), s.ey[b].data(), s.ez[b].data(), d, p);
  const double* o = s.w[b].data();
  v[0] = o[1] * p[2] - o[2] * p[1] + s.v[b][0];
  v[1] = o[2] * p[0] - o[0] * p[2] + s.v[b][1];
  v[2] = o[0] * p[1] - o[1] * p[0] + s.v[b][2];
  if (positions)
    for (int k = 0; k < 3; ++k) x[k] = p[k] + (s.x[b][k] - shift[k]);
  for (int k = 0; k < 3; ++k) w[k] = o[k];
}

template <class A>
bool same_bits(const std::vector<A>& stock, const std::vector<A>& ours) {
  return std::memcmp(stock.data(), ours.data(), stock.size() * sizeof(A)) == 0;
}

class RigidBody : public ::testing::TestWithParam<int> {};

TEST_P(RigidBody, StepsAndPlacementEqualStockToTheBit) {
  const int threads = GetParam();
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Stock stock = random_bodies(rng);
  Stock mine = stock;  // movbed's kernels advance this copy in place
  const clump::BodySet ours = view_of(mine);
  // members: kMembers atoms per body, in shuffled atom order, some with periodic image shifts
  const int atoms = kBodies * kMembers;
  std::vector<int> order(atoms), start(kBodies + 1), atom(atoms);
  for (int i = 0; i < atoms; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<double> displace(3 * atoms), shift(3 * atoms, 0.0);
  std::vector<int> image(3 * atoms, 0);
  const double period[3] = {2.5, 1.0, 0.75};
  std::vector<int> body_of(atoms);
  for (int b = 0; b <= kBodies; ++b) start[b] = b * kMembers;
  for (int q = 0; q < atoms; ++q) {
    const int i = order[q];
    atom[q] = i;
    body_of[i] = q / kMembers;
    for (int k = 0; k < 3; ++k) displace[3 * i + k] = 0.01 * u(rng);
    if (i % 9 == 0) image[3 * i] = -1, image[3 * i + 2] = 1;                      // periodic images
    for (int k = 0; k < 3; ++k) shift[3 * i + k] = image[3 * i + k] * period[k];  // as set_xv
  }
  const clump::Members members{
      start.data(), atom.data(), displace.data(), image.data(), {period[0], period[1], period[2]}};
  std::vector<double> x(3 * atoms), v(3 * atoms), w(3 * atoms);
  std::vector<double> xs(3 * atoms), vs(3 * atoms), ws(3 * atoms);
  clump::StepConstants c;
  c.dtv = 2e-5, c.dtf = 0.5 * 2e-5, c.dtq = 0.5 * 2e-5, c.added_mass = 0.5 * 1000.0;
  c.stream = true;
  for (int step = 1; step <= 300; ++step) {
    c.step = step;
    for (int b = 0; b < kBodies; ++b)  // forces and torques as a contact pass would give
      for (int k = 0; k < 3; ++k) {
        stock.f[b][k] = mine.f[b][k] = 0.05 * u(rng);
        stock.t[b][k] = mine.t[b][k] = 1e-4 * u(rng);
      }
    // set_xv (positions) or set_v, stock's and ours, compared to the bit
    const auto place_both = [&](bool positions) {
      for (int i = 0; i < atoms; ++i)
        stock_place(stock, body_of[i], &displace[3 * i], &shift[3 * i], positions, &xs[3 * i],
                    &vs[3 * i], &ws[3 * i]);
      clump::place_spheres(ours, members, positions, x.data(), v.data(), w.data(), threads);
      EXPECT_EQ(std::memcmp(x.data(), xs.data(), x.size() * sizeof(double)), 0) << "x";
      EXPECT_EQ(std::memcmp(v.data(), vs.data(), v.size() * sizeof(double)), 0) << "v";
      EXPECT_EQ(std::memcmp(w.data(), ws.data(), w.size() * sizeof(double)), 0) << "omega";
    };
    stock_first_half(stock, c);
    clump::first_half_step(ours, c, threads);
    place_both(true);
    ASSERT_FALSE(HasFailure()) << "placement after the first half, step " << step;
    stock_second_half(stock, c);
    clump::second_half_step(ours, c, threads);
    place_both(false);
    ASSERT_FALSE(HasFailure()) << "placement after the second half, step " << step;
    ASSERT_TRUE(same_bits(stock.x, mine.x)) << "x_cm, step " << step;
    ASSERT_TRUE(same_bits(stock.v, mine.v)) << "v_cm, step " << step;
    ASSERT_TRUE(same_bits(stock.m, mine.m)) << "angular momentum, step " << step;
    ASSERT_TRUE(same_bits(stock.w, mine.w)) << "omega, step " << step;
    ASSERT_TRUE(same_bits(stock.ex, mine.ex) && same_bits(stock.ey, mine.ey) &&
                same_bits(stock.ez, mine.ez))
        << "axes, step " << step;
    ASSERT_TRUE(same_bits(stock.q, mine.q)) << "quaternion, step " << step;
    // the inputs are read only
    ASSERT_TRUE(same_bits(stock.f, mine.f) && same_bits(stock.t, mine.t) &&
                same_bits(stock.inertia, mine.inertia) && same_bits(stock.v_stream, mine.v_stream))
        << "inputs, step " << step;
  }
  // the run moved every free body and turned it: the comparison saw real motion
  double turned = 0;
  for (int b = 0; b < kBodies; ++b) turned += std::fabs(mine.w[b][0]);
  EXPECT_GT(turned, 0.0);
}

// Sleeping bodies (BodySet::rest, fix multisphere/pgs keyword sleep): both half steps leave them
// exactly as they are, the placement skips the owned spheres of those already placed at rest
// (they keep what they hold) and places their ghost images and every sphere of the others;
// every awake body gets, to the bit, what it gets with no body asleep (the runs of awake bodies
// between sleeping ones are advanced on their own).
TEST_P(RigidBody, SleepingBodiesAreHeld) {
  const int threads = GetParam();
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Stock all = random_bodies(rng);
  for (int b = 0; b < kBodies; ++b) all.start_step[b] = 0;  // none streaming
  Stock some = all;
  std::vector<unsigned char> rest(kBodies, clump::kAwake);
  for (int b = 0; b < kBodies; ++b)  // runs of sleeping bodies of several lengths
    if (b % 7 == 3 || (b / 64) % 3 == 1 || (b % 64 > 20 && b % 64 < 25))
      rest[b] = b % 2 ? clump::kAsleepPlaced : clump::kAsleep;
  const clump::BodySet mine_all = view_of(all);
  clump::BodySet mine_some = view_of(some);
  mine_some.rest = rest.data();
  const Stock before = some;
  std::vector<int> start(kBodies + 1), atom(kBodies * kMembers);
  std::vector<double> displace(3 * atom.size());
  std::vector<int> image(3 * atom.size(), 0);
  for (int b = 0; b <= kBodies; ++b) start[b] = b * kMembers;
  for (std::size_t q = 0; q < atom.size(); ++q) atom[q] = static_cast<int>(q);
  for (double& d : displace) d = 0.01 * u(rng);
  // the last 300 atoms are ghost images (of sleeping bodies only those are placed)
  const int owned = static_cast<int>(atom.size()) - 300;
  const clump::Members members{start.data(), atom.data(), displace.data(),
                               image.data(), {1, 1, 1},   owned};
  clump::StepConstants c;
  c.dtv = 2e-5, c.dtf = 0.5 * 2e-5, c.dtq = 0.5 * 2e-5;
  constexpr double kUntouched = -12345.0;
  for (int step = 1; step <= 50; ++step) {
    c.step = step;
    for (int b = 0; b < kBodies; ++b)
      for (int k = 0; k < 3; ++k) {
        all.f[b][k] = some.f[b][k] = 0.05 * u(rng);
        all.t[b][k] = some.t[b][k] = 1e-4 * u(rng);
      }
    clump::first_half_step(mine_all, c, threads);
    clump::first_half_step(mine_some, c, threads);
    std::vector<double> xa(3 * atom.size()), va(xa.size()), wa(xa.size());
    std::vector<double> xs(xa.size(), kUntouched), vs(xa.size(), kUntouched),
        ws(xa.size(), kUntouched);
    clump::place_spheres(mine_all, members, true, xa.data(), va.data(), wa.data(), threads);
    clump::place_spheres(mine_some, members, true, xs.data(), vs.data(), ws.data(), threads);
    clump::second_half_step(mine_all, c, threads);
    clump::second_half_step(mine_some, c, threads);
    for (int b = 0; b < kBodies; ++b) {
      const Stock& want = rest[b] == clump::kAwake ? all : before;
      const auto same = [&](const auto& a, const auto& o) {
        return std::memcmp(a[b].data(), o[b].data(), sizeof(a[b])) == 0;
      };
      ASSERT_TRUE(same(want.x, some.x) && same(want.v, some.v) && same(want.m, some.m) &&
                  same(want.w, some.w) && same(want.q, some.q) && same(want.ex, some.ex) &&
                  same(want.ey, some.ey) && same(want.ez, some.ez))
          << "body " << b << " (rest " << int(rest[b]) << ") at step " << step;
      for (int q = start[b]; q < start[b + 1]; ++q)
        for (int k = 0; k < 3; ++k) {
          const std::size_t i = 3 * static_cast<std::size_t>(atom[q]) + k;
          if (rest[b] == clump::kAsleepPlaced && atom[q] < owned) {
            ASSERT_EQ(xs[i], kUntouched) << "owned sphere of placed sleeping body " << b;
            ASSERT_EQ(vs[i], kUntouched);
            continue;
          }
          ASSERT_NE(xs[i], kUntouched) << "sphere of body " << b << " not placed";
          if (rest[b] == clump::kAwake) {
            ASSERT_EQ(xs[i], xa[i]) << "sphere of awake body " << b;
            ASSERT_EQ(vs[i], va[i]);
            ASSERT_EQ(ws[i], wa[i]);
          }
        }
    }
  }
  // the awake bodies did move (the comparison saw motion)
  EXPECT_NE(std::memcmp(all.x.data(), before.x.data(), all.x.size() * sizeof(all.x[0])), 0);
}

TEST(RigidBodyNorm, QuaternionStepKeepsItsNorm) {
  std::mt19937_64 rng(7);
  Stock mine = random_bodies(rng);
  const clump::BodySet ours = view_of(mine);
  clump::StepConstants c;
  c.dtv = 1e-3, c.dtf = 0.5e-3, c.dtq = 0.5e-3;
  for (int b = 0; b < kBodies; ++b)
    for (int k = 0; k < 3; ++k) mine.m[b][k] *= 100.0;  // spin fast: many turns
  for (int step = 0; step < 2000; ++step) clump::first_half_step(ours, c, 1);
  for (int b = 0; b < kBodies; ++b) {
    double n = 0;
    for (int k = 0; k < 4; ++k) n += mine.q[b][k] * mine.q[b][k];
    EXPECT_NEAR(n, 1.0, 1e-14) << "body " << b;
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, RigidBody, ::testing::Values(1, 2));

}  // namespace
}  // namespace movbed::testing
