// FSC pair table (see pair_table.h).
#include "movbed/clump/pair_table.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace movbed::clump {

void PairTable::rebuild(const std::vector<int>& candidates, const SphereData& s,
                        const ContactHistory& history, HistoryMode mode) {
  const std::size_t n = candidates.size() / 2;
  i_.resize(n);
  j_.resize(n);
  shear_.assign(3 * n, 0.0);
  touching_.assign(n, 0);
  touched_.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    int a = candidates[2 * p], b = candidates[2 * p + 1];
    if (s.tag[a] > s.tag[b]) std::swap(a, b);
    i_[p] = a;
    j_[p] = b;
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
    for (int k = 0; k < 3; ++k) shear_[3 * p + k] = r->shear[k];
    touching_[p] = touched_[p] = 1;
  }
  slots_ready_ = false;
}

// Slots grouped by sphere (counting sort of pair ends): sphere k owns [start_k, start_k+1),
// in increasing pair order.
void PairTable::index_spheres(int n) {
  sphere_start_.assign(n + 1, 0);
  for (int p = 0; p < size(); ++p) {
    ++sphere_start_[i_[p] + 1];
    ++sphere_start_[j_[p] + 1];
  }
  for (int k = 0; k < n; ++k) sphere_start_[k + 1] += sphere_start_[k];
  std::vector<int> fill(sphere_start_.begin(), sphere_start_.end() - 1);
  slot_i_.resize(size());
  slot_j_.resize(size());
  for (int p = 0; p < size(); ++p) {
    slot_i_[p] = fill[i_[p]]++;
    slot_j_[p] = fill[j_[p]]++;
  }
  slots_.assign(kSum * static_cast<std::size_t>(sphere_start_[n]), 0.0);
  slot_on_.assign(sphere_start_[n], 0);
  slots_ready_ = true;
}

// Serial: adds the pair's force and torques to the sums of its two spheres. Threaded: writes
// them into the pair's two slots (each pair end has its own).
inline void PairTable::deposit(int p, const ContactForce& out) {
  double *si, *sj;
  if (threaded_) {
    slot_on_[slot_i_[p]] = slot_on_[slot_j_[p]] = 1;
    si = &slots_[kSum * static_cast<std::size_t>(slot_i_[p])];
    sj = &slots_[kSum * static_cast<std::size_t>(slot_j_[p])];
    std::fill_n(si, kSum, 0.0);
    std::fill_n(sj, kSum, 0.0);
  } else {
    si = &sums_[kSum * static_cast<std::size_t>(i_[p])];
    sj = &sums_[kSum * static_cast<std::size_t>(j_[p])];
  }
  for (int a = 0; a < 3; ++a) {
    si[a] += out.F[a];
    si[3 + a] += out.torque_i[a];
    sj[a] -= out.F[a];
    sj[3 + a] += out.torque_j[a];
  }
}

inline void PairTable::clear_slots(int p) {
  slot_on_[slot_i_[p]] = slot_on_[slot_j_[p]] = 0;
}

ContactStats PairTable::compute_forces(const SphereData& s, const CoefficientTable& coefficients,
                                       double dt, bool update_history, HistoryMode mode,
                                       int threads) {
  long touching = 0;
  int nonfinite = -1;
  double max_overlap = 0.0;
  int max_pair = -1;
  const int npairs = size();
  threaded_ = threads > 1;
  if (threaded_ && !slots_ready_) index_spheres(s.n);
  if (!threaded_) sums_.assign(kSum * static_cast<std::size_t>(s.n), 0.0);
#pragma omp parallel num_threads(threads)
  {
    double local_max = 0.0;
    int local_pair = -1;
#pragma omp for schedule(static) reduction(+ : touching)
    for (int p = 0; p < npairs; ++p) {
      const int i = i_[p], j = j_[p];
      ContactPair c;
      const double *xi = s.x_of(i), *xj = s.x_of(j);
      for (int k = 0; k < 3; ++k) c.delta[k] = xi[k] - xj[k];
      c.r_i = s.radius_of(i);
      c.r_j = s.radius_of(j);
      const double rsq =
          c.delta[0] * c.delta[0] + c.delta[1] * c.delta[1] + c.delta[2] * c.delta[2];
      const double radsum = c.r_i + c.r_j;
      double* shear = &shear_[3 * static_cast<std::size_t>(p)];
      if (!(rsq < radsum * radsum)) {
        if (touching_[p]) {  // just separated
          if (threaded_) clear_slots(p);
          if (mode == HistoryMode::reset) shear[0] = shear[1] = shear[2] = 0.0;
          touching_[p] = 0;
        }
        continue;
      }
      c.m_i = s.mass_of(i);
      c.m_j = s.mass_of(j);
      c.v_i = s.v_of(i);
      c.v_j = s.v_of(j);
      c.w_i = s.omega_of(i);
      c.w_j = s.omega_of(j);
      ContactForce out;
      hertz_mindlin_force(c, coefficients.at(s.type[i], s.type[j]), dt, update_history, shear, out);
      touching_[p] = touched_[p] = 1;
      ++touching;
      deposit(p, out);
      if (!std::isfinite(out.F[0] + out.F[1] + out.F[2])) {
#pragma omp critical(movbed_nonfinite)
        if (nonfinite < 0) nonfinite = p;
      }
      const double overlap = (radsum - std::sqrt(rsq)) / std::min(c.r_i, c.r_j);
      if (overlap > local_max) {  // pairs run in increasing order within a thread
        local_max = overlap;
        local_pair = p;
      }
    }
#pragma omp critical(movbed_overlap)
    if (local_max > max_overlap ||
        (local_max == max_overlap && local_pair >= 0 && (max_pair < 0 || local_pair < max_pair))) {
      max_overlap = local_max;
      max_pair = local_pair;
    }
  }
  ContactStats stats;
  stats.touching = touching;
  stats.max_overlap = max_overlap;
  stats.max_overlap_pair = max_pair;
  stats.nonfinite_pair = nonfinite;
  return stats;
}

// Both paths add a sphere's pair contributions in increasing pair order, so the result does
// not depend on the number of threads.
void PairTable::add_to_spheres(const SphereData& s, double* f, double* torque, int threads) const {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int k = 0; k < s.n; ++k) {
    if (!s.is_owned(k)) continue;
    double sum[kSum] = {0, 0, 0, 0, 0, 0};
    if (threaded_) {
      for (int e = sphere_start_[k]; e < sphere_start_[k + 1]; ++e)
        if (slot_on_[e])
          for (int a = 0; a < kSum; ++a) sum[a] += slots_[kSum * static_cast<std::size_t>(e) + a];
    } else if (!sums_.empty()) {
      for (int a = 0; a < kSum; ++a) sum[a] = sums_[kSum * static_cast<std::size_t>(k) + a];
    }
    const std::size_t out = 3 * static_cast<std::size_t>(s.atom_index(k));
    for (int a = 0; a < 3; ++a) {
      f[out + a] += sum[a];
      torque[out + a] += sum[3 + a];
    }
  }
}

double PairTable::memory_bytes() const {
  auto bytes = [](const auto& v) { return static_cast<double>(v.capacity() * sizeof(v[0])); };
  return bytes(i_) + bytes(j_) + bytes(shear_) + bytes(touching_) + bytes(touched_) + bytes(sums_) +
         bytes(slot_i_) + bytes(slot_j_) + bytes(sphere_start_) + bytes(slots_) + bytes(slot_on_);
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
