// FSC: the table of candidate sphere pairs of one rank with each pair's contact state (shear
// history, touching flags), the per-step Hertz-Mindlin loop over the table, and the per-sphere
// force sum. The pair loop runs over contiguous ranges of pairs, one per thread. With one
// thread it adds each pair's force and torques straight into the per-atom force and torque;
// with several, a thread adds straight to the spheres of its own range of atoms whose pairs all
// lie in its range of pairs, and keeps the other ends' forces; after the loop each thread adds
// what all threads kept, thread after thread, to its own range of atoms. Either way a sphere
// gets its contributions one by one in increasing pair order: results do not depend on the
// thread count (and no loop writes where another writes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "movbed/clump/contact_history.h"
#include "movbed/clump/contact_law.h"
#include "movbed/clump/thread_range.h"

namespace movbed::clump {

// Views of a rank's per-sphere arrays: either in LIGGGHTS layout (owned spheres first, the
// first n_owned) or in locality order (SortedSpheres: `owned` flags and the `atom` index of each,
// position and radius in one record per sphere). Sphere i's position is x + i*xstride
// (3 values), its radius radius[i*rstride], its mass mass[i*mstride]; its v and omega are
// read where the atom arrays hold them, v + a*vstride and omega + a*vstride with
// a = atom_index(i) (only pairs that touch read them).
struct SphereData {
  const double* x = nullptr;       // m
  const double* v = nullptr;       // m/s, per atom index
  const double* omega = nullptr;   // 1/s, per atom index
  const double* radius = nullptr;  // m
  const double* mass = nullptr;    // kg (rmass: the body mass for clump members)
  int xstride = 3, rstride = 1;    // doubles between consecutive spheres
  int vstride = 3, mstride = 1;
  const int* type = nullptr;             // n, atom types 1..ntypes
  const int* tag = nullptr;              // n, global ids
  const unsigned char* owned = nullptr;  // n, or nullptr: spheres [0, n_owned) are owned
  const int* atom = nullptr;             // n, index into the per-atom history, or nullptr: identity
  // n, or nullptr: nonzero where the sphere is held at rest (an owned sphere of a sleeping
  // clump: its position, velocity and spin do not change while the flag stays set)
  const unsigned char* rest = nullptr;
  long rest_version = 0;  // changes whenever the flags in `rest` change
  int n = 0, n_owned = 0;
  // the atoms of the per-atom arrays (f, torque, v, omega, history), more than n where some
  // atoms are not among the spheres (ghosts out of reach); -1: n
  int n_atoms = -1;
  int atoms() const { return n_atoms < 0 ? n : n_atoms; }
  bool is_owned(int i) const { return owned ? owned[i] != 0 : i < n_owned; }
  const double* x_of(int i) const { return x + static_cast<std::size_t>(i) * xstride; }
  const double* v_of(int i) const { return v + static_cast<std::size_t>(atom_index(i)) * vstride; }
  const double* omega_of(int i) const {
    return omega + static_cast<std::size_t>(atom_index(i)) * vstride;
  }
  double radius_of(int i) const { return radius[static_cast<std::size_t>(i) * rstride]; }
  double mass_of(int i) const { return mass[static_cast<std::size_t>(i) * mstride]; }
  int atom_index(int i) const { return atom ? atom[i] : i; }
};

// Contact coefficients per pair of atom types (1-based, symmetric).
class CoefficientTable {
 public:
  explicit CoefficientTable(int ntypes = 0) : ntypes_(ntypes), c_((ntypes + 1) * (ntypes + 1)) {}
  ContactCoefficients& at(int ti, int tj) { return c_[ti * (ntypes_ + 1) + tj]; }
  const ContactCoefficients& at(int ti, int tj) const { return c_[ti * (ntypes_ + 1) + tj]; }
  int ntypes() const { return ntypes_; }

