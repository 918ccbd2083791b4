// Rigid-clump integration (see rigid_body.h). Every expression keeps stock LIGGGHTS' operand
// order and grouping (C++ evaluates a + b + c as (a + b) + c), and the library is built with
// -ffp-contract=off, so no multiply-add is fused: the results are stock's to the last bit.
#include "movbed/clump/rigid_body.h"

#include <cmath>

namespace movbed::clump {
namespace {

// MathExtra::qnormalize: q *= 1/|q|.
inline void normalise(double* q) {
  const double norm = 1.0 / std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  q[0] *= norm;
  q[1] *= norm;
  q[2] *= norm;
  q[3] *= norm;
}

// MathExtra::vecquat: c = a * b, a a vector (pure quaternion), b a quaternion.
inline void vector_times_quat(const double* a, const double* b, double* c) {
  c[0] = -a[0] * b[1] - a[1] * b[2] - a[2] * b[3];
  c[1] = b[0] * a[0] + a[1] * b[3] - a[2] * b[2];
  c[2] = b[0] * a[1] + a[2] * b[1] - a[0] * b[3];
  c[3] = b[0] * a[2] + a[0] * b[2] - a[1] * b[1];
}

// MathExtra::angmom_to_omega: omega from the space-frame angular momentum and the axes.
inline void omega_from_axes(const double* m, const double* ex, const double* ey, const double* ez,
                            const double* inertia, double* w) {
  double wb[3];
  wb[0] = inertia[0] == 0.0 ? 0.0 : (m[0] * ex[0] + m[1] * ex[1] + m[2] * ex[2]) / inertia[0];
  wb[1] = inertia[1] == 0.0 ? 0.0 : (m[0] * ey[0] + m[1] * ey[1] + m[2] * ey[2]) / inertia[1];
  wb[2] = inertia[2] == 0.0 ? 0.0 : (m[0] * ez[0] + m[1] * ez[1] + m[2] * ez[2]) / inertia[2];
  w[0] = wb[0] * ex[0] + wb[1] * ey[0] + wb[2] * ez[0];
  w[1] = wb[0] * ex[1] + wb[1] * ey[1] + wb[2] * ez[1];
  w[2] = wb[0] * ex[2] + wb[1] * ey[2] + wb[2] * ez[2];
}

// MathExtra::mq_to_omega: omega from the angular momentum and a quaternion (quat_to_mat,
// transpose_matvec, divide by the principal moments, matvec).
inline void omega_from_quat(const double* m, const double* q, const double* inertia, double* w) {
  const double w2 = q[0] * q[0], i2 = q[1] * q[1], j2 = q[2] * q[2], k2 = q[3] * q[3];
  const double twoij = 2.0 * q[1] * q[2], twoik = 2.0 * q[1] * q[3], twojk = 2.0 * q[2] * q[3];
  const double twoiw = 2.0 * q[1] * q[0], twojw = 2.0 * q[2] * q[0], twokw = 2.0 * q[3] * q[0];
  const double r[3][3] = {{w2 + i2 - j2 - k2, twoij - twokw, twojw + twoik},
                          {twoij + twokw, w2 - i2 + j2 - k2, twojk - twoiw},
                          {twoik - twojw, twojk + twoiw, w2 - i2 - j2 + k2}};
  double wb[3];
  for (int c = 0; c < 3; ++c) wb[c] = r[0][c] * m[0] + r[1][c] * m[1] + r[2][c] * m[2];
  for (int c = 0; c < 3; ++c) wb[c] = inertia[c] == 0.0 ? 0.0 : wb[c] / inertia[c];
  for (int c = 0; c < 3; ++c) w[c] = r[c][0] * wb[0] + r[c][1] * wb[1] + r[c][2] * wb[2];
}

// MathExtra::richardson: the quaternion a full step dtq*2 ahead from dq/dt = w q / 2, as a full
// step corrected by two half steps; w comes back as omega at the half step.
inline void richardson(double* q, const double* m, double* w, const double* inertia, double dtq) {
  double wq[4], full[4], half[4];
  vector_times_quat(w, q, wq);
  for (int k = 0; k < 4; ++k) full[k] = q[k] + dtq * wq[k];
  normalise(full);
  for (int k = 0; k < 4; ++k) half[k] = q[k] + 0.5 * dtq * wq[k];
  normalise(half);
  omega_from_quat(m, half, inertia, w);
  vector_times_quat(w, half, wq);
  for (int k = 0; k < 4; ++k) half[k] += 0.5 * dtq * wq[k];
  normalise(half);
  for (int k = 0; k < 4; ++k) q[k] = 2.0 * half[k] - full[k];
  normalise(q);
}

// MathExtra::q_to_exyz: the space-frame principal axes of q.
inline void axes_from_quat(const double* q, double* ex, double* ey, double* ez) {
  ex[0] = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
  ex[1] = 2.0 * (q[1] * q[2] + q[0] * q[3]);
  ex[2] = 2.0 * (q[1] * q[3] - q[0] * q[2]);
  ey[0] = 2.0 * (q[1] * q[2] - q[0] * q[3]);
  ey[1] = q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3];
  ey[2] = 2.0 * (q[2] * q[3] + q[0] * q[1]);
  ez[0] = 2.0 * (q[1] * q[3] + q[0] * q[2]);
  ez[1] = 2.0 * (q[2] * q[3] - q[0] * q[1]);
  ez[2] = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
}

// The half-step kicks of v and of the angular momentum on the components not held fixed
// (stock: dtfm = dtf / (m (1 + CAdd rho_f / rho)), dtt = dtf / (1 + CAdd rho_f / rho)).
// With `move`, x goes a full step between the two (initial_integrate).
inline void kick(BodySet& s, int b, const StepConstants& c, bool move) {
  const double added = 1.0 + c.added_mass / s.density[b];
  const double dtfm = c.dtf / (s.mass[b] * added);
  for (int k = 0; k < 3; ++k)
    if (s.free_force[b] >> k & 1) s.v[k][b] += dtfm * s.f[k][b];
  if (move)
    for (int k = 0; k < 3; ++k) s.x[k][b] += c.dtv * s.v[k][b];
  const double dtt = c.dtf / added;
  for (int k = 0; k < 3; ++k)
    if (s.free_torque[b] >> k & 1) s.angmom[k][b] += dtt * s.torque[k][b];
}

}  // namespace

