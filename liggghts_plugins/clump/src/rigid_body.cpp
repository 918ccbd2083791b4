// Rigid-clump integration (see rigid_body.h). Every expression keeps stock LIGGGHTS' operand
// order and grouping (C++ evaluates a + b + c as (a + b) + c), and the library is built with
// -ffp-contract=off, so no multiply-add is fused: the results are stock's to the last bit.
#include "movbed/clump/rigid_body.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "movbed/clump/thread_range.h"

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

// MathExtra::richardson, in two parts: the quaternion a full step dtq*2 ahead from
// dq/dt = w q / 2, as a full step corrected by two half steps; w comes back as omega at the half
// step. First the full step and the first half step from q and w (wq: scratch)...
MOVBED_LANE void full_and_half_steps(const double* q, const double* w, double dtq, double* wq,
                                     double* full, double* half) {
  vector_times_quat(w, q, wq);
  for (int k = 0; k < 4; ++k) full[k] = q[k] + dtq * wq[k];
  normalise(full);
  for (int k = 0; k < 4; ++k) half[k] = q[k] + 0.5 * dtq * wq[k];
  normalise(half);
}

// ... then omega at the half step (w), the second half step and the corrected quaternion q.
MOVBED_LANE void correct_step(const double* m, const double* inertia, double dtq,
                              const double* full, double* half, double* w, double* q) {
  double wq[4];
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

// One body's half-step kicks of v and of the angular momentum on the components not held fixed
// (stock: dtfm = dtf / (m (1 + CAdd rho_f / rho)), dtt = dtf / (1 + CAdd rho_f / rho)), into
// v_new and m_new; a fixed component keeps its value. `free` is the body's flags as bits (see
// prepare_block). Every branch is a select (vectorisable).
MOVBED_LANE void kick(const BodySet& s, int b, unsigned free, const StepConstants& c, double* v_new,
                      double* m_new) {
  const double added = 1.0 + c.added_mass / s.density[b];
  const double dtfm = c.dtf / (s.mass[b] * added);
  const double dtt = c.dtf / added;
  for (int k = 0; k < 3; ++k) {
    const double vk = s.v[3 * b + k], mk = s.angmom[3 * b + k];
    const double kicked_v = vk + dtfm * s.f[3 * b + k], kicked_m = mk + dtt * s.torque[3 * b + k];
    v_new[k] = (free >> k & 1) ? kicked_v : vk;
    m_new[k] = (free >> (3 + k) & 1) ? kicked_m : mk;
  }
}

// Bodies per block of the body loops. Per block, first the flags of each body are packed into
// one byte (the vector loops cannot load three bools per body) and the state of the bodies still
// streaming in (before their start_step under fix insert/stream; rare) is saved; then the vector
// loop advances every body as a free one; then the streaming ones are set back and moved at
// their insertion velocity, as stock moves them.
constexpr int kBlock = 64;

struct Saved {  // a streaming body's state before the step
  int b;
  double x[3], angmom[3], omega[3], v[3], ex[3], ey[3], ez[3], quat[4];
};

// Bits 0-2: free_force, bits 3-5: free_torque of bodies [begin, begin + count); saves the
// streaming ones, returns how many.
int prepare_block(const BodySet& s, const StepConstants& c, int begin, int count,
                  unsigned char* free, Saved* saved) {
  int streaming = 0;
  for (int q = 0; q < count; ++q) {
    const std::size_t b = static_cast<std::size_t>(begin + q);
    const bool *ff = s.free_force + 3 * b, *tf = s.free_torque + 3 * b;
    free[q] = static_cast<unsigned char>(ff[0] | ff[1] << 1 | ff[2] << 2 | tf[0] << 3 | tf[1] << 4 |
                                         tf[2] << 5);
    if (!(c.stream && c.step < s.start_step[b])) continue;
    Saved& o = saved[streaming++];
    o.b = static_cast<int>(b);
    for (int k = 0; k < 3; ++k) {
      o.x[k] = s.x[3 * b + k], o.angmom[k] = s.angmom[3 * b + k], o.omega[k] = s.omega[3 * b + k];
      o.v[k] = s.v[3 * b + k], o.ex[k] = s.ex[3 * b + k], o.ey[k] = s.ey[3 * b + k];
      o.ez[k] = s.ez[3 * b + k];
    }
    for (int k = 0; k < 4; ++k) o.quat[k] = s.quat[4 * b + k];
  }
  return streaming;
}

// The body loops of first_half_step and second_half_step over bodies [begin, end) (at most
// kBlock): one clone per vector width, the loader picks the widest the CPU has (GCC ifunc). The
// first half step runs as four short loops over the block, one per stage of the update, with
// the values between stages in per-block arrays (structure of arrays): each loop's vector code
// stays small. As one loop the update compiled to 92 KB of AVX-512 code, more than the
// instruction cache, and its speed changed by 1.7x with where the linker put it (rain scene,
// 500 steps, pinned: integrate 0.128 against 0.223 s after an unrelated change elsewhere moved
// it by 128 bytes; as four loops, 48 KB, 0.107 and 0.113 s in the same runs; 28 KB without
// vectorised epilogues: liggghts_plugins/CMakeLists.txt). Every body gets
// the same operations in the same order either way.
__attribute__((target_clones("avx512f", "avx2", "default"))) void first_half_range(
    const BodySet s, const StepConstants c, int begin, int end,
    const unsigned char* free) {  // copies: loop-invariant
  const int n = end - begin;
  alignas(64) double M[3][kBlock], W[3][kBlock], Q[4][kBlock], full[4][kBlock], half[4][kBlock];
  // kicks, translation, omega from the axes at the start of the step
#pragma GCC ivdep
  for (int l = 0; l < n; ++l) {
    const int b = begin + l;
    double v[3], m[3], w[3], inertia[3], ex[3], ey[3], ez[3];
    kick(s, b, free[l], c, v, m);
    for (int k = 0; k < 3; ++k) {
      s.v[3 * b + k] = v[k];
      s.x[3 * b + k] += c.dtv * v[k];
      inertia[k] = s.inertia[3 * b + k];
      ex[k] = s.ex[3 * b + k], ey[k] = s.ey[3 * b + k], ez[k] = s.ez[3 * b + k];
    }
    omega_from_axes(m, ex, ey, ez, inertia, w);
    for (int k = 0; k < 3; ++k) M[k][l] = m[k], W[k][l] = w[k];
    for (int k = 0; k < 4; ++k) Q[k][l] = s.quat[4 * b + k];
  }
  // richardson: the full step and the first half step
#pragma GCC ivdep
  for (int l = 0; l < n; ++l) {
    double q[4], w[3], wq[4], f[4], h[4];
    for (int k = 0; k < 4; ++k) q[k] = Q[k][l];
    for (int k = 0; k < 3; ++k) w[k] = W[k][l];
    full_and_half_steps(q, w, c.dtq, wq, f, h);
    for (int k = 0; k < 4; ++k) full[k][l] = f[k], half[k][l] = h[k];
  }
  // richardson: omega at the half step, the second half step, the corrected quaternion
#pragma GCC ivdep
  for (int l = 0; l < n; ++l) {
    const int b = begin + l;
    double m[3], w[3], inertia[3], f[4], h[4], q[4];
    for (int k = 0; k < 3; ++k) m[k] = M[k][l], inertia[k] = s.inertia[3 * b + k];
    for (int k = 0; k < 4; ++k) f[k] = full[k][l], h[k] = half[k][l];
    correct_step(m, inertia, c.dtq, f, h, w, q);
    for (int k = 0; k < 3; ++k) W[k][l] = w[k];
    for (int k = 0; k < 4; ++k) Q[k][l] = q[k];
  }
  // the new axes; everything back into the body table
#pragma GCC ivdep
  for (int l = 0; l < n; ++l) {
    const int b = begin + l;
    double q[4], ex[3], ey[3], ez[3];
    for (int k = 0; k < 4; ++k) q[k] = Q[k][l];
    axes_from_quat(q, ex, ey, ez);
    for (int k = 0; k < 3; ++k) {
      s.angmom[3 * b + k] = M[k][l];
      s.omega[3 * b + k] = W[k][l];
      s.ex[3 * b + k] = ex[k], s.ey[3 * b + k] = ey[k], s.ez[3 * b + k] = ez[k];
    }
    for (int k = 0; k < 4; ++k) s.quat[4 * b + k] = q[k];
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void second_half_range(
    const BodySet s, const StepConstants c, int begin, int end,
    const unsigned char* free) {  // copies: loop-invariant
#pragma GCC ivdep                 // (omp simd would keep the small per-body arrays in memory)
  for (int b = begin; b < end; ++b) {
    double v[3], m[3], w[3], inertia[3], ex[3], ey[3], ez[3];
    kick(s, b, free[b - begin], c, v, m);
    for (int k = 0; k < 3; ++k) {
      inertia[k] = s.inertia[3 * b + k];
      ex[k] = s.ex[3 * b + k], ey[k] = s.ey[3 * b + k], ez[k] = s.ez[3 * b + k];
    }
    omega_from_axes(m, ex, ey, ez, inertia, w);
    for (int k = 0; k < 3; ++k) {
      s.v[3 * b + k] = v[k];
      s.angmom[3 * b + k] = m[k];
      s.omega[3 * b + k] = w[k];
    }
  }
}

// Streaming bodies after the vector loop: rotation and spin as before the step; in the first
// half step v = v_stream and x moved a step at it (stock: v = v_integrate; x += dtv v), in the
// second v as before.
void restore_streaming(const BodySet& s, const StepConstants& c, const Saved* saved, int count,
                       bool first_half) {
  for (int q = 0; q < count; ++q) {
    const Saved& o = saved[q];
    const std::size_t b = static_cast<std::size_t>(o.b);
    for (int k = 0; k < 3; ++k) {
      s.angmom[3 * b + k] = o.angmom[k], s.omega[3 * b + k] = o.omega[k];
      if (!first_half) {
        s.v[3 * b + k] = o.v[k];
        continue;
      }
      s.v[3 * b + k] = s.v_stream[3 * b + k];
      s.x[3 * b + k] = o.x[k];
      s.x[3 * b + k] += c.dtv * s.v[3 * b + k];
      s.ex[3 * b + k] = o.ex[k], s.ey[3 * b + k] = o.ey[k], s.ez[3 * b + k] = o.ez[k];
    }
    if (first_half)
      for (int k = 0; k < 4; ++k) s.quat[4 * b + k] = o.quat[k];
  }
}

// Advances bodies [0, n) block by block, threaded over contiguous ranges of bodies (a late
// thread's last blocks taken by another: StealingRanges).
template <bool first_half>
void advance_blocks(const BodySet& s, const StepConstants& c, int threads) {
  StealingRanges share;
  share.reset_equal(s.n, threads, kBlock);
#pragma omp parallel num_threads(threads)
  {
    unsigned char free[kBlock];
    Saved saved[kBlock];
    const auto range = [&](int from, int to, const unsigned char* flags) {
      if constexpr (first_half)
        first_half_range(s, c, from, to, flags);
      else
        second_half_range(s, c, from, to, flags);
    };
    StealingRanges::Block block;
    while (share.next(thread_index(), block)) {
      const int b = block.first, count = block.last - block.first;
      if (s.rest &&
          std::all_of(s.rest + b, s.rest + b + count, [](unsigned char r) { return r != kAwake; }))
        continue;  // every body of the block asleep
      const int streaming = prepare_block(s, c, b, count, free, saved);
      if (s.rest == nullptr) {
        range(b, b + count, free);
      } else {  // each run of awake bodies on its own (the arithmetic per body is the same)
        for (int q = 0; q < count;) {
          if (s.rest[b + q] != kAwake) {
            ++q;
            continue;
          }
          int r = q;
          while (r < count && s.rest[b + r] == kAwake) ++r;
          range(b + q, b + r, free + q);
          q = r;
        }
      }
      restore_streaming(s, c, saved, streaming, first_half);
    }
  }
}

// The spheres of body b (place_spheres).
inline void place_body(const BodySet& s, const Members& members, bool positions, double* x,
                       double* v, double* omega, int b) {
  // a body asleep and placed at rest: only its ghost images (below)
  const bool held = s.rest && s.rest[b] == kAsleepPlaced;
  if (held && members.start[b + 1] > members.start[b] &&
      members.atom[members.start[b + 1] - 1] < members.n_owned)
    return;  // members in atom order: the last one owned, so all are
  const double ex[3] = {s.ex[3 * b + 0], s.ex[3 * b + 1], s.ex[3 * b + 2]};
  const double ey[3] = {s.ey[3 * b + 0], s.ey[3 * b + 1], s.ey[3 * b + 2]};
  const double ez[3] = {s.ez[3 * b + 0], s.ez[3 * b + 1], s.ez[3 * b + 2]};
  const double w[3] = {s.omega[3 * b + 0], s.omega[3 * b + 1], s.omega[3 * b + 2]};
  const double vb[3] = {s.v[3 * b + 0], s.v[3 * b + 1], s.v[3 * b + 2]};
  const double xb[3] = {s.x[3 * b + 0], s.x[3 * b + 1], s.x[3 * b + 2]};
  const double period[3] = {members.period[0], members.period[1], members.period[2]};
  for (int q = members.start[b]; q < members.start[b + 1]; ++q) {
    const int i = members.atom[q];
    if (held && i < members.n_owned) continue;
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

}  // namespace

void first_half_step(const BodySet& s, const StepConstants& c, int threads) {
  advance_blocks<true>(s, c, threads);
}

void second_half_step(const BodySet& s, const StepConstants& c, int threads) {
  advance_blocks<false>(s, c, threads);
}

// NOTE: hand runs 2026-12-25 (bench scenes, 2000 steps, history liggghts, the cores 408-464 ns
// apart, runs alternating), tried and not kept: (1) each block of bodies placed right after its
// first half step, in one parallel loop: on one thread the rain's half step and placement took
// 0.88-0.93 s against 0.81-0.84 s as two loops, the bed's 0.715-0.719 against 0.69-0.73 s, on
// two threads the same within the spread; (2) each body's x, v and omega lines asked for with
// write intent (__builtin_prefetch) 4 or 16 bodies ahead: the bed's placement on two threads
// 0.223-0.234 s against 0.219-0.224 s.
void place_spheres(const BodySet& s, const Members& members, bool positions, double* x, double* v,
                   double* omega, int threads) {
  constexpr int kPlaceBlock = 64;  // bodies
  StealingRanges share;
  share.reset_equal(s.n, threads, kPlaceBlock);
#pragma omp parallel num_threads(threads)
  {
    StealingRanges::Block block;
    while (share.next(thread_index(), block))
      for (int b = block.first; b < block.last; ++b)
        place_body(s, members, positions, x, v, omega, b);
  }
}

}  // namespace movbed::clump
