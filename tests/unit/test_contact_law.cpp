// movbed's Hertz-Mindlin kernel (liggghts_plugins/clump/include/movbed/clump/contact_law.h)
// against LIGGGHTS' own contact model as oracle: ContactModel<GranStyle<HERTZ,
// TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT>> from the Debian headers (the
// model lists style_*_model.h that Debian does not install are generated in the build tree by
// tests/CMakeLists.txt), with its coefficients from LIGGGHTS' property registry
// (createYeff, createGeff, createBetaEff, coefficientFriction of two atom types).
// The same model made for a wall (is_wall) is the oracle of the wall kernel, bit for bit.
// Sweep: overlaps 1e-7..0.3 of the smaller radius, size ratios to 10, mass ratios, approach and
// tangential velocities, spins, initial shear from zero to far beyond the Coulomb limit, with
// and without history update. Required: force, both torques and the updated shear equal to
// 1e-12 relative (to the largest component of each vector).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "contact_models.h"
#include "force.h"
#include "lammps.h"
#include "liggghts_instance.h"
#include "movbed/clump/contact_law.h"
#include "update.h"

namespace movbed::testing {
namespace {

using namespace LIGGGHTS::ContactModels;
using Oracle =
    ContactModel<GranStyle<HERTZ, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT>>;

class CountingHistory : public LIGGGHTS::IContactHistorySetup {
 public:
  int add_history_value(std::string, std::string) override { return n++; }
  int n = 0;
};

constexpr double kY[3] = {0, 5e7, 2e9}, kNu[3] = {0, 0.25, 0.3};
constexpr double kE[3][3] = {{0, 0, 0}, {0, 0.5, 0.8}, {0, 0.8, 0.95}};
constexpr double kMu[3][3] = {{0, 0, 0}, {0, 0.5, 0.3}, {0, 0.3, 0.9}};
constexpr double kDt = 2e-5;

class ContactLaw : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    li_ = new LiggghtsInstance;
    li_->commands({"units si", "atom_style sphere", "region box block 0 1 0 1 0 1 units box",
                   "create_box 2 box", "timestep 2e-5", "hard_particles yes",
                   "create_atoms 1 single 0.2 0.5 0.5 units box",
                   "create_atoms 2 single 0.8 0.5 0.5 units box",
                   "fix m1 all property/global youngsModulus peratomtype 5e7 2e9",
                   "fix m2 all property/global poissonsRatio peratomtype 0.25 0.3",
                   "fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.8 "
                   "0.8 0.95",
                   "fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 "
                   "0.3 0.9"});
    LAMMPS_NS::LAMMPS* lmp = &li_->lmp();
    oracle_ = new Oracle(lmp, &history_, false, Oracle::STYLE_HASHCODE);
    wall_oracle_ = new Oracle(lmp, &wall_history_, true, Oracle::STYLE_HASHCODE);
    const auto set_up = [&](Oracle* model, CountingHistory* history) {
      Settings settings(lmp);  // the defaults, as `model hertz tangential history` alone
      model->registerSettings(settings);
      model->postSettings(history);
    };
    set_up(oracle_, &history_);
    set_up(wall_oracle_, &wall_history_);
    lmp->force->registry.init();  // as LIGGGHTS' pair/wall init: registry first, then connect
    oracle_->connectToProperties(lmp->force->registry);
    wall_oracle_->connectToProperties(lmp->force->registry);
  }
  static void TearDownTestSuite() {
    delete wall_oracle_;
    delete oracle_;
    delete li_;
  }
  static LiggghtsInstance* li_;
  static Oracle* oracle_;
  static Oracle* wall_oracle_;  // as fix wall/gran's model (is_wall)
  static CountingHistory history_, wall_history_;
};

LiggghtsInstance* ContactLaw::li_ = nullptr;
Oracle* ContactLaw::oracle_ = nullptr;
Oracle* ContactLaw::wall_oracle_ = nullptr;
CountingHistory ContactLaw::history_;
CountingHistory ContactLaw::wall_history_;

