// The spheres of one rank copied into locality order (SortedGrid::locality_order()), so that
// the pair loop reads neighbouring spheres from neighbouring memory: per sphere one 32-byte
// record of position and radius (all the distance test of every candidate pair reads) and one
// 64-byte record of velocity, mass and spin (read only for pairs that touch). Constant
// properties are copied at each rebuild, positions and velocities gathered at each step; the
// pair forces go back to the per-atom arrays through atom_index (PairTable::compute_forces).
#pragma once

#include <vector>

#include "movbed/clump/pair_table.h"

namespace movbed::clump {

class SortedSpheres {
 public:
  // At a rebuild: order[k] = atom index of sorted sphere k; atoms [0, n_owned) are owned.
  void reorder(const std::vector<int>& order, const double* radius, const double* mass,
               const int* type, const int* tag, int n_owned);
  // Every step: current x, v, omega (3 per atom, atom order) into sorted order. Returns the
  // largest distance a sphere moved since the previous gather (since the reorder: from 0).
  double gather(const double* x, const double* v, const double* omega, int threads);
  SphereData view() const;
  int size() const { return static_cast<int>(atom_.size()); }

 private:
  // Records: position x[3], radius; motion v[3], mass, omega[3], unused.
  static constexpr int kPosition = 4, kMotion = 8;
  std::vector<int> atom_, type_, tag_;
  std::vector<unsigned char> owned_;
  std::vector<double> position_, motion_;  // storage; records start at a cache line:
  double* position_base_ = nullptr;        // position_ from its first 64-byte boundary
  double* motion_base_ = nullptr;
};

}  // namespace movbed::clump
