// FSC pair table (see pair_table.h).
#include "movbed/clump/pair_table.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "movbed/clump/thread_range.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace movbed::clump {

void PairTable::rebuild(const std::vector<int>& candidates, const SphereData& s,
                        const ContactHistory& history, HistoryMode mode, int threads) {
  const int n = static_cast<int>(candidates.size() / 2);
  i_.resize(n);
  j_.resize(n);
  shear_.resize(3 * static_cast<std::size_t>(n));
  touching_.resize(n);
  touched_.resize(n);
  wake_.resize(n);
  travel_ = 0.0;
  // Every pair on its own (the history is only read): threaded, each entry written once.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int p = 0; p < n; ++p) {
    int a = candidates[2 * static_cast<std::size_t>(p)];
    int b = candidates[2 * static_cast<std::size_t>(p) + 1];
    if (s.tag[a] > s.tag[b]) std::swap(a, b);
    i_[p] = a;
    j_[p] = b;
    wake_[p] = 0.0;
    double* shear = &shear_[3 * static_cast<std::size_t>(p)];
    shear[0] = shear[1] = shear[2] = 0.0;
    touching_[p] = touched_[p] = 0;
    const HistoryRecord* r = s.is_owned(a) ? history.find(s.atom_index(a), s.tag[b])
                                           : history.find(s.atom_index(b), s.tag[a]);
    if (r == nullptr) continue;
    if (mode == HistoryMode::liggghts) {
      const double *xa = s.x_of(a), *xb = s.x_of(b);
      double rsq = 0.0;
      for (int k = 0; k < 3; ++k) rsq += (xa[k] - xb[k]) * (xa[k] - xb[k]);
      const double radsum = s.radius_of(a) + s.radius_of(b);
      if (!(rsq < radsum * radsum)) continue;
    }
    for (int k = 0; k < 3; ++k) shear[k] = r->shear[k];
    touching_[p] = touched_[p] = 1;
  }
}

// Adds a touching pair's force and torques to the per-atom sums of its owned ends (a ghost's
// are computed by its own rank).
inline void PairTable::deposit(int p, const ContactForce& c, const SphereData& s,
                               const SphereForces& out) const {
  const int i = i_[p], j = j_[p];
  if (s.is_owned(i)) {
    const std::size_t ai = s.atom_index(i);
    for (int a = 0; a < 3; ++a) {
      out.f[3 * ai + a] += c.F[a];
      out.torque[3 * ai + a] += c.torque_i[a];
    }
  }
  if (s.is_owned(j)) {
    const std::size_t aj = s.atom_index(j);
    for (int a = 0; a < 3; ++a) {
      out.f[3 * aj + a] -= c.F[a];
      out.torque[3 * aj + a] += c.torque_j[a];
    }
  }
}

// Keeps what a touching pair adds to its owned ends, each in the list of the thread whose range
// of atoms (thread_range over all s.n atoms) holds that end. The j end keeps -F: adding it gives
// the same bits as subtracting F.
inline void PairTable::keep(int p, const ContactForce& c, const SphereData& s,
                            KeptLists& to) const {
  const int parts = static_cast<int>(to.size());
  const auto owner = [&](int atom) { return thread_of(atom, s.n, parts); };
  const int i = i_[p], j = j_[p];
  if (s.is_owned(i)) {
    const int ai = s.atom_index(i);
    to[owner(ai)].push_back(
        {ai, {c.F[0], c.F[1], c.F[2]}, {c.torque_i[0], c.torque_i[1], c.torque_i[2]}});
  }
  if (s.is_owned(j)) {
    const int aj = s.atom_index(j);
    to[owner(aj)].push_back(
        {aj, {-c.F[0], -c.F[1], -c.F[2]}, {c.torque_j[0], c.torque_j[1], c.torque_j[2]}});
  }
}