// The velocities, spin of i, history and update flags of a contact for LIGGGHTS' model.
void set_motion(SurfacesIntersectData& sd, double* v_i, double* v_j, double* w_i, double* hist,
                bool update) {
  sd.v_i = v_i;
  sd.v_j = v_j;
  sd.omega_i = w_i;
  sd.contact_history = hist;
  sd.computeflag = 1;
  sd.shearupdate = update ? 1 : 0;
}

// Whether the updated shear sits at the Coulomb cap (the sliding branch) after LIGGGHTS' model
// computed sd's contact: |shear| kt >= mu |Fn|, within rounding.
bool at_coulomb_cap(const double shear[3], const SurfacesIntersectData& sd, double mu) {
  const double size = std::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
  return size > 0 && std::abs(sd.Fn) > 0 && sd.kt * size >= 0.999999 * mu * std::abs(sd.Fn);
}

clump::ContactCoefficients movbed_coefficients(int ti, int tj) {
  clump::ContactCoefficients c;
  c.Y_eff = clump::effective_youngs_modulus(kY[ti], kNu[ti], kY[tj], kNu[tj]);
  c.G_eff = clump::effective_shear_modulus(kY[ti], kNu[ti], kY[tj], kNu[tj]);
  c.beta = clump::damping_beta(kE[ti][tj]);
  c.mu = kMu[ti][tj];
  return c;
}

double scale_of(const double* a, const double* b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s = std::max({s, std::abs(a[k]), std::abs(b[k])});
  return s > 0 ? s : 1.0;
}

void expect_close(const double* got, const double* want, const std::string& what) {
  const double scale = scale_of(got, want);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(got[k], want[k], 1e-12 * scale) << what << "[" << k << "]";
}

TEST_F(ContactLaw, MatchesLiggghtsHertzTangentialHistory) {
  ASSERT_EQ(history_.n, 3);  // the oracle's history is the 3 shear components
  ASSERT_EQ(li_->lmp().update->dt, kDt);
  std::mt19937 rng(314159);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  int sliding = 0, sticking = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int ti = 1 + trial % 2, tj = 1 + (trial / 2) % 2;
    const double r_i = 0.002 + 0.05 * pos(rng), r_j = r_i * std::pow(10.0, u(rng));
    const double overlap = std::min(r_i, r_j) * std::pow(10.0, -7.0 + 6.5 * pos(rng));
    const double dist = r_i + r_j - std::min(overlap, 0.3 * std::min(r_i, r_j));
    double n[3] = {u(rng), u(rng), u(rng)};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double v_i[3], v_j[3], w_i[3], w_j[3], delta[3];
    for (int k = 0; k < 3; ++k) {
      delta[k] = dist * n[k] / nn;
      v_i[k] = 2 * u(rng);
      v_j[k] = 2 * u(rng);
      w_i[k] = 50 * u(rng);
      w_j[k] = 50 * u(rng);
    }
    const double m_i = 0.01 + 5 * pos(rng), m_j = m_i * std::pow(10.0, u(rng));
    // Initial shear from none to far beyond the Coulomb limit.
    const double shear_size = std::pow(10.0, -9.0 + 7.0 * pos(rng)) * (trial % 7 == 0 ? 0 : 1);
    double shear0[3] = {shear_size * u(rng), shear_size * u(rng), shear_size * u(rng)};
    const bool update = trial % 5 != 0;

    SurfacesIntersectData sd;
    double hist[3] = {shear0[0], shear0[1], shear0[2]};
    sd.i = 0;
    sd.j = 1;
    sd.itype = ti;
    sd.jtype = tj;
    sd.radi = r_i;
    sd.radj = r_j;
    sd.radsum = r_i + r_j;
    for (int k = 0; k < 3; ++k) sd.delta[k] = delta[k];
    sd.rsq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
    sd.r = std::sqrt(sd.rsq);
    sd.rinv = 1.0 / sd.r;
    for (int k = 0; k < 3; ++k) sd.en[k] = delta[k] * sd.rinv;
    sd.mi = m_i;
    sd.mj = m_j;
    sd.meff = m_i * m_j / (m_i + m_j);
    set_motion(sd, v_i, v_j, w_i, hist, update);
    sd.omega_j = w_j;
    ForceData fi, fj;
    oracle_->surfacesIntersect(sd, fi, fj);

    clump::ContactPair p;
    for (int k = 0; k < 3; ++k) p.delta[k] = delta[k];
    p.r_i = r_i;
    p.r_j = r_j;
    p.m_i = m_i;
    p.m_j = m_j;
    p.v_i = v_i;
    p.v_j = v_j;
    p.w_i = w_i;
    p.w_j = w_j;
    double shear[3] = {shear0[0], shear0[1], shear0[2]};
    clump::ContactForce out;
    clump::hertz_mindlin_force(p, movbed_coefficients(ti, tj), kDt, update, shear, out);

    const std::string what = "trial " + std::to_string(trial);
    expect_close(out.F, fi.delta_F, what + " force on i");
    const double minus_f_j[3] = {-fj.delta_F[0], -fj.delta_F[1], -fj.delta_F[2]};
    expect_close(out.F, minus_f_j, what + " force on j");
    expect_close(out.torque_i, fi.delta_torque, what + " torque on i");
    expect_close(out.torque_j, fj.delta_torque, what + " torque on j");
    expect_close(shear, hist, what + " shear");
    at_coulomb_cap(shear, sd, kMu[ti][tj]) ? ++sliding : ++sticking;
    if (HasFailure()) break;
  }
  // The sweep covers both branches of the Coulomb cap.
  EXPECT_GT(sliding, 400);
  EXPECT_GT(sticking, 400);
}

