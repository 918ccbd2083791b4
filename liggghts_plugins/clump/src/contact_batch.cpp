// The Hertz-Mindlin kernel over a batch of pairs (see contact_law.h). It is hertz_mindlin_force
// written once more with every branch as a select, so that the compiler vectorises the lane loop:
// both sides of a branch are computed and one is kept, which changes no kept value (IEEE
// +, -, *, / and sqrt give the same bits in a vector lane as in a scalar register, and the
// library is built without fused multiply-add). Keep the two in step: test clump.contact_law
// compares them lane by lane, bit for bit.
#include <cmath>

#include "movbed/clump/contact_law.h"

namespace movbed::clump {
namespace {

template <bool update_history>
inline __attribute__((always_inline)) void batch_lanes(ContactBatch& b, double dt) {
  constexpr double kSqrtFiveSixths = 0.91287092917527685576161630466800355658790782499663875;
  const int n = b.n;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    // contact_kinematics
    const double d0 = b.delta[0][l], d1 = b.delta[1][l], d2 = b.delta[2][l];
    const double r_i = b.r_i[l], r_j = b.r_j[l];
    const double r = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    const double rinv = 1.0 / r;
    const double en0 = d0 * rinv, en1 = d1 * rinv, en2 = d2 * rinv;
    const double m_eff = b.m_i[l] * b.m_j[l] / (b.m_i[l] + b.m_j[l]);
    const double vr0 = b.vr[0][l], vr1 = b.vr[1][l], vr2 = b.vr[2][l];
    const double vn = vr0 * en0 + vr1 * en1 + vr2 * en2;
    const double vt0 = vr0 - vn * en0, vt1 = vr1 - vn * en1, vt2 = vr2 - vn * en2;
    const double dn = (r_i + r_j) - r;
    const double cr_i = r_i - 0.5 * dn, cr_j = r_j - 0.5 * dn;
    const double wr0 = (cr_i * b.w_i[0][l] + cr_j * b.w_j[0][l]) * rinv;
    const double wr1 = (cr_i * b.w_i[1][l] + cr_j * b.w_j[1][l]) * rinv;
    const double wr2 = (cr_i * b.w_i[2][l] + cr_j * b.w_j[2][l]) * rinv;
    const double vtr0 = vt0 - (d2 * wr1 - d1 * wr2);
    const double vtr1 = vt1 - (d0 * wr2 - d2 * wr0);
    const double vtr2 = vt2 - (d1 * wr0 - d0 * wr1);
    // hertz_normal_force
    const double Y = b.Y_eff[l], beta = b.beta[l];
    const double sqrtval = std::sqrt(r_i * r_j / (r_i + r_j) * dn);
    const double Sn = 2. * Y * sqrtval, St = 8. * b.G_eff[l] * sqrtval;
    const double kn = 4. / 3. * Y * sqrtval;
    const double kt = St;
    const double gamma_n = -2. * kSqrtFiveSixths * beta * std::sqrt(Sn * m_eff);
    const double gamma_t = -2. * kSqrtFiveSixths * beta * std::sqrt(St * m_eff);
    const double Fn = -gamma_n * vn + kn * dn;
    // mindlin_tangential_force
    double s0 = b.shear[0][l], s1 = b.shear[1][l], s2 = b.shear[2][l];
    {
      const double a0 = s0 + vtr0 * dt, a1 = s1 + vtr1 * dt, a2 = s2 + vtr2 * dt;
      const double rsht = a0 * en0 + a1 * en1 + a2 * en2;
      if (update_history) {
        s0 = a0 - rsht * en0;
        s1 = a1 - rsht * en1;
        s2 = a2 - rsht * en2;
      }
    }
    const double shrmag = std::sqrt(s0 * s0 + s1 * s1 + s2 * s2);
    const double e0 = -(kt * s0), e1 = -(kt * s1), e2 = -(kt * s2);  // elastic
    const double Ft_shear = kt * shrmag, Ft_friction = b.mu[l] * std::fabs(Fn);
    const bool slide = Ft_shear > Ft_friction;
    const bool zero = slide && shrmag == 0.0;  // no shear, no force (and shear kept)
    const double ratio = Ft_friction / Ft_shear;
    const double c0 = e0 * ratio, c1 = e1 * ratio, c2 = e2 * ratio;  // capped: no damping
    double Ft0 = slide ? c0 : e0 - gamma_t * vtr0;
    double Ft1 = slide ? c1 : e1 - gamma_t * vtr1;
    double Ft2 = slide ? c2 : e2 - gamma_t * vtr2;
    Ft0 = zero ? 0.0 : Ft0;
    Ft1 = zero ? 0.0 : Ft1;
    Ft2 = zero ? 0.0 : Ft2;
    const bool reset = update_history && slide && !zero;
    b.shear[0][l] = reset ? -c0 / kt : s0;
    b.shear[1][l] = reset ? -c1 / kt : s1;
    b.shear[2][l] = reset ? -c2 / kt : s2;
    // hertz_mindlin_force
    const double t0 = en1 * Ft2 - en2 * Ft1, t1 = en2 * Ft0 - en0 * Ft2, t2 = en0 * Ft1 - en1 * Ft0;
    b.F[0][l] = Fn * en0 + Ft0;
    b.F[1][l] = Fn * en1 + Ft1;
    b.F[2][l] = Fn * en2 + Ft2;
    b.torque_i[0][l] = -cr_i * t0;
    b.torque_i[1][l] = -cr_i * t1;
    b.torque_i[2][l] = -cr_i * t2;
    b.torque_j[0][l] = -cr_j * t0;
    b.torque_j[1][l] = -cr_j * t1;
    b.torque_j[2][l] = -cr_j * t2;
    b.overlap[l] = dn / (r_i < r_j ? r_i : r_j);
  }
}

}  // namespace

// NOTE: one clone per vector width; the loader picks the widest the CPU has (GCC ifunc).
__attribute__((target_clones("avx512f", "avx2", "default"))) void hertz_mindlin_batch(
    ContactBatch& b, double dt, bool update_history) {
  if (update_history)
    batch_lanes<true>(b, dt);
  else
    batch_lanes<false>(b, dt);
}

}  // namespace movbed::clump
