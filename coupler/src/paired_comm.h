// LIGGGHTS' Comm with the two ghost swaps of each dimension in flight together (the launcher
// installs it; docs/theory/clump_contacts.md, "Ghost swaps in pairs").
#pragma once

#include <vector>

#include "comm.h"

namespace movbed::coupler {

// Comm::forward_comm, the ghost update of every step, runs the swaps one after another: each
// packs, sends and waits before the next begins. Where the two swaps of a dimension go to
// different ranks (two ranks along an axis without periodic images, for one), each rank packs
// while the other waits, then the other way round. Comm::borders draws both swaps of a pair
// (2k, 2k + 1) in one dimension from the same atoms, those present before the pair, so neither
// sends what the other receives: here both are packed and posted at once, and unpacked in
// LIGGGHTS' order. The same values reach the same ghosts (the test runs compare this Comm with
// LIGGGHTS' own to the bit). Everything else is LIGGGHTS' Comm.
class PairedComm : public LAMMPS_NS::Comm {
 public:
  explicit PairedComm(LAMMPS_NS::LAMMPS* instance) : LAMMPS_NS::Comm(instance) {}
  void forward_comm(int dummy = 0) override;

 private:
  std::vector<double> send_[2], recv_[2];
};

// Replaces lmp's Comm, as constructed and before any input, with a PairedComm (the launcher).
void install_paired_comm(LAMMPS_NS::LAMMPS& lmp);

}  // namespace movbed::coupler