// The vectorised kernel (hertz_mindlin_batch, contact_batch.cpp) against the scalar one, lane by
// lane and bit for bit (memcmp): the same sweep of sizes, overlaps, velocities, spins and shear
// (none, small, far beyond the Coulomb cap), both atom-type pairs, with and without history
// update, in batches filled to every length from 1 to full.
TEST_F(ContactLaw, BatchKernelBitIdenticalToScalar) {
  std::mt19937 rng(271828);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  int sliding = 0, sticking = 0, lanes = 0;
  for (int round = 0; round < 2 * clump::ContactBatch::kSize; ++round) {
    const bool update = round % 2 == 0;
    clump::ContactBatch batch;
    batch.n = 1 + round / 2;
    std::vector<clump::ContactForce> want(batch.n);
    std::vector<std::array<double, 3>> want_shear(batch.n);
    std::vector<double> want_overlap(batch.n);
    for (int l = 0; l < batch.n; ++l) {
      const int ti = 1 + l % 2, tj = 1 + (l / 2 + round) % 2;
      const double r_i = 0.002 + 0.05 * pos(rng), r_j = r_i * std::pow(10.0, u(rng));
      const double overlap = std::min(r_i, r_j) * std::pow(10.0, -7.0 + 6.5 * pos(rng));
      const double dist = r_i + r_j - std::min(overlap, 0.3 * std::min(r_i, r_j));
      double n[3] = {u(rng), u(rng), u(rng)};
      const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      double v_i[3], v_j[3], w_i[3], w_j[3];
      clump::ContactPair p;
      for (int k = 0; k < 3; ++k) {
        p.delta[k] = dist * n[k] / nn;
        v_i[k] = 2 * u(rng), v_j[k] = 2 * u(rng);
        w_i[k] = 50 * u(rng), w_j[k] = 50 * u(rng);
      }
      p.r_i = r_i, p.r_j = r_j;
      p.m_i = 0.01 + 5 * pos(rng), p.m_j = p.m_i * std::pow(10.0, u(rng));
      p.v_i = v_i, p.v_j = v_j, p.w_i = w_i, p.w_j = w_j;
      const double size = std::pow(10.0, -9.0 + 7.0 * pos(rng)) * (l % 7 == 0 ? 0 : 1);
      double shear[3] = {size * u(rng), size * u(rng), size * u(rng)};
      const clump::ContactCoefficients c = movbed_coefficients(ti, tj);
      for (int k = 0; k < 3; ++k) {
        batch.delta[k][l] = p.delta[k];
        batch.vr[k][l] = v_i[k] - v_j[k];
        batch.w_i[k][l] = w_i[k], batch.w_j[k][l] = w_j[k];
        batch.shear[k][l] = shear[k];
      }
      batch.r_i[l] = r_i, batch.r_j[l] = r_j, batch.m_i[l] = p.m_i, batch.m_j[l] = p.m_j;
      batch.Y_eff[l] = c.Y_eff, batch.G_eff[l] = c.G_eff, batch.beta[l] = c.beta;
      batch.mu[l] = c.mu;
      clump::hertz_mindlin_force(p, c, kDt, update, shear, want[l]);
      for (int k = 0; k < 3; ++k) want_shear[l][k] = shear[k];
      const double rsq =
          p.delta[0] * p.delta[0] + p.delta[1] * p.delta[1] + p.delta[2] * p.delta[2];
      want_overlap[l] = (r_i + r_j - std::sqrt(rsq)) / std::min(r_i, r_j);
      const double Fn_size = std::sqrt(want[l].F[0] * want[l].F[0] + want[l].F[1] * want[l].F[1] +
                                       want[l].F[2] * want[l].F[2]);
      const double sh = std::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
      (sh > 0 && sh * 8 * c.G_eff > 1e-3 * Fn_size) ? ++sliding : ++sticking;
    }
    clump::hertz_mindlin_batch(batch, kDt, update);
    for (int l = 0; l < batch.n; ++l, ++lanes) {
      const std::string what = "round " + std::to_string(round) + " lane " + std::to_string(l);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(0, std::memcmp(&batch.F[k][l], &want[l].F[k], sizeof(double))) << what;
        EXPECT_EQ(0, std::memcmp(&batch.torque_i[k][l], &want[l].torque_i[k], sizeof(double)))
            << what;
        EXPECT_EQ(0, std::memcmp(&batch.torque_j[k][l], &want[l].torque_j[k], sizeof(double)))
            << what;
        EXPECT_EQ(0, std::memcmp(&batch.shear[k][l], &want_shear[l][k], sizeof(double))) << what;
      }
      EXPECT_EQ(0, std::memcmp(&batch.overlap[l], &want_overlap[l], sizeof(double))) << what;
      if (HasFailure()) return;
    }
  }
  EXPECT_EQ(lanes, clump::ContactBatch::kSize * (clump::ContactBatch::kSize + 1));
  EXPECT_GT(sliding, 200);  // sheared lanes: the Coulomb cap's branches both run
  EXPECT_GT(sticking, 200);
}

