// FSC pair table (see pair_table.h).
#include "movbed/clump/pair_table.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <utility>

#include "movbed/clump/counting_sort.h"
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
  atom_i_.resize(n);
  atom_j_.resize(n);
  types_.resize(n);
  shear_.resize(3 * static_cast<std::size_t>(n));
  touching_.resize(n);
  touched_.resize(n);
  wake_.resize(n);
  at_rest_.assign(n, kRestNone);
  rest_indexed_ = false;
  direct_parts_ = 0;
  travel_ = 0.0;
  // Every pair on its own (the history is only read): threaded, each entry written once.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int p = 0; p < n; ++p) {
    int a = candidates[2 * static_cast<std::size_t>(p)];
    int b = candidates[2 * static_cast<std::size_t>(p) + 1];
    if (s.tag[a] > s.tag[b]) std::swap(a, b);
    i_[p] = a;
    j_[p] = b;
    atom_i_[p] = s.is_owned(a) ? s.atom_index(a) : ~s.atom_index(a);
    atom_j_[p] = s.is_owned(b) ? s.atom_index(b) : ~s.atom_index(b);
    types_[p] = static_cast<std::uint32_t>(s.type[a]) << 16 | static_cast<std::uint32_t>(s.type[b]);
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
inline void PairTable::deposit(int p, const ContactForce& c, const SphereForces& out) const {
  const int ai = atom_i_[p], aj = atom_j_[p];
  if (ai >= 0) {
    for (int a = 0; a < 3; ++a) {
      out.f[3 * static_cast<std::size_t>(ai) + a] += c.F[a];
      out.torque[3 * static_cast<std::size_t>(ai) + a] += c.torque_i[a];
    }
  }
  if (aj >= 0) {
    for (int a = 0; a < 3; ++a) {
      out.f[3 * static_cast<std::size_t>(aj) + a] -= c.F[a];
      out.torque[3 * static_cast<std::size_t>(aj) + a] += c.torque_j[a];
    }
  }
}

// Several threads: adds what a touching pair adds to its owned ends straight into the sums of
// the ends marked in `direct` (direct_, made for this team; no other thread adds to them), and
// keeps the others (all of them where `direct` is null), each in the list of the thread whose
// range of atoms (thread_range over all atoms: atom_bounds, parts + 1 first atoms) holds that
// end. The j end keeps -F: adding it gives the same bits as subtracting F.
inline void PairTable::keep(int p, const ContactForce& c, const int* atom_bounds, KeptLists& to,
                            const SphereForces& out, const unsigned char* direct_ends) const {
  const int parts = static_cast<int>(to.size());
  // the thread t with atom_bounds[t] <= atom < atom_bounds[t + 1] (as thread_of, which divides)
  const auto owner = [&](int atom) {
    return static_cast<int>(std::upper_bound(atom_bounds + 1, atom_bounds + parts, atom) -
                            (atom_bounds + 1));
  };
  const int ai = atom_i_[p], aj = atom_j_[p];
  const unsigned direct = direct_ends ? direct_ends[p] : 0u;
  if (ai >= 0) {
    if (direct & 1u) {
      for (int a = 0; a < 3; ++a) {
        out.f[3 * static_cast<std::size_t>(ai) + a] += c.F[a];
        out.torque[3 * static_cast<std::size_t>(ai) + a] += c.torque_i[a];
      }
    } else {
      to[owner(ai)].push_back(
          {ai, {c.F[0], c.F[1], c.F[2]}, {c.torque_i[0], c.torque_i[1], c.torque_i[2]}});
    }
  }
  if (aj >= 0) {
    if (direct & 2u) {
      for (int a = 0; a < 3; ++a) {
        out.f[3 * static_cast<std::size_t>(aj) + a] -= c.F[a];
        out.torque[3 * static_cast<std::size_t>(aj) + a] += c.torque_j[a];
      }
    } else {
      to[owner(aj)].push_back(
          {aj, {-c.F[0], -c.F[1], -c.F[2]}, {c.torque_j[0], c.torque_j[1], c.torque_j[2]}});
    }
  }
}