// Each thread walks its pairs in order: the ones that touch go into a batch for the vectorised
// kernel (contact_law.h). With one thread a full batch is deposited lane by lane; with several,
// each thread keeps its pairs' contributions (in increasing pair order, its pairs a contiguous
// range) in one list per thread that will add them, by atom range, and after the loop each
// thread adds the lists for its range, thread after thread: in both, every sphere gets its
// pairs' forces one by one in increasing pair order, whatever the number of threads.
ContactStats PairTable::compute_forces(const SphereData& s, const CoefficientTable& coefficients,
                                       double dt, bool update_history, HistoryMode mode,
                                       int threads, const SphereForces& out, double moved) {
  long touching = 0, tested = 0;
  int nonfinite = -1;
  double max_overlap = 0.0;
  int max_pair = -1;
  const int npairs = size();
  const bool threaded = threads > 1;
  if (threaded && static_cast<int>(kept_.size()) < threads) kept_.resize(threads);
  // Two spheres approach each other by at most twice the largest motion (a margin of 1e-9
  // covers the rounding of the distances).
  travel_ += std::isfinite(moved) ? 2.0 * moved * (1.0 + 1e-9) : kUnknownMotion;
  const double travel = travel_;
#pragma omp parallel num_threads(threads)
  {
    double local_max = 0.0;
    int local_pair = -1;
    long local_touching = 0, local_tested = 0;
    int parts = 1, me = 0;
#ifdef _OPENMP
    parts = omp_get_num_threads(), me = omp_get_thread_num();
#endif
    const auto [begin, end] = thread_range(npairs);  // the threads' ranges in thread order
    KeptLists* kept = threaded ? &kept_[me].to : nullptr;
    if (kept) {
      kept->resize(parts);
      for (std::vector<KeptForce>& list : *kept) list.clear();
    }
    ContactBatch batch;
    int lane_pair[ContactBatch::kSize];
    const auto flush = [&]() {
      hertz_mindlin_batch(batch, dt, update_history);
      for (int l = 0; l < batch.n; ++l) {
        const int p = lane_pair[l];
        ContactForce c;
        for (int a = 0; a < 3; ++a) {
          shear_[3 * static_cast<std::size_t>(p) + a] = batch.shear[a][l];
          c.F[a] = batch.F[a][l];
          c.torque_i[a] = batch.torque_i[a][l];
          c.torque_j[a] = batch.torque_j[a][l];
        }
        if (kept)
          keep(p, c, s, *kept);
        else
          deposit(p, c, s, out);
        if (!std::isfinite(c.F[0] + c.F[1] + c.F[2])) {
#pragma omp critical(movbed_nonfinite)
          if (nonfinite < 0 || p < nonfinite) nonfinite = p;
        }
        if (batch.overlap[l] > local_max) {  // pairs run in increasing order within a thread
          local_max = batch.overlap[l];
          local_pair = p;
        }
      }
      batch.n = 0;
    };
    // Locals, not members: the byte-wide flag stores below may alias any memory, and would
    // make the compiler reload every pointer at every pair.
    const int *pi = i_.data(), *pj = j_.data(), *type = s.type, *atom = s.atom;
    char *on = touching_.data(), *ever = touched_.data();
    double* shear_all = shear_.data();
    double* wake = wake_.data();
    const double *x = s.x, *radius = s.radius, *v = s.v, *omega = s.omega, *mass = s.mass;
    const std::size_t xs = s.xstride, rs = s.rstride, vs = s.vstride, ms = s.mstride;
    for (int p = begin; p < end; ++p) {
      if (wake[p] > travel) continue;  // apart, and cannot have closed the gap yet
      ++local_tested;
      const std::size_t i = pi[p], j = pj[p];
      const double *xi = x + i * xs, *xj = x + j * xs;
      const double delta[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
      const double r_i = radius[i * rs], r_j = radius[j * rs];
      const double rsq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
      const double radsum = r_i + r_j;
      double* shear = shear_all + 3 * static_cast<std::size_t>(p);
      if (!(rsq < radsum * radsum)) {
        if (on[p]) {  // just separated
          if (mode == HistoryMode::reset) shear[0] = shear[1] = shear[2] = 0.0;
          on[p] = 0;
        }
        // tested again once the summed motion can have closed the gap
        wake[p] = travel + (std::sqrt(rsq) - radsum) - 1e-9 * radsum;
        continue;
      }
      const int l = batch.n++;
      lane_pair[l] = p;
      const std::size_t ai = atom ? atom[i] : i, aj = atom ? atom[j] : j;  // v, omega: per atom
      const double *vi = v + ai * vs, *vj = v + aj * vs, *wi = omega + ai * vs,
                   *wj = omega + aj * vs;
      for (int a = 0; a < 3; ++a) {
        batch.delta[a][l] = delta[a];
        batch.vr[a][l] = vi[a] - vj[a];
        batch.w_i[a][l] = wi[a];
        batch.w_j[a][l] = wj[a];
        batch.shear[a][l] = shear[a];
      }
      batch.r_i[l] = r_i;
      batch.r_j[l] = r_j;
      batch.m_i[l] = mass[i * ms];
      batch.m_j[l] = mass[j * ms];
      const ContactCoefficients& c = coefficients.at(type[i], type[j]);
      batch.Y_eff[l] = c.Y_eff;
      batch.G_eff[l] = c.G_eff;
      batch.beta[l] = c.beta;
      batch.mu[l] = c.mu;
      on[p] = ever[p] = 1;
      ++local_touching;
      if (batch.n == ContactBatch::kSize) flush();
    }
    if (batch.n > 0) flush();
    if (kept) {  // each thread adds what was kept for its range of atoms, in pair order
#pragma omp barrier
      for (int t = 0; t < parts; ++t)
        for (const KeptForce& k : kept_[t].to[me]) {
          const std::size_t a = k.atom;
          for (int c = 0; c < 3; ++c) {
            out.f[3 * a + c] += k.f[c];
            out.torque[3 * a + c] += k.torque[c];
          }
        }
    }
#pragma omp critical(movbed_overlap)
    {
      touching += local_touching;
      tested += local_tested;
      if (local_max > max_overlap || (local_max == max_overlap && local_pair >= 0 &&
                                      (max_pair < 0 || local_pair < max_pair))) {
        max_overlap = local_max;
        max_pair = local_pair;
      }
    }
  }
  ContactStats stats;
  stats.touching = touching;
  stats.tested = tested;
  stats.max_overlap = max_overlap;
  stats.max_overlap_pair = max_pair;
  stats.nonfinite_pair = nonfinite;
  return stats;
}

double PairTable::memory_bytes() const {
  auto bytes = [](const auto& v) { return static_cast<double>(v.capacity() * sizeof(v[0])); };
  return bytes(i_) + bytes(j_) + bytes(shear_) + bytes(touching_) + bytes(touched_) + bytes(wake_) +
         std::accumulate(kept_.begin(), kept_.end(), 0.0, [&](double sum, const Kept& k) {
           for (const std::vector<KeptForce>& list : k.to) sum += bytes(list);
           return sum;
         });
}

void PairTable::store_history(const SphereData& s, HistoryMode mode,
                              ContactHistory& history) const {
  const std::vector<char>& keep = mode == HistoryMode::liggghts ? touched_ : touching_;
  for (int i = 0; i < s.n; ++i)
    if (s.is_owned(i)) history.clear(s.atom_index(i));
  for (int p = 0; p < size(); ++p) {
    if (!keep[p]) continue;
    const int i = i_[p], j = j_[p];
    if (s.is_owned(i)) history.add(s.atom_index(i), s.tag[j], shear(p));
    if (s.is_owned(j)) history.add(s.atom_index(j), s.tag[i], shear(p));
  }
}

}  // namespace movbed::clump