// The wall kernel (hertz_mindlin_wall_force) against the same model made for a wall, set up as
// Granular::compute_force sets it up for a primitive wall (fix_wall_gran_base.h: r = r_i less
// the overlap, R* = r_i, m* = m_i, the wall at rest, i_forces zeroed), bit for bit (memcmp):
// force, torque and the updated wall history, over the sweep of the pair test (the wall's atom
// type either type), with and without history update.
TEST_F(ContactLaw, WallKernelBitIdenticalToLiggghts) {
  ASSERT_EQ(wall_history_.n, 3);
  std::mt19937 rng(161803);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  int sliding = 0, sticking = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int ti = 1 + trial % 2, tw = 1 + (trial / 2) % 2;
    const double r_i = 0.002 + 0.05 * pos(rng);
    const double overlap = std::min(0.3, std::pow(10.0, -7.0 + 6.5 * pos(rng))) * r_i;
    double n[3] = {u(rng), u(rng), u(rng)};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double v_i[3], w_i[3], v_wall[3] = {0.0, 0.0, 0.0};
    clump::WallContact c;
    for (int k = 0; k < 3; ++k) {
      c.delta[k] = (r_i - overlap) * n[k] / nn;
      v_i[k] = 2 * u(rng);
      w_i[k] = 50 * u(rng);
    }
    c.overlap = overlap, c.r_i = r_i, c.m_i = 0.01 + 5 * pos(rng), c.v_i = v_i, c.w_i = w_i;
    const double shear_size = std::pow(10.0, -9.0 + 7.0 * pos(rng)) * (trial % 7 == 0 ? 0 : 1);
    const double shear0[3] = {shear_size * u(rng), shear_size * u(rng), shear_size * u(rng)};
    const bool update = trial % 5 != 0;

    SurfacesIntersectData sd;
    double hist[3] = {shear0[0], shear0[1], shear0[2]};
    sd.is_wall = true;
    sd.i = 0;
    sd.j = -tw;  // a primitive wall: minus its atom type
    sd.itype = ti;
    sd.jtype = tw;
    sd.radi = r_i;
    sd.deltan = overlap;
    for (int k = 0; k < 3; ++k) sd.delta[k] = c.delta[k];
    sd.r = sd.radi - sd.deltan;
    sd.rsq = sd.r * sd.r;
    sd.rinv = 1.0 / sd.r;
    sd.area_ratio = 1.0;
    for (int k = 0; k < 3; ++k) sd.en[k] = sd.delta[k] * sd.rinv;
    sd.radsum = sd.radi;
    sd.meff = sd.mi = c.m_i;
    set_motion(sd, v_i, v_wall, w_i, hist, update);
    sd.contact_flags = nullptr;
    ForceData fi, fj;  // zeroed, as compute_force's
    wall_oracle_->surfacesIntersect(sd, fi, fj);

    double shear[3] = {shear0[0], shear0[1], shear0[2]};
    clump::WallForce out;
    clump::hertz_mindlin_wall_force(c, movbed_coefficients(ti, tw), kDt, update, shear, out);
    const std::string what = "trial " + std::to_string(trial);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(0, std::memcmp(&out.F[k], &fi.delta_F[k], sizeof(double)))
          << what << " force " << out.F[k] << " against " << fi.delta_F[k];
      EXPECT_EQ(0, std::memcmp(&out.torque[k], &fi.delta_torque[k], sizeof(double)))
          << what << " torque " << out.torque[k] << " against " << fi.delta_torque[k];
      EXPECT_EQ(0, std::memcmp(&shear[k], &hist[k], sizeof(double))) << what << " shear";
    }
    at_coulomb_cap(shear, sd, kMu[ti][tw]) ? ++sliding : ++sticking;
    if (HasFailure()) break;
  }
  EXPECT_GT(sliding, 400);  // both branches of the Coulomb cap
  EXPECT_GT(sticking, 400);
}

TEST_F(ContactLaw, CoefficientsMatchLiggghtsRegistry) {
  PropertyRegistry& registry = li_->lmp().force->registry;
  double** Y = registry.getMatrixProperty("Yeff", "test")->data;
  double** G = registry.getMatrixProperty("Geff", "test")->data;
  double** beta = registry.getMatrixProperty("betaeff", "test")->data;
  for (int i = 1; i <= 2; ++i)
    for (int j = 1; j <= 2; ++j) {
      const clump::ContactCoefficients c = movbed_coefficients(i, j);
      EXPECT_NEAR(c.Y_eff, Y[i][j], 1e-15 * Y[i][j]);
      EXPECT_NEAR(c.G_eff, G[i][j], 1e-15 * G[i][j]);
      EXPECT_NEAR(c.beta, beta[i][j], 1e-15 * std::abs(beta[i][j]));
    }
}

}  // namespace
}  // namespace movbed::testing