// The threads' ranges of pairs for `parts` threads (pair_bounds_): shares by each thread's
// measured seconds per pair in the loops since the last split (an average with the split
// before), equal shares until every thread has been timed. Once per rebuild, with the flags.
// NOTE: hand runs 2026-12-24, bench scenes, 2000 steps, history liggghts, 2 threads, the cores
// about 420 ns apart, alternating with equal shares: the rain's contact stage 1.27-1.29 s ->
// 1.19 s (loop 4.80 -> 4.42-4.68 s); the bed's unchanged (0.857-0.881 against 0.868-0.879 s).
// Per thread with equal shares, the bed's pair loop took 0.77 and 0.84 s, the first thread then
// waiting 0.06-0.08 s at the barrier.
void PairTable::split_pairs(int parts) {
  if (static_cast<int>(pair_rate_.size()) != parts) pair_rate_.assign(parts, 0.0);
  if (static_cast<int>(loop_time_.size()) != parts) loop_time_.assign(parts, LoopTime{});
  for (int t = 0; t < parts; ++t) {
    const LoopTime& lt = loop_time_[t];
    if (lt.pairs > 1000 && lt.seconds > 0.0) {
      const double rate = lt.seconds / static_cast<double>(lt.pairs);
      pair_rate_[t] = pair_rate_[t] > 0.0 ? 0.5 * (pair_rate_[t] + rate) : rate;
    }
    loop_time_[t] = LoopTime{};
  }
  split_by_rate(pair_rate_, size(), pair_bounds_);
}

// direct_ for `parts` threads (the pair loop's ranges of pairs, split_pairs; the atoms'
// thread_range over n_atoms): an owned end is direct where every pair of its sphere lies in
// the range of the thread that holds its atom. Its sums then get, from that thread alone and in
// pair order, what the kept lists would give them in pair order. Once per rebuild (and thread
// count), threaded: each thread marks the atoms of other threads that its pairs reach, then
// flags its pairs' ends that are its own and unmarked.
void PairTable::index_direct(int n_atoms, int parts) {
  const int npairs = size();
  reached_.assign(static_cast<std::size_t>(std::max(n_atoms, 0)), 0);
  direct_.resize(npairs);
  split_pairs(parts);
  int team = parts;
#pragma omp parallel num_threads(parts)
  {
    const auto [first, last] = thread_range(n_atoms);
    // this thread's pairs (the split made for `parts` threads; a smaller team: flags unused)
    const int me = thread_index();
    const int begin = team_size() == parts ? pair_bounds_[me] : 0;
    const int end = team_size() == parts ? pair_bounds_[me + 1] : 0;
    const auto mine = [first = first, last = last](int atom) {
      return atom >= first && atom < last;
    };
    const int *atom_i = atom_i_.data(), *atom_j = atom_j_.data();
    char* reached = reached_.data();
    for (int p = begin; p < end; ++p)
      for (const int atom : {atom_i[p], atom_j[p]})
        if (atom >= 0 && !mine(atom)) {
#pragma omp atomic write
          reached[atom] = 1;
        }
#pragma omp barrier
    for (int p = begin; p < end; ++p) {
      // an end not in this thread's atom range was marked just above
      const auto direct_end = [&](int atom) { return atom >= 0 && !reached[atom]; };
      direct_[p] = static_cast<unsigned char>((direct_end(atom_i[p]) ? 1u : 0u) |
                                              (direct_end(atom_j[p]) ? 2u : 0u));
    }
#pragma omp single nowait
    team = team_size();
  }
  // a smaller team than asked made no flags: none are used, and the next call indexes again
  direct_parts_ = team == parts ? parts : 0;
  direct_n_ = n_atoms;
}

