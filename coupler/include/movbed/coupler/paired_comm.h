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
//
// A caller that knows which ghosts are read until the next rebuild (fix multisphere/pgs: those
// of its candidate pairs and the ghost images of its clumps) may restrict the ghost update to
// them: restrict_forward takes, per swap, the atoms this rank packs and the ghosts it unpacks
// into (the caller's plan: the ghosts read, those that relay them, and what each sender packs
// for them), and forward_comm then sends only those, with LIGGGHTS' own pack and unpack per atom
// (the same values in the same ghosts; the others keep what borders() gave them). exchange()
// and borders() end the restriction.
class PairedComm : public LAMMPS_NS::Comm {
 public:
  explicit PairedComm(LAMMPS_NS::LAMMPS* instance) : LAMMPS_NS::Comm(instance) {}
  void forward_comm(int dummy = 0) override;
  void exchange() override;
  void borders() override;

  // send[s], recv[s]: per swap, the atoms packed (in sendlist order) and the ghosts unpacked
  // into (in order, in the swap's range). Returns the ghosts of this rank kept current, or -1
  // where it cannot restrict (a wedge domain: every ghost).
  int restrict_forward(std::vector<std::vector<int>> send, std::vector<std::vector<int>> recv);
  void unrestrict_forward() { restricted_ = false; }
  bool forward_restricted() const { return restricted_; }

 private:
  void forward_restricted_swaps();

  std::vector<double> send_[2], recv_[2];
  bool restricted_ = false;
  // per swap: the atoms this rank packs (in sendlist order), and the ghosts it unpacks into
  std::vector<std::vector<int>> restricted_send_, restricted_recv_;
};

// Replaces lmp's Comm, as constructed and before any input, with a PairedComm (the launcher).
void install_paired_comm(LAMMPS_NS::LAMMPS& lmp);

}  // namespace movbed::coupler
