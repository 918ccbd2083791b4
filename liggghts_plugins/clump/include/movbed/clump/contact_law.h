// Hertz-Mindlin contact with tangential history, exactly as LIGGGHTS 3.8
// `pair gran model hertz tangential history` (normal_model_hertz.h, tangential_model_history.h,
// surface_model_default.h). Stateless kernels: one serves the fix and its tests.
//
// For spheres i, j (radii r, masses m from rmass, positions x, velocities v, spin w):
//   delta = x_i - x_j, r = |delta|, en = delta/r, overlap dn = r_i + r_j - r > 0
//   R* = r_i r_j/(r_i + r_j), m* = m_i m_j/(m_i + m_j)
//   Sn = 2 Y* sqrt(R* dn), St = 8 G* sqrt(R* dn), kn = 4/3 Y* sqrt(R* dn), kt = St
//   gn = -2 sqrt(5/6) beta sqrt(Sn m*), gt = -2 sqrt(5/6) beta sqrt(St m*)
//   vr = v_i - v_j, vn = vr.en, vt = vr - vn en
//   cr_i = r_i - dn/2, cr_j = r_j - dn/2, wr = (cr_i w_i + cr_j w_j)/r
//   vtr = vt - delta x wr
//   Fn = kn dn - gn vn (not clamped), F_i += Fn en
//   shear += vtr dt, shear -= (shear.en) en          (only when the history is updated)
//   Ft = -kt shear; if |Ft| > mu |Fn|: Ft *= mu|Fn|/|Ft|, shear = -Ft/kt  (no damping)
//                   else Ft -= gt vtr
//   F_i += Ft, F_j = -F_i, torque_i = -cr_i (en x Ft), torque_j = -cr_j (en x Ft)
// with Y* = 1/((1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j), G* = 1/(2(2-nu_i)(1+nu_i)/Y_i + ...),
// beta = ln e/sqrt(ln^2 e + pi^2). Walls (fix wall/gran) use R* = r_i, m* = m_i
// (hertz_mindlin_wall_force).
// SI units throughout (LIGGGHTS' nktv2p = 1).
#pragma once

#include <cmath>