// Pairs at rest follow the spheres at rest incrementally (no pass over all pairs when a few
// clumps fall asleep or wake). At the first call after a rebuild: each sphere's pairs (in
// increasing pair order) and every pair visited. Then, whenever the flags change
// (SphereData::rest_version): each pair of a sphere whose flag changed is visited again (its
// force at rest, if kept, leaves the sums of its ends). Visited pairs with both ends at rest get
// their first test at rest in the loop, which keeps the force of those that touch and stops
// visiting them (finish_rest). Each owned sphere's sum of kept forces is recomputed from its
// pairs, in pair order, whenever one of them changes.
void PairTable::update_rest(const SphereData& s) {
  const int npairs = size();
  if (!rest_indexed_) {
    adjacency_start_.assign(static_cast<std::size_t>(s.n) + 1, 0);
    for (int p = 0; p < npairs; ++p) ++adjacency_start_[i_[p] + 1], ++adjacency_start_[j_[p] + 1];
    for (int k = 0; k < s.n; ++k) adjacency_start_[k + 1] += adjacency_start_[k];
    adjacency_.resize(adjacency_start_[s.n]);
    std::vector<int> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
    for (int p = 0; p < npairs; ++p) adjacency_[fill[i_[p]]++] = p, adjacency_[fill[j_[p]]++] = p;
    rest_seen_.assign(s.n, 0);
    visit_.assign(npairs, kVisit);  // the pairs of spheres at rest are marked just below
    rest_sum_.assign(6 * static_cast<std::size_t>(s.n), 0.0);
    rest_has_.assign(s.n, 0);
    dirty_.assign(s.n, 0);
    dirty_list_.clear();
    rest_touching_ = 0;
    rest_indexed_ = true;
    rest_version_ = s.rest_version - 1;  // compare every flag now
  }
  if (s.rest_version == rest_version_) return;
  rest_version_ = s.rest_version;
  for (int k = 0; k < s.n; ++k) {
    if (s.rest[k] == rest_seen_[k]) continue;
    rest_seen_[k] = s.rest[k];
    mark_dirty(k);
    for (int q = adjacency_start_[k]; q < adjacency_start_[k + 1]; ++q) {
      const int p = adjacency_[q];
      if (at_rest_[p] == kRestTouching) {
        --rest_touching_;
        mark_dirty(i_[p] == k ? j_[p] : i_[p]);
      }
      at_rest_[p] = kRestNone;
      // the current flags of both ends (the other end may change in this update too)
      visit_[p] = s.rest[i_[p]] && s.rest[j_[p]] ? kVisitFirstAtRest : kVisit;
    }
  }
  sum_dirty(s);
}

void PairTable::mark_dirty(int sphere) {
  if (dirty_[sphere]) return;
  dirty_[sphere] = 1;
  dirty_list_.push_back(sphere);
}

// Each marked owned sphere's sum of the kept forces of its pairs at rest, in pair order.
void PairTable::sum_dirty(const SphereData& s) {
  for (const int k : dirty_list_) {
    dirty_[k] = 0;
    double* sum = &rest_sum_[6 * static_cast<std::size_t>(k)];
    for (int c = 0; c < 6; ++c) sum[c] = 0.0;
    rest_has_[k] = 0;
    if (!s.is_owned(k)) continue;
    for (int q = adjacency_start_[k]; q < adjacency_start_[k + 1]; ++q) {
      const int p = adjacency_[q];
      if (at_rest_[p] != kRestTouching) continue;
      const ContactForce& f = rest_force_[p];
      const bool first = i_[p] == k;
      const double* torque = first ? f.torque_i : f.torque_j;
      for (int c = 0; c < 3; ++c) {
        sum[c] += first ? f.F[c] : -f.F[c];
        sum[3 + c] += torque[c];
      }
      rest_has_[k] = 1;
    }
  }
  dirty_list_.clear();
}

// After the loop: the pairs whose first test at rest found them touching (each thread's, in
// order) join the sums of their ends.
void PairTable::finish_rest(const SphereData& s) {
  for (const KeptAtRest& k : kept_rest_)
    for (const int p : k.pairs) {
      ++rest_touching_;
      mark_dirty(i_[p]);
      mark_dirty(j_[p]);
    }
  sum_dirty(s);
}