 private:
  int ntypes_;
  std::vector<ContactCoefficients> c_;
};

// Per-atom force and torque (3 values per atom, N and N m) the pair forces are added to.
// clear: set the n spheres' values to zero first, each thread those of its own range of atoms
// (the range it adds to), instead of a pass over all of them before the call.
struct SphereForces {
  double* f = nullptr;
  double* torque = nullptr;
  bool clear = false;
};

struct ContactStats {
  long touching = 0;          // pairs in contact
  long tested = 0;            // pairs whose distance was computed (the others cannot touch)
  long reused = 0;            // touching pairs at rest whose force was reused (s.rest)
  double max_overlap = 0;     // largest overlap / smaller radius
  int max_overlap_pair = -1;  // the pair with that overlap (lowest index on ties), or -1
  int nonfinite_pair = -1;    // a pair whose force is NaN or infinite, or -1
};

class PairTable {
 public:
  // New table from candidate pairs (i, j interleaved): each pair oriented lower tag first,
  // shear taken from the owned sphere's history record (zero if none). HistoryMode::liggghts
  // restores a record only if the pair touches at the rebuild positions, as stock does.
  // Each pair's atom indices, ownership and types are taken from `s` here: they must not
  // change until the next rebuild (positions, velocities and spins may). Threaded over pairs.
  void rebuild(const std::vector<int>& candidates, const SphereData& s,
               const ContactHistory& history, HistoryMode mode, int threads = 1);

  // Hertz-Mindlin forces of all pairs at the current positions and velocities, added to each
  // owned sphere's force and torque in `out` (at s.atom_index). A pair that does not touch gets
  // zero force; its shear is cleared (HistoryMode::reset) or kept (HistoryMode::liggghts).
  // `moved`: the largest distance any sphere moved since the previous call (kUnknownMotion:
  // not known). A pair found apart by a gap g is not tested again until the spheres' summed
  // motion since then can have closed it (2 x moved per call, added up, reaches g): it cannot
  // touch before, so the forces are those of testing every pair. `threads` OpenMP threads.
  // A pair with both ends held at rest (s.rest) has the force of its first evaluation at rest
  // (zero relative motion: its shear stays) at every later call while both flags stay set; it
  // is not evaluated again, and if apart it is not tested. s.rest is given at every call since
  // the rebuild, or at none.
  ContactStats compute_forces(const SphereData& s, const CoefficientTable& coefficients, double dt,
                              bool update_history, HistoryMode mode, int threads,
                              const SphereForces& out, double moved);
  static constexpr double kUnknownMotion = std::numeric_limits<double>::infinity();

  // Replaces the history records of the owned spheres by the pairs of the table that carry
  // history: those touching at the last force evaluation (HistoryMode::reset), or those that
  // touched at any time since the rebuild (HistoryMode::liggghts: stock keeps such a pair's
  // contact flag and shear after it separates). Each record list in pair order (one counting
  // sort of the pairs' owned ends by atom, on `threads` threads: the same records).
  void store_history(const SphereData& s, HistoryMode mode, ContactHistory& history,
                     int threads = 1) const;

  int size() const { return static_cast<int>(i_.size()); }
  int sphere_i(int p) const { return i_[p]; }
  int sphere_j(int p) const { return j_[p]; }
  const double* shear(int p) const { return &shear_[3 * static_cast<std::size_t>(p)]; }
  bool touching(int p) const { return touching_[p] != 0; }
  double memory_bytes() const;  // capacity of all tables
  // Several threads: the blocks of pairs one thread took from another's range since the table
  // was made (StealingRanges; a diagnostic, results do not depend on it).
  long stolen_blocks() const { return stolen_blocks_; }

