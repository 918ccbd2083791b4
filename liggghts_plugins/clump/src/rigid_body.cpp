// Rigid-clump integration (see rigid_body.h). Every expression keeps stock LIGGGHTS' operand
// order and grouping (C++ evaluates a + b + c as (a + b) + c), and the library is built with
// -ffp-contract=off, so no multiply-add is fused: the results are stock's to the last bit.
#include "movbed/clump/rigid_body.h"

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace movbed::clump {
namespace {

// The helpers below are always inlined into the vectorised body loops.
#define MOVBED_LANE inline __attribute__((always_inline))

// MathExtra::qnormalize: q *= 1/|q|.
MOVBED_LANE void normalise(double* q) {
  const double norm = 1.0 / std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  q[0] *= norm;
  q[1] *= norm;
  q[2] *= norm;
  q[3] *= norm;
}

// MathExtra::vecquat: c = a * b, a a vector (pure quaternion), b a quaternion.
MOVBED_LANE void vector_times_quat(const double* a, const double* b, double* c) {
  c[0] = -a[0] * b[1] - a[1] * b[2] - a[2] * b[3];
  c[1] = b[0] * a[0] + a[1] * b[3] - a[2] * b[2];
  c[2] = b[0] * a[1] + a[2] * b[1] - a[0] * b[3];
  c[3] = b[0] * a[2] + a[0] * b[2] - a[1] * b[1];
}

// MathExtra::angmom_to_omega: omega from the space-frame angular momentum and the axes.
MOVBED_LANE void omega_from_axes(const double* m, const double* ex, const double* ey,
                                 const double* ez, const double* inertia, double* w) {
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
MOVBED_LANE void omega_from_quat(const double* m, const double* q, const double* inertia,
                                 double* w) {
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
MOVBED_LANE void richardson(double* q, const double* m, double* w, const double* inertia,
                            double dtq) {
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
MOVBED_LANE void axes_from_quat(const double* q, double* ex, double* ey, double* ez) {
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

// Raw pointers to a BodySet's arrays, taken once per call: loop-invariant, so that the body
// loops below vectorise.
struct Lanes {
  double *x[3], *v[3], *angmom[3], *omega[3], *ex[3], *ey[3], *ez[3], *quat[4];
  const double *f[3], *torque[3], *inertia[3], *v_stream[3], *mass, *density;
  const unsigned char *free_force, *free_torque;
  const int* start_step;
  explicit Lanes(BodySet& s)
      : mass(s.mass.data()),
        density(s.density.data()),
        free_force(s.free_force.data()),
        free_torque(s.free_torque.data()),
        start_step(s.start_step.data()) {
    for (int k = 0; k < 3; ++k) {
      x[k] = s.x[k].data(), v[k] = s.v[k].data(), angmom[k] = s.angmom[k].data();
      omega[k] = s.omega[k].data(), ex[k] = s.ex[k].data(), ey[k] = s.ey[k].data();
      ez[k] = s.ez[k].data(), f[k] = s.f[k].data(), torque[k] = s.torque[k].data();
      inertia[k] = s.inertia[k].data(), v_stream[k] = s.v_stream[k].data();
    }
    for (int k = 0; k < 4; ++k) quat[k] = s.quat[k].data();
  }
};

// One body's half-step kicks of v and of the angular momentum on the components not held fixed
// (stock: dtfm = dtf / (m (1 + CAdd rho_f / rho)), dtt = dtf / (1 + CAdd rho_f / rho)), into
// v_new and m_new; a fixed component keeps its value. Every branch is a select (vectorisable).
MOVBED_LANE void kick(const Lanes& s, int b, const StepConstants& c, double* v_new, double* m_new) {
  const double added = 1.0 + c.added_mass / s.density[b];
  const double dtfm = c.dtf / (s.mass[b] * added);
  const double dtt = c.dtf / added;
  for (int k = 0; k < 3; ++k) {
    const double vk = s.v[k][b], mk = s.angmom[k][b];
    const double kicked_v = vk + dtfm * s.f[k][b], kicked_m = mk + dtt * s.torque[k][b];
    v_new[k] = (s.free_force[b] >> k & 1) ? kicked_v : vk;
    m_new[k] = (s.free_torque[b] >> k & 1) ? kicked_m : mk;
  }
}

// The body loops of first_half_step and second_half_step over bodies [begin, end): one clone
// per vector width, the loader picks the widest the CPU has (GCC ifunc). A body still
// streaming in (before its start_step under fix insert/stream) moves at its insertion velocity
// and keeps its rotation; both paths are computed and one is kept.
__attribute__((target_clones("avx512f", "avx2", "default"))) void first_half_range(
    const Lanes s, const StepConstants c, int begin, int end) {  // copies: loop-invariant
#pragma GCC ivdep  // (omp simd would keep the small per-body arrays in memory)
  for (int b = begin; b < end; ++b) {
    const bool streaming = c.stream & (c.step < s.start_step[b]);  // & : no branch
    double v[3], m[3], w[3], inertia[3], ex[3], ey[3], ez[3], q[4];
    double m0[3], w0[3], ex0[3], ey0[3], ez0[3], q0[4];  // kept by a streaming body
    kick(s, b, c, v, m);
    for (int k = 0; k < 3; ++k) {  // every load unconditional, so that no select is a branch
      const double v_stream = s.v_stream[k][b];
      v[k] = streaming ? v_stream : v[k];
      s.v[k][b] = v[k];
      s.x[k][b] += c.dtv * v[k];
      inertia[k] = s.inertia[k][b];
      m0[k] = s.angmom[k][b], w0[k] = s.omega[k][b];
      ex0[k] = ex[k] = s.ex[k][b], ey0[k] = ey[k] = s.ey[k][b], ez0[k] = ez[k] = s.ez[k][b];
    }
    for (int k = 0; k < 4; ++k) q0[k] = q[k] = s.quat[k][b];
    omega_from_axes(m, ex, ey, ez, inertia, w);
    richardson(q, m, w, inertia, c.dtq);
    axes_from_quat(q, ex, ey, ez);
    for (int k = 0; k < 3; ++k) {
      s.angmom[k][b] = streaming ? m0[k] : m[k];
      s.omega[k][b] = streaming ? w0[k] : w[k];
      s.ex[k][b] = streaming ? ex0[k] : ex[k];
      s.ey[k][b] = streaming ? ey0[k] : ey[k];
      s.ez[k][b] = streaming ? ez0[k] : ez[k];
    }
    for (int k = 0; k < 4; ++k) s.quat[k][b] = streaming ? q0[k] : q[k];
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void second_half_range(
    const Lanes s, const StepConstants c, int begin, int end) {  // copies: loop-invariant
#pragma GCC ivdep  // (omp simd would keep the small per-body arrays in memory)
  for (int b = begin; b < end; ++b) {
    const bool streaming = c.stream & (c.step < s.start_step[b]);  // & : no branch
    double v[3], m[3], w[3], inertia[3], ex[3], ey[3], ez[3];
    double v0[3], m0[3], w0[3];  // kept by a streaming body
    kick(s, b, c, v, m);
    for (int k = 0; k < 3; ++k) {
      inertia[k] = s.inertia[k][b];
      ex[k] = s.ex[k][b], ey[k] = s.ey[k][b], ez[k] = s.ez[k][b];
      v0[k] = s.v[k][b], m0[k] = s.angmom[k][b], w0[k] = s.omega[k][b];
    }
    omega_from_axes(m, ex, ey, ez, inertia, w);
    for (int k = 0; k < 3; ++k) {
      s.v[k][b] = streaming ? v0[k] : v[k];
      s.angmom[k][b] = streaming ? m0[k] : m[k];
      s.omega[k][b] = streaming ? w0[k] : w[k];
    }
  }
}

// Bodies [0, n) split into one contiguous range per thread (as schedule(static)).
template <class Range>
void over_threads(int n, int threads, const Range& range) {
#pragma omp parallel num_threads(threads)
  {
    int parts = 1, me = 0;
#ifdef _OPENMP
    parts = omp_get_num_threads(), me = omp_get_thread_num();
#endif
    const long begin = static_cast<long>(n) * me / parts,
               end = static_cast<long>(n) * (me + 1) / parts;
    range(static_cast<int>(begin), static_cast<int>(end));
  }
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
  const Lanes lanes(s);
  over_threads(s.n, threads, [&](int begin, int end) { first_half_range(lanes, c, begin, end); });
}

void second_half_step(BodySet& s, const StepConstants& c, int threads) {
  const Lanes lanes(s);
  over_threads(s.n, threads, [&](int begin, int end) { second_half_range(lanes, c, begin, end); });
}

void place_spheres(const BodySet& s, const Members& members, bool positions, double* x, double* v,
                   double* omega, int threads) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int b = 0; b < s.n; ++b) {
    const double ex[3] = {s.ex[0][b], s.ex[1][b], s.ex[2][b]};
    const double ey[3] = {s.ey[0][b], s.ey[1][b], s.ey[2][b]};
    const double ez[3] = {s.ez[0][b], s.ez[1][b], s.ez[2][b]};
    const double w[3] = {s.omega[0][b], s.omega[1][b], s.omega[2][b]};
    const double vb[3] = {s.v[0][b], s.v[1][b], s.v[2][b]};
    const double xb[3] = {s.x[0][b], s.x[1][b], s.x[2][b]};
    const double period[3] = {members.period[0], members.period[1], members.period[2]};
    for (int q = members.start[b]; q < members.start[b + 1]; ++q) {
      const int i = members.atom[q];
      const double* d = members.displace + 3 * i;
      double p[3];
      for (int k = 0; k < 3; ++k) p[k] = ex[k] * d[0] + ey[k] * d[1] + ez[k] * d[2];
      double* vi = v + 3 * i;
      vi[0] = w[1] * p[2] - w[2] * p[1] + vb[0];
      vi[1] = w[2] * p[0] - w[0] * p[2] + vb[1];
      vi[2] = w[0] * p[1] - w[1] * p[0] + vb[2];
      if (positions) {
        const int* image = members.image + 3 * i;
        for (int k = 0; k < 3; ++k) x[3 * i + k] = p[k] + (xb[k] - image[k] * period[k]);
      }
      for (int k = 0; k < 3; ++k) omega[3 * i + k] = w[k];
    }
  }
}

}  // namespace movbed::clump