// Each thread walks its pairs in order: the ones that touch go into a batch for the vectorised
// kernel (contact_law.h). With one thread a full batch is deposited lane by lane; with several,
// each thread deposits so the ends whose spheres have all their pairs in its range and are in
// its atom range (direct_, most of them: pairs and atoms are both in spatial order), and keeps
// the other ends' contributions (in increasing pair order, its pairs a contiguous range) in one
// list per thread that will add them, by atom range, and after the loop each thread adds the
// lists for its range, thread after thread: in both, every sphere gets its pairs' forces one by
// one in increasing pair order, whatever the number of threads. Spheres at rest first get the
// sums of their pairs at rest (each thread those of its atom range).
// NOTE: keeping every end (before direct_) made the contact stage of the bench's settled bed
// 1.00-1.07 s on 2 threads against 0.89-0.92 s with it (hand runs 2026-12-24, 2000 steps,
// history reset, alternating with the binary before); 87 % of the owned ends there, 89 % on the
// raining scene, are deposited directly.
ContactStats PairTable::compute_forces(const SphereData& s, const CoefficientTable& coefficients,
                                       double dt, bool update_history, HistoryMode mode,
                                       int threads, const SphereForces& out, double moved) {
  if (s.rest) return evaluate<true>(s, coefficients, dt, update_history, mode, threads, out, moved);
  return evaluate<false>(s, coefficients, dt, update_history, mode, threads, out, moved);
}