namespace movbed::clump {

// What happens to the shear displacement of a pair that stops touching.
enum class HistoryMode {
  reset,    // cleared as soon as the pair separates (physical; the default)
  liggghts  // kept until the next neighbour rebuild, as stock LIGGGHTS does (cross-checks)
};

// Contact coefficients of one pair of atom types.
struct ContactCoefficients {
  double Y_eff = 0;  // Pa, effective Young's modulus Y*
  double G_eff = 0;  // Pa, effective shear modulus G*
  double beta = 0;   // -, damping factor from the restitution coefficient (<= 0)
  double mu = 0;     // -, Coulomb friction coefficient
};

inline double effective_youngs_modulus(double Y_i, double nu_i, double Y_j, double nu_j) {
  return 1. / ((1. - nu_i * nu_i) / Y_i + (1. - nu_j * nu_j) / Y_j);
}

inline double effective_shear_modulus(double Y_i, double nu_i, double Y_j, double nu_j) {
  return 1. / (2. * (2. - nu_i) * (1. + nu_i) / Y_i + 2. * (2. - nu_j) * (1. + nu_j) / Y_j);
}

// beta(e) = ln e / sqrt(ln^2 e + pi^2); e in (0, 1].
inline double damping_beta(double restitution) {
  const double log_e = std::log(restitution);
  constexpr double kPi = 3.14159265358979323846;
  return log_e / std::sqrt(log_e * log_e + kPi * kPi);
}

// Time-step limits of an explicit Hertz contact, as LIGGGHTS' fix check/timestep/gran defines
// them (docs/theory/clump_contacts.md, "Time step"):
// Rayleigh time of a sphere of radius r, density rho, Young's modulus Y, Poisson's ratio nu:
//   t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu));
inline double rayleigh_time(double r, double rho, double Y, double nu) {
  constexpr double kPi = 3.14159265358979323846;
  const double G = Y / (2. * (1. + nu));
  return kPi * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

// Hertz contact time of a sphere hitting its twin at speed v (m* = its mass, R* = r/2):
//   t_H = 2.87 (m*^2 / (R* Y*^2 v))^(1/5).
inline double hertz_time(double mass, double r, double Y_eff, double v) {
  return 2.87 * std::pow(mass * mass / (0.5 * r * Y_eff * Y_eff * v), 0.2);
}

// The two spheres of a contact, as plain values.
struct ContactPair {
  double delta[3];    // m, x_i - x_j
  double r_i, r_j;    // m, radii
  double m_i, m_j;    // kg, masses (LIGGGHTS: the body mass for clump members)
  const double* v_i;  // m/s
  const double* v_j;
  const double* w_i;  // 1/s, angular velocities
  const double* w_j;
};

// Geometry and relative motion of a touching pair (surface_model_default.h).
struct ContactKinematics {
  double r, rinv;     // m, 1/m: centre distance
  double en[3];       // unit normal from j to i
  double dn;          // m, overlap
  double vn;          // m/s, normal relative velocity (< 0 approaching)
  double vtr[3];      // m/s, tangential relative velocity at the contact point
  double cr_i, cr_j;  // m, lever arms from the centres to the contact point
  double m_eff;       // kg
};

// Force on i (F_j = -F_i) and torques on i and j about their own centres.
struct ContactForce {
  double F[3];
  double torque_i[3], torque_j[3];
};

// Precondition: 0 < |delta| < r_i + r_j.
inline ContactKinematics contact_kinematics(const ContactPair& p) {
  ContactKinematics k;
  const double* d = p.delta;
  k.r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  k.rinv = 1.0 / k.r;
  for (int a = 0; a < 3; ++a) k.en[a] = d[a] * k.rinv;
  k.m_eff = p.m_i * p.m_j / (p.m_i + p.m_j);
  const double vr[3] = {p.v_i[0] - p.v_j[0], p.v_i[1] - p.v_j[1], p.v_i[2] - p.v_j[2]};
  k.vn = vr[0] * k.en[0] + vr[1] * k.en[1] + vr[2] * k.en[2];
  const double vt[3] = {vr[0] - k.vn * k.en[0], vr[1] - k.vn * k.en[1], vr[2] - k.vn * k.en[2]};
  k.dn = (p.r_i + p.r_j) - k.r;
  k.cr_i = p.r_i - 0.5 * k.dn;
  k.cr_j = p.r_j - 0.5 * k.dn;
  double wr[3];
  for (int a = 0; a < 3; ++a) wr[a] = (k.cr_i * p.w_i[a] + k.cr_j * p.w_j[a]) * k.rinv;
  k.vtr[0] = vt[0] - (d[2] * wr[1] - d[1] * wr[2]);
  k.vtr[1] = vt[1] - (d[0] * wr[2] - d[2] * wr[0]);
  k.vtr[2] = vt[2] - (d[1] * wr[0] - d[0] * wr[1]);
  return k;
}

// Hertz stiffnesses and damping: returns Fn (N, along en, not clamped); sets kt (N/m) and
// gamma_t (kg/s) for the tangential part.
inline double hertz_normal_force(const ContactKinematics& k, double r_eff,
                                 const ContactCoefficients& c, double& kt, double& gamma_t) {
  constexpr double kSqrtFiveSixths = 0.91287092917527685576161630466800355658790782499663875;
  const double sqrtval = std::sqrt(r_eff * k.dn);
  const double Sn = 2. * c.Y_eff * sqrtval, St = 8. * c.G_eff * sqrtval;
  const double kn = 4. / 3. * c.Y_eff * sqrtval;
  kt = St;
  const double gamma_n = -2. * kSqrtFiveSixths * c.beta * std::sqrt(Sn * k.m_eff);
  gamma_t = -2. * kSqrtFiveSixths * c.beta * std::sqrt(St * k.m_eff);
  return -gamma_n * k.vn + kn * k.dn;
}

// Mindlin tangential force with Coulomb cap and history (tangential_model_history.h).
inline void mindlin_tangential_force(const ContactKinematics& k, double Fn, double kt,
                                     double gamma_t, double mu, double dt, bool update_history,
                                     double shear[3], double Ft[3]) {
  if (update_history) {
    for (int a = 0; a < 3; ++a) shear[a] += k.vtr[a] * dt;
    const double rsht = shear[0] * k.en[0] + shear[1] * k.en[1] + shear[2] * k.en[2];
    for (int a = 0; a < 3; ++a) shear[a] -= rsht * k.en[a];
  }
  const double shrmag = std::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
  for (int a = 0; a < 3; ++a) Ft[a] = -(kt * shear[a]);
  const double Ft_shear = kt * shrmag, Ft_friction = mu * std::fabs(Fn);
  if (Ft_shear > Ft_friction) {
    if (shrmag == 0.0) {
      Ft[0] = Ft[1] = Ft[2] = 0.0;
      return;
    }
    const double ratio = Ft_friction / Ft_shear;  // sliding: no damping
    for (int a = 0; a < 3; ++a) Ft[a] *= ratio;
    if (update_history)
      for (int a = 0; a < 3; ++a) shear[a] = -Ft[a] / kt;
  } else {
    for (int a = 0; a < 3; ++a) Ft[a] -= gamma_t * k.vtr[a];
  }
}

// Hertz-Mindlin force of a touching pair (precondition: 0 < |delta| < r_i + r_j).
// `shear` (m) is the pair's tangential displacement in the orientation (i, j); it is advanced
// and projected only when update_history is true (false during LIGGGHTS' setup, as in stock).
inline void hertz_mindlin_force(const ContactPair& p, const ContactCoefficients& c, double dt,
                                bool update_history, double shear[3], ContactForce& out) {
  const ContactKinematics k = contact_kinematics(p);
  double kt = 0, gamma_t = 0, Ft[3];
  const double Fn = hertz_normal_force(k, p.r_i * p.r_j / (p.r_i + p.r_j), c, kt, gamma_t);
  mindlin_tangential_force(k, Fn, kt, gamma_t, c.mu, dt, update_history, shear, Ft);
  const double tor[3] = {k.en[1] * Ft[2] - k.en[2] * Ft[1], k.en[2] * Ft[0] - k.en[0] * Ft[2],
                         k.en[0] * Ft[1] - k.en[1] * Ft[0]};
  for (int a = 0; a < 3; ++a) {
    out.F[a] = Fn * k.en[a] + Ft[a];
    out.torque_i[a] = -k.cr_i * tor[a];
    out.torque_j[a] = -k.cr_j * tor[a];
  }
}

// A sphere touching a wall of fix wall/gran that neither moves nor turns (a primitive: plane or
// cylinder), as FixWallGran's primitive loop sets it up for Granular::compute_force
// (fix_wall_gran_base.h) and surface_model_default.h's wall branch computes it: R* = r_i,
// m* = m_i (the sphere's rmass), the wall's velocity zero.
struct WallContact {
  double delta[3];    // m, from the wall to the sphere's centre: |delta| = r_i - overlap
  double overlap;     // m, >= 0: r_i less the centre's distance from the wall
  double r_i, m_i;    // m, kg
  const double* v_i;  // m/s
  const double* w_i;  // 1/s
};

// What a wall contact adds to its sphere's force and torque (LIGGGHTS' i_forces).
struct WallForce {
  double F[3];
  double torque[3];
};

// As contact_kinematics, for a wall: the distance is r_i - overlap (no square root), the
// overlap used by the force is r_i less that distance, and the lever arm r_i - overlap / 2
// takes the overlap given (LIGGGHTS computes them so; the two overlaps may differ in the last
// bit).
inline ContactKinematics wall_contact_kinematics(const WallContact& w) {
  ContactKinematics k;
  k.r = w.r_i - w.overlap;
  k.rinv = 1.0 / k.r;
  for (int a = 0; a < 3; ++a) k.en[a] = w.delta[a] * k.rinv;
  k.m_eff = w.m_i;
  const double* vr = w.v_i;  // v_i - 0: the wall does not move
  k.vn = vr[0] * k.en[0] + vr[1] * k.en[1] + vr[2] * k.en[2];
  const double vt[3] = {vr[0] - k.vn * k.en[0], vr[1] - k.vn * k.en[1], vr[2] - k.vn * k.en[2]};
  k.dn = w.r_i - k.r;
  k.cr_i = w.r_i - 0.5 * w.overlap;
  k.cr_j = 0.0;
  double wr[3];
  for (int a = 0; a < 3; ++a) wr[a] = k.cr_i * w.w_i[a] * k.rinv;
  const double* d = w.delta;
  k.vtr[0] = vt[0] - (d[2] * wr[1] - d[1] * wr[2]);
  k.vtr[1] = vt[1] - (d[0] * wr[2] - d[2] * wr[0]);
  k.vtr[2] = vt[2] - (d[1] * wr[0] - d[0] * wr[1]);
  return k;
}

// Hertz-Mindlin force of a sphere on a wall (fix wall/gran model hertz tangential history, its
// default settings), the same operations as LIGGGHTS' in the same order: the force and torque
// are summed into zeroed ForceData there, hence the 0.0 + (which turns a -0.0 into +0.0).
// `shear` is the sphere's wall history for this wall, advanced when update_history is true.
inline void hertz_mindlin_wall_force(const WallContact& w, const ContactCoefficients& c, double dt,
                                     bool update_history, double shear[3], WallForce& out) {
  const ContactKinematics k = wall_contact_kinematics(w);
  double kt = 0, gamma_t = 0, Ft[3];
  const double Fn = hertz_normal_force(k, w.r_i, c, kt, gamma_t);
  mindlin_tangential_force(k, Fn, kt, gamma_t, c.mu, dt, update_history, shear, Ft);
  const double tor[3] = {k.en[1] * Ft[2] - k.en[2] * Ft[1], k.en[2] * Ft[0] - k.en[0] * Ft[2],
                         k.en[0] * Ft[1] - k.en[1] * Ft[0]};
  for (int a = 0; a < 3; ++a) {
    out.F[a] = (0.0 + Fn * k.en[a]) + Ft[a];
    out.torque[a] = 0.0 + -k.cr_i * tor[a];
  }
}

// Many touching pairs in structure-of-arrays form (lane l of each array is one pair), for the
// vectorised kernel hertz_mindlin_batch: the same operations as hertz_mindlin_force in the same
// order, lane by lane, so each lane's result is hertz_mindlin_force's to the last bit (test
// clump.contact_law). The caller fills lanes [0, n) and the inputs; vr = v_i - v_j.
struct ContactBatch {
  static constexpr int kSize = 64;
  int n = 0;
  double delta[3][kSize], r_i[kSize], r_j[kSize], m_i[kSize], m_j[kSize];  // in
  double vr[3][kSize], w_i[3][kSize], w_j[3][kSize];                       // in
  double Y_eff[kSize], G_eff[kSize], beta[kSize], mu[kSize];               // in
  double shear[3][kSize];                                                  // in and out
  double F[3][kSize], torque_i[3][kSize], torque_j[3][kSize];              // out
  double overlap[kSize];  // out: overlap / smaller radius
};

// hertz_mindlin_force for lanes [0, b.n) of the batch (compiled for the CPU's widest vectors).
void hertz_mindlin_batch(ContactBatch& b, double dt, bool update_history);

}  // namespace movbed::clump