 private:
  struct KeptForce {  // one owned end of a touching pair: what it adds to its sphere's sums,
    int atom;         // kept by the pair's thread until the loop ends
    double f[3], torque[3];
  };
  using KeptLists = std::vector<std::vector<KeptForce>>;  // per thread that adds them
  void deposit(int p, const ContactForce& c, const SphereForces& out) const;
  void keep(int p, const ContactForce& c, const int* atom_bounds, KeptLists& to,
            const SphereForces& out, const unsigned char* direct_ends) const;
  void index_direct(int n_atoms, int parts);
  void update_rest(const SphereData& s);
  void mark_dirty(int sphere);
  void sum_dirty(const SphereData& s);
  void finish_rest(const SphereData& s);
  template <bool kRest>
  ContactStats evaluate(const SphereData& s, const CoefficientTable& coefficients, double dt,
                        bool update_history, HistoryMode mode, int threads, const SphereForces& out,
                        double moved);
  std::vector<int> i_, j_;
  // Per pair, from the rebuild (the pair loop reads them in pair order instead of looking them
  // up per sphere): each end's atom index, as ~index (negative) for a ghost, and the two atom
  // types, i's in the upper 16 bits (types below 2^16: a CoefficientTable of 2^16 types would
  // hold 2^32 entries).
  std::vector<int> atom_i_, atom_j_;
  std::vector<std::uint32_t> types_;
  std::vector<double> shear_;   // 3 per pair
  std::vector<char> touching_;  // in contact at the last force evaluation
  std::vector<char> touched_;   // in contact at some evaluation since the rebuild (or restored)
  std::vector<double> wake_;    // a pair apart is tested again once travel_ reaches this
  // Pairs with both ends at rest (s.rest), since their first test at rest: apart, or touching
  // with the force of that test in rest_force_.
  enum : char { kRestNone = 0, kRestTouching = 1, kRestApart = 2 };
  std::vector<char> at_rest_;
  std::vector<ContactForce> rest_force_;
  bool rest_indexed_ = false;  // the members below follow the table (false after a rebuild)
  long rest_version_ = 0;      // of the flags in rest_seen_
  std::vector<int> adjacency_start_, adjacency_;  // each sphere's pairs, increasing
  std::vector<unsigned char> rest_seen_;          // the rest flags at the last call
  // per pair: kVisitNot (both ends at rest and tested at rest: at_rest_ set), kVisit, or
  // kVisitFirstAtRest (both ends at rest since the last flag change, not tested at rest yet)
  enum : char { kVisitNot = 0, kVisit = 1, kVisitFirstAtRest = 2 };
  std::vector<char> visit_;
  std::vector<double> rest_sum_;  // per sphere: f, torque summed over its pairs at rest (owned)
  std::vector<char> rest_has_;    // the sphere has such pairs
  std::vector<char> dirty_;       // its sum is to be recomputed (in dirty_list_)
  std::vector<int> dirty_list_;
  // store_history: the pairs' ends keyed by atom, and grouped (scratch)
  mutable std::vector<int> end_atom_, end_start_, end_order_;
  long rest_touching_ = 0;         // touching pairs at rest (their forces in the sums)
  struct alignas(64) KeptAtRest {  // per thread: pairs found touching at their first test at rest
    std::vector<int> pairs;
  };
  std::vector<KeptAtRest> kept_rest_;
  double travel_ = 0;        // 2 x the largest motion per call, summed since the rebuild
  struct alignas(64) Kept {  // one cache line per thread's list header (no false sharing)
    KeptLists to;            // this thread's pairs' ends, by the thread whose atoms they hit
  };
  std::vector<Kept> kept_;  // several threads: per thread, grow-only
  // Several threads: per pair, bit 0 (i end) and bit 1 (j end) set where the pair's thread adds
  // to that end's sphere itself (an owned sphere of its atom range whose pairs are all in its
  // range of pairs), for direct_parts_ threads and direct_n_ atoms (0: not indexed since the
  // rebuild).
  std::vector<unsigned char> direct_;
  std::vector<char> reached_;  // scratch: per atom, reached by the pairs of another thread
  // the first atom of each thread's range (thread_range over the atoms; threads + 1 entries,
  // the last n) at this call: keep's owner of an end without a division per end
  std::vector<int> atom_bounds_;
  int direct_parts_ = 0, direct_n_ = -1;
  // Several threads: the first pair of each thread's range of pairs (direct_parts_ + 1 entries,
  // the last size()), set with the direct flags. The ranges share the pairs out by each thread's
  // measured seconds per pair since the last indexing (smoothed; 0: not yet timed), so that
  // the threads end their loops together; where they fall changes no result.
  std::vector<int> pair_bounds_;
  std::vector<double> pair_rate_;
  struct alignas(64) LoopTime {  // one cache line per thread
    double seconds = 0;
    long pairs = 0;
  };
  std::vector<LoopTime> loop_time_;
  void split_pairs(int parts);
  // Several threads: the ranges of pair_bounds_ taken in blocks (StealingRanges), and per block
  // the lists of a block taken from another thread's range (every end it adds to; grow-only).
  static constexpr int kStealBlock = 512;
  StealingRanges steal_;
  std::vector<Kept> block_kept_;
  long stolen_blocks_ = 0;
};

}  // namespace movbed::clump