// compute_forces, with (kRest) or without spheres at rest: two instances of one loop, so that
// the pair loop without them carries no test for them.
template <bool kRest>
ContactStats PairTable::evaluate(const SphereData& s, const CoefficientTable& coefficients,
                                 double dt, bool update_history, HistoryMode mode, int threads,
                                 const SphereForces& out, double moved) {
  long touching = 0, tested = 0;
  int nonfinite = -1;
  double max_overlap = 0.0;
  int max_pair = -1;
  const bool threaded = threads > 1;
  if constexpr (kRest) {
    if (static_cast<int>(rest_force_.size()) < size()) rest_force_.resize(size());
    update_rest(s);
    if (static_cast<int>(kept_rest_.size()) < threads) kept_rest_.resize(threads);
  }
  const long reused = kRest ? rest_touching_ : 0;  // pairs at rest not evaluated in this call
  const int npairs = size();
  if (threaded && static_cast<int>(kept_.size()) < threads) kept_.resize(threads);
  if (threaded && (direct_parts_ != threads || direct_n_ != s.atoms()))
    index_direct(s.atoms(), threads);
  if (threaded) {  // (a smaller team than asked: any fixed owner per atom gives the same bits)
    atom_bounds_.resize(threads + 1);
    for (int t = 0; t <= threads; ++t)
      atom_bounds_[t] = static_cast<int>(static_cast<long>(s.atoms()) * t / threads);
  }
  // Two spheres approach each other by at most twice the largest motion (a margin of 1e-9
  // covers the rounding of the distances).
  travel_ += std::isfinite(moved) ? 2.0 * moved * (1.0 + 1e-9) : kUnknownMotion;
  const double travel = travel_;
  // the threads' ranges of pairs in blocks, the late thread's last blocks taken by the other
  // (StealingRanges; a block taken from another thread's range keeps every end it adds to in a
  // list of its own, joined in pair order below)
  const bool blocks = threaded && direct_parts_ == threads;
  if (blocks) {
    steal_.reset(pair_bounds_.data(), threads, kStealBlock);
    if (static_cast<int>(block_kept_.size()) < steal_.blocks()) block_kept_.resize(steal_.blocks());
  }
#pragma omp parallel num_threads(threads)
  {
    double local_max = 0.0;
    int local_pair = -1;
    long local_touching = 0, local_tested = 0;
    int parts = 1, me = 0;
#ifdef _OPENMP
    parts = omp_get_num_threads(), me = omp_get_thread_num();
#endif
    if (out.clear) {  // this thread's atoms: those it adds to below (thread_of)
      const auto [first, last] = thread_range(s.atoms());
      const std::size_t from = 3 * static_cast<std::size_t>(first);
      const std::size_t bytes = 3 * sizeof(double) * static_cast<std::size_t>(last - first);
      std::memset(out.f + from, 0, bytes);  // all bits zero: +0.0
      std::memset(out.torque + from, 0, bytes);
    }
    // the flags and the split hold for the team they were made for (a smaller team: equal
    // shares, every end kept); the threads' ranges in thread order
    const bool split = threaded && parts == direct_parts_;
    const unsigned char* direct = split ? direct_.data() : nullptr;
    const auto [begin, end] =
        split ? std::pair<int, int>{pair_bounds_[me], pair_bounds_[me + 1]} : thread_range(npairs);
    KeptLists* kept = threaded ? &kept_[me].to : nullptr;
    // where the pairs being evaluated put what they add: this thread's own lists and direct
    // ends, or (a block of another thread's range) that block's lists, every end kept
    KeptLists* kept_to = kept;
    const unsigned char* direct_to = direct;
    if (kept) {
      kept->resize(parts);
      for (std::vector<KeptForce>& list : *kept) list.clear();
    }
    std::vector<int>* newly_at_rest = nullptr;  // pairs found touching at their first test at rest
    // the sums of the pairs at rest first (threads: each those of its own atoms)
    if constexpr (kRest) {
      newly_at_rest = &kept_rest_[me].pairs;
      newly_at_rest->clear();
      for (int k = 0; k < s.n; ++k) {
        if (!rest_has_[k]) continue;
        const std::size_t a = s.atom_index(k);
        if (threaded && thread_of(static_cast<int>(a), s.atoms(), parts) != me) continue;
        const double* sum = &rest_sum_[6 * static_cast<std::size_t>(k)];
        for (int c = 0; c < 3; ++c) {
          out.f[3 * a + c] += sum[c];
          out.torque[3 * a + c] += sum[3 + c];
        }
      }
    }
    ContactBatch batch;
    int lane_pair[ContactBatch::kSize];
    bool lane_at_rest[ContactBatch::kSize];
    const auto flush = [&]() __attribute__((always_inline)) {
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
        if (kept_to)
          keep(p, c, atom_bounds_.data(), *kept_to, out, direct_to);
        else
          deposit(p, c, out);
        if constexpr (kRest)
          if (lane_at_rest[l]) {  // both ends at rest: this force holds while they stay so
            rest_force_[p] = c;
            at_rest_[p] = kRestTouching;
            visit_[p] = kVisitNot;
            newly_at_rest->push_back(p);
          }
        if (!std::isfinite(c.F[0] + c.F[1] + c.F[2])) {
#pragma omp critical(movbed_nonfinite)
          if (nonfinite < 0 || p < nonfinite) nonfinite = p;
        }
        if (batch.overlap[l] > local_max ||  // the lowest pair of equal overlaps
            (batch.overlap[l] == local_max && local_pair >= 0 && p < local_pair)) {
          local_max = batch.overlap[l];
          local_pair = p;
        }
      }
      batch.n = 0;
    };
    // Locals, not members: the byte-wide flag stores below may alias any memory, and would
    // make the compiler reload every pointer at every pair.
    const int *pi = i_.data(), *pj = j_.data(), *atom_i = atom_i_.data(), *atom_j = atom_j_.data();
    const std::uint32_t* types = types_.data();
    char *on = touching_.data(), *ever = touched_.data();
    double* shear_all = shear_.data();
    double* wake = wake_.data();
    char* at_rest = at_rest_.data();
    char* visit = visit_.data();
    const double *x = s.x, *radius = s.radius, *v = s.v, *omega = s.omega, *mass = s.mass;
    const std::size_t xs = s.xstride, rs = s.rstride, vs = s.vstride, ms = s.mstride;
    // A pair's separation (i - j), its square and the two radii, as measured when its wake has
    // passed.
    struct Gap {
      double delta[3], rsq, r_i, r_j;
    };
    const auto measure = [&](int p, Gap& g) __attribute__((always_inline)) {
      const std::size_t i = pi[p], j = pj[p];
      const double *xi = x + i * xs, *xj = x + j * xs;
      for (int a = 0; a < 3; ++a) g.delta[a] = xi[a] - xj[a];
      g.r_i = radius[i * rs], g.r_j = radius[j * rs];
      g.rsq = g.delta[0] * g.delta[0] + g.delta[1] * g.delta[1] + g.delta[2] * g.delta[2];
    };
    const auto touches = [](const Gap& g) __attribute__((always_inline)) {
      const double radsum = g.r_i + g.r_j;
      return g.rsq < radsum * radsum;
    };
    // Pair p found apart: it waits for the motion to close its gap. first_rest: both ends at
    // rest (its first test at rest).
    const auto apart = [&](int p, const Gap& g, bool first_rest) __attribute__((always_inline)) {
      const double radsum = g.r_i + g.r_j;
      if (on[p]) {  // just separated
        if (mode == HistoryMode::reset) {
          double* shear = shear_all + 3 * static_cast<std::size_t>(p);
          shear[0] = shear[1] = shear[2] = 0.0;
        }
        on[p] = 0;
      }
      // tested again once the summed motion can have closed the gap
      wake[p] = travel + (std::sqrt(g.rsq) - radsum) - 1e-9 * radsum;
      if (first_rest) at_rest[p] = kRestApart, visit[p] = kVisitNot;
    };
    // Pair p found touching: it goes into the batch.
    const auto into_batch = [&](int p, const Gap& g, bool first_rest)
        __attribute__((always_inline)) {
      const std::size_t i = pi[p], j = pj[p];
      const double* shear = shear_all + 3 * static_cast<std::size_t>(p);
      const int l = batch.n++;
      lane_pair[l] = p;
      if constexpr (kRest) lane_at_rest[l] = first_rest;
      const int ei = atom_i[p], ej = atom_j[p];  // v, omega: per atom (owned or ghost)
      const std::size_t ai = ei < 0 ? ~ei : ei, aj = ej < 0 ? ~ej : ej;
      const double *vi = v + ai * vs, *vj = v + aj * vs, *wi = omega + ai * vs,
                   *wj = omega + aj * vs;
      for (int a = 0; a < 3; ++a) {
        batch.delta[a][l] = g.delta[a];
        batch.vr[a][l] = vi[a] - vj[a];
        batch.w_i[a][l] = wi[a];
        batch.w_j[a][l] = wj[a];
        batch.shear[a][l] = shear[a];
      }
      batch.r_i[l] = g.r_i;
      batch.r_j[l] = g.r_j;
      batch.m_i[l] = mass[i * ms];
      batch.m_j[l] = mass[j * ms];
      const ContactCoefficients& c = coefficients.at(types[p] >> 16, types[p] & 0xffff);
      batch.Y_eff[l] = c.Y_eff;
      batch.G_eff[l] = c.G_eff;
      batch.beta[l] = c.beta;
      batch.mu[l] = c.mu;
      on[p] = ever[p] = 1;
      ++local_touching;
      if (batch.n == ContactBatch::kSize) flush();
    };
    // Tests pair p (its wake passed), apart or touching.
    const auto test = [&](int p, bool first_rest) __attribute__((always_inline)) {
      ++local_tested;
      Gap g;
      measure(p, g);
      if (touches(g))
        into_batch(p, g, first_rest);
      else
        apart(p, g, first_rest);
    };
#ifdef _OPENMP
    const double loop_start = split ? omp_get_wtime() : 0.0;
#endif
    // (inlined, as test and flush: called out of line, the loop read every local through the
    // closure, reloaded after each byte-wide store; perf had the loop and flush at 32 + 8 % of
    // the serial rain against 31.5 % inlined)
    const auto run = [&](int from, int to) __attribute__((always_inline)) {
      if constexpr (kRest) {
        // As below, with the visit flags: of the pairs visited, those with both ends at rest
        // get their first test at rest (apart and waiting: kept apart without a test), the
        // others are tested when due. Pairs not visited have both ends at rest, outcome kept.
        for (int base = from; base < to; base += 64) {
          const int count = std::min(64, to - base);
          if (count == 64) {  // 64 pairs not visited (most of a bed asleep): nothing to do
            std::uint64_t any = 0;
            for (int word = 0; word < 8; ++word) {
              std::uint64_t flags;
              std::memcpy(&flags, visit + base + 8 * word, sizeof flags);
              any |= flags;
            }
            if (any == 0) continue;
          }
          std::uint64_t due = 0, first = 0;
          for (int k = 0; k < count; ++k) {
            const char flag = visit[base + k];
            const bool waits = wake[base + k] > travel;
            first |= static_cast<std::uint64_t>(flag == kVisitFirstAtRest) << k;
            due |= static_cast<std::uint64_t>((flag != kVisitNot) & !waits) << k;
          }
          for (std::uint64_t todo = due | first; todo != 0; todo &= todo - 1) {
            const int k = __builtin_ctzll(todo);
            const int p = base + k;
            const bool first_rest = first >> k & 1;
            if (due >> k & 1)
              test(p, first_rest);
            else  // apart, and cannot have closed the gap yet: stays apart while at rest
              at_rest[p] = kRestApart, visit[p] = kVisitNot;
          }
        }
      } else {
        Gap gaps[64];  // a block's due pairs, measured
        // 64 pairs at a time: a mask of those whose wake has passed (compares without branches),
        // then those in increasing order (no branch per pair that waits)
        for (int base = from; base < to; base += 64) {
          const int count = std::min(64, to - base);
          std::uint64_t due = 0;
          for (int k = 0; k < count; ++k)
            due |= static_cast<std::uint64_t>(!(wake[base + k] > travel)) << k;
          // the due pairs measured first, then those apart and those touching, each in
          // increasing order (where half the pairs tested touch, a branch per pair on it is
          // mispredicted at random).
          // NOTE: hand runs 2026-12-25 (bench scenes, 2000 steps, history liggghts, 2 pairs
          // alternating with one branch per pair): the rain's contact stage 1.49-1.50 s against
          // 1.82-1.85 s on one thread (loop 5.74-5.77 against 6.13-6.14 s), 0.86 against
          // 1.06-1.07 s on two; the bed's (87 % of its tested pairs touch) 1.18-1.19 against
          // 1.18-1.21 s. The same dumps and energies.
          std::uint64_t touch = 0;
          for (std::uint64_t todo = due; todo != 0; todo &= todo - 1) {
            const int k = __builtin_ctzll(todo);
            measure(base + k, gaps[k]);
            touch |= static_cast<std::uint64_t>(touches(gaps[k])) << k;
          }
          local_tested += __builtin_popcountll(due);
          for (std::uint64_t todo = due & ~touch; todo != 0; todo &= todo - 1) {
            const int k = __builtin_ctzll(todo);
            apart(base + k, gaps[k], false);
          }
          for (std::uint64_t todo = touch; todo != 0; todo &= todo - 1) {
            const int k = __builtin_ctzll(todo);
            into_batch(base + k, gaps[k], false);
          }
        }
      }
    };
    int evaluated = end - begin;
    long stolen = 0;
    if (blocks && split) {
      evaluated = 0;
      StealingRanges::Block block;
      while (steal_.next(me, block)) {
        KeptLists* to = kept;
        if (block.range != me) {
          ++stolen;
          to = &block_kept_[block.index].to;
          to->resize(parts);
          for (std::vector<KeptForce>& list : *to) list.clear();
        }
        if (to != kept_to && batch.n > 0) flush();  // the batch's pairs into their own lists
        kept_to = to;
        direct_to = block.range == me ? direct : nullptr;
        run(block.first, block.last);
        evaluated += block.last - block.first;
      }
    } else {
      run(begin, end);
    }
    if (batch.n > 0) flush();
#ifdef _OPENMP
    if (split) {  // this thread's loop time for the next split (split_pairs)
      loop_time_[me].seconds += omp_get_wtime() - loop_start;
      loop_time_[me].pairs += evaluated;
    }
#endif
    if (kept) {  // each thread adds what was kept for its range of atoms, in pair order
#pragma omp barrier
      const auto add = [&](const std::vector<KeptForce>& list) {
        for (const KeptForce& k : list) {
          const std::size_t a = k.atom;
          for (int c = 0; c < 3; ++c) {
            out.f[3 * a + c] += k.f[c];
            out.torque[3 * a + c] += k.torque[c];
          }
        }
      };
      for (int t = 0; t < parts; ++t) {
        add(kept_[t].to[me]);  // range t's pairs its own thread took, then the blocks others took
        if (blocks && split)
          for (int b = steal_.first_stolen(t); b < steal_.first_block(t + 1); ++b)
            add(block_kept_[b].to[me]);
      }
    }
#pragma omp critical(movbed_overlap)
    {
      stolen_blocks_ += stolen;
      touching += local_touching;
      tested += local_tested;
      if (local_max > max_overlap || (local_max == max_overlap && local_pair >= 0 &&
                                      (max_pair < 0 || local_pair < max_pair))) {
        max_overlap = local_max;
        max_pair = local_pair;
      }
    }
  }
  if constexpr (kRest) finish_rest(s);
  ContactStats stats;
  stats.touching = touching + reused;
  stats.tested = tested;
  stats.reused = reused;
  stats.max_overlap = max_overlap;
  stats.max_overlap_pair = max_pair;
  stats.nonfinite_pair = nonfinite;
  return stats;
}