void BodySet::resize(int count) {
  n = count;
  const auto size = static_cast<std::size_t>(count);
  if (mass.size() >= size) return;
  for (auto* group : {&x, &v, &f, &torque, &angmom, &omega, &inertia, &ex, &ey, &ez, &v_stream})
    for (auto& a : *group) a.resize(size);
  for (auto& a : quat) a.resize(size);
  mass.resize(size);
  density.resize(size);
  free_force.resize(size);
  free_torque.resize(size);
  start_step.resize(size);
}

void first_half_step(BodySet& s, const StepConstants& c, int threads) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int b = 0; b < s.n; ++b) {
    if (c.stream && c.step < s.start_step[b]) {  // streaming in: the insertion's velocity
      for (int k = 0; k < 3; ++k) {
        s.v[k][b] = s.v_stream[k][b];
        s.x[k][b] += c.dtv * s.v[k][b];
      }
      continue;
    }
    kick(s, b, c, true);
    double m[3], w[3], inertia[3], ex[3], ey[3], ez[3], q[4];
    for (int k = 0; k < 3; ++k) {
      m[k] = s.angmom[k][b], inertia[k] = s.inertia[k][b];
      ex[k] = s.ex[k][b], ey[k] = s.ey[k][b], ez[k] = s.ez[k][b];
    }
    for (int k = 0; k < 4; ++k) q[k] = s.quat[k][b];
    omega_from_axes(m, ex, ey, ez, inertia, w);
    richardson(q, m, w, inertia, c.dtq);
    axes_from_quat(q, ex, ey, ez);
    for (int k = 0; k < 3; ++k) {
      s.omega[k][b] = w[k];
      s.ex[k][b] = ex[k], s.ey[k][b] = ey[k], s.ez[k][b] = ez[k];
    }
    for (int k = 0; k < 4; ++k) s.quat[k][b] = q[k];
  }
}

void second_half_step(BodySet& s, const StepConstants& c, int threads) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int b = 0; b < s.n; ++b) {
    if (c.stream && c.step < s.start_step[b]) continue;
    kick(s, b, c, false);
    double m[3], w[3], inertia[3], ex[3], ey[3], ez[3];
    for (int k = 0; k < 3; ++k) {
      m[k] = s.angmom[k][b], inertia[k] = s.inertia[k][b];
      ex[k] = s.ex[k][b], ey[k] = s.ey[k][b], ez[k] = s.ez[k][b];
    }
    omega_from_axes(m, ex, ey, ez, inertia, w);
    for (int k = 0; k < 3; ++k) s.omega[k][b] = w[k];
  }
}

void place_spheres(const BodySet& s, const Members& members, bool positions, double* x, double* v,
                   double* omega, int threads) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int b = 0; b < s.n; ++b) {
    const double ex[3] = {s.ex[0][b], s.ex[1][b], s.ex[2][b]};
    const double ey[3] = {s.ey[0][b], s.ey[1][b], s.ey[2][b]};
    const double ez[3] = {s.ez[0][b], s.ez[1][b], s.ez[2][b]};
    const double w[3] = {s.omega[0][b], s.omega[1][b], s.omega[2][b]};
    for (int q = members.start[b]; q < members.start[b + 1]; ++q) {
      const int i = members.atom[q];
      const double* d = members.displace + 3 * i;
      double p[3];
      for (int k = 0; k < 3; ++k) p[k] = ex[k] * d[0] + ey[k] * d[1] + ez[k] * d[2];
      double* vi = v + 3 * i;
      vi[0] = w[1] * p[2] - w[2] * p[1] + s.v[0][b];
      vi[1] = w[2] * p[0] - w[0] * p[2] + s.v[1][b];
      vi[2] = w[0] * p[1] - w[1] * p[0] + s.v[2][b];
      if (positions) {
        const int* image = members.image + 3 * i;
        for (int k = 0; k < 3; ++k)
          x[3 * i + k] = p[k] + (s.x[k][b] - image[k] * members.period[k]);
      }
      for (int k = 0; k < 3; ++k) omega[3 * i + k] = w[k];
    }
  }
}

}  // namespace movbed::clump
