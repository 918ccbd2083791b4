// The spheres of one rank copied into locality order (SortedGrid::locality_order()), so that
// the pair loop reads neighbouring spheres from neighbouring memory: per sphere one 32-byte
// record of position and radius (all the distance test of every candidate pair reads).
// Constant properties are copied at each rebuild, positions gathered at each step; velocity and
// spin, which only touching pairs read, stay in the per-atom arrays (view), and the pair forces
// go back to them through atom_index (PairTable::compute_forces).
// NOTE: velocity and spin were gathered too, into a 64-byte record per sphere, until measured
// against reading them per atom (bench scenes, 1000 steps, one pinned core, 3 alternating
// pairs): 1.80-1.85 s against 1.74-1.81 s on the bed, 4.33-4.36 s against 4.23-4.25 s raining;
// at 2 threads within the noise. Writing the owned spheres' records from the clump placement
// instead of gathering them (an experiment, 2026-12-24, bench bed, 2000 steps, 1 thread: the
// gather 0.133 -> 0.004 s, the placement 0.342 -> 0.60-0.65 s, the loop 2.92 -> 3.08-3.15 s;
// 2 threads 2.03 -> 2.23-2.26 s) was slower: the placement goes in atom order, and its
// writes into this order are scattered, where the gather writes in sequence.
#pragma once

#include <vector>

#include "movbed/clump/pair_table.h"

namespace movbed::clump {

class SortedSpheres {
 public:
  // At a rebuild: order[k] = atom index of sorted sphere k; atoms [0, n_owned) are owned, and
  // there are n_atoms (the per-atom arrays' length; some of them may be left out of order).
  void reorder(const std::vector<int>& order, const double* radius, const double* mass,
               const int* type, const int* tag, int n_owned, int n_atoms, int threads = 1);
  // Every step: current positions (3 per atom, atom order) into sorted order. Returns the
  // largest distance a sphere moved since the previous gather (since the reorder: from 0).
  double gather(const double* x, int threads);
  // The spheres in sorted order, with v and omega read from the per-atom arrays given
  // (3 per atom; nullptr where the caller reads neither).
  SphereData view(const double* v = nullptr, const double* omega = nullptr) const;
  int size() const { return static_cast<int>(atom_.size()); }
  int atoms() const { return n_atoms_; }  // the atoms at the last reorder

 private:
  // Records: position x[3], radius.
  static constexpr int kPosition = 4;
  std::vector<int> atom_, type_, tag_;
  int n_atoms_ = 0;
  std::vector<unsigned char> owned_;
  std::vector<double> mass_;
  std::vector<double> position_;     // storage; records start at a cache line:
  double* position_base_ = nullptr;  // position_ from its first 64-byte boundary
};

}  // namespace movbed::clump