double PairTable::memory_bytes() const {
  auto bytes = [](const auto& v) { return static_cast<double>(v.capacity() * sizeof(v[0])); };
  return bytes(i_) + bytes(j_) + bytes(atom_i_) + bytes(atom_j_) + bytes(types_) + bytes(shear_) +
         bytes(touching_) + bytes(touched_) + bytes(wake_) + bytes(at_rest_) + bytes(rest_force_) +
         bytes(visit_) + bytes(adjacency_) + bytes(adjacency_start_) + bytes(rest_seen_) +
         bytes(rest_sum_) + bytes(rest_has_) + bytes(dirty_) + bytes(dirty_list_) +
         bytes(end_atom_) + bytes(end_start_) + bytes(end_order_) +
         std::accumulate(kept_.begin(), kept_.end(), 0.0, [&](double sum, const Kept& k) {
           for (const std::vector<KeptForce>& list : k.to) sum += bytes(list);
           return sum;
         });
}

// NOTE: until 2026-12-24 each thread walked every pair and appended to the record lists of its
// own atoms (one std::vector per atom). Hand runs (bench rain, 1000 steps, history liggghts,
// one thread, alternating): the loop outside the fix's stages, where this runs, 0.137-0.193 s
// against 0.195-0.238 s, and the pair rebuild, which looks the records up, 1.22-1.33 s against
// 1.28-1.39 s. Over 2000 steps this took 0.124 s on one thread and 0.097 s on two: each thread
// reads every key of the counting sort (group_by_key).
void PairTable::store_history(const SphereData& s, HistoryMode mode, ContactHistory& history,
                              int threads) const {
  const std::vector<char>& keep = mode == HistoryMode::liggghts ? touched_ : touching_;
  const int npairs = size();
  // entry 2 p + e: end e of pair p (0: i, 1: j), keyed by its atom where that end is owned and
  // the pair carries history; grouped by atom, each atom's entries in pair order
  end_atom_.resize(2 * static_cast<std::size_t>(npairs));
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int p = 0; p < npairs; ++p) {
    const int i = i_[p], j = j_[p];
    end_atom_[2 * static_cast<std::size_t>(p)] = keep[p] && s.is_owned(i) ? s.atom_index(i) : -1;
    end_atom_[2 * static_cast<std::size_t>(p) + 1] =
        keep[p] && s.is_owned(j) ? s.atom_index(j) : -1;
  }
  group_by_key(end_atom_.data(), 2 * npairs, s.atoms(), end_start_, end_order_, threads);
  history.assign(
      s.atoms(), end_start_,
      [&](int k, HistoryRecord& r) {
        const int e = end_order_[k], p = e / 2;
        r.partner = static_cast<int>(s.tag[e % 2 == 0 ? j_[p] : i_[p]]);
        for (int a = 0; a < 3; ++a) r.shear[a] = shear(p)[a];
      },
      threads);
}

}  // namespace movbed::clump
