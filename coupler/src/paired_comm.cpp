#include "movbed/coupler/paired_comm.h"

#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <utility>

#include "atom.h"
#include "atom_vec.h"
#include "error.h"
#include "lammps.h"

namespace movbed::coupler {

void PairedComm::exchange() {
  restricted_ = false;  // the ghosts are dropped
  LAMMPS_NS::Comm::exchange();
}

void PairedComm::borders() {
  restricted_ = false;  // new ghosts, new swaps
  LAMMPS_NS::Comm::borders();
}

int PairedComm::restrict_forward(std::vector<std::vector<int>> send,
                                 std::vector<std::vector<int>> recv) {
  restricted_ = false;
  if (dw_ != nullptr) return -1;
  if (static_cast<int>(send.size()) != nswap || static_cast<int>(recv.size()) != nswap)
    error->one(FLERR, "movbed PairedComm: internal error: a ghost plan for other swaps");
  int kept = 0;
  for (int s = 0; s < nswap; ++s) {
    for (const int j : recv[s])
      if (j < firstrecv[s] || j >= firstrecv[s] + recvnum[s])
        error->one(FLERR,
                   "movbed PairedComm: internal error: a ghost plan names a ghost "
                   "outside its swap");
    kept += static_cast<int>(recv[s].size());
  }
  restricted_send_ = std::move(send);
  restricted_recv_ = std::move(recv);
  restricted_ = true;
  return kept;
}

// forward_comm with the restriction: the planned entries of each swap, the two swaps of a
// dimension in flight together as below, each ghost unpacked by LIGGGHTS' own unpack of one atom.
void PairedComm::forward_restricted_swaps() {
  LAMMPS_NS::AtomVec* avec = atom->avec;
  const bool vel = ghost_velocity != 0;
  const int per_atom = avec->size_forward + (vel ? avec->size_velocity : 0);
  const auto pack = [&](int s, double* buffer) {
    const int n = static_cast<int>(restricted_send_[s].size());
    const int m =
        vel ? avec->pack_comm_vel(n, restricted_send_[s].data(), buffer, pbc_flag[s], pbc[s])
            : avec->pack_comm(n, restricted_send_[s].data(), buffer, pbc_flag[s], pbc[s]);
    if (m != n * per_atom)
      error->one(FLERR, "movbed PairedComm: internal error: unexpected ghost record size");
  };
  for (int first = 0; first < nswap; first += 2) {
    const int count = std::min(2, nswap - first);
    MPI_Request requests[4];
    int pending = 0;
    for (int k = 0; k < count; ++k) {
      const int s = first + k;
      const std::size_t n = restricted_recv_[s].size();
      if (sendproc[s] == me || n == 0) continue;
      recv_[k].resize(n * per_atom);
      MPI_Irecv(recv_[k].data(), static_cast<int>(recv_[k].size()), MPI_DOUBLE, recvproc[s], k,
                world, &requests[pending++]);
    }
    for (int k = 0; k < count; ++k) {
      const int s = first + k;
      const std::size_t n = restricted_send_[s].size();
      if (sendproc[s] == me || n == 0) continue;
      send_[k].resize(n * per_atom + bufextra);
      pack(s, send_[k].data());
      MPI_Isend(send_[k].data(), static_cast<int>(n * per_atom), MPI_DOUBLE, sendproc[s], k, world,
                &requests[pending++]);
    }
    MPI_Waitall(pending, requests, MPI_STATUSES_IGNORE);
    for (int k = 0; k < count; ++k) {  // in LIGGGHTS' swap order
      const int s = first + k;
      double* from = recv_[k].data();
      if (sendproc[s] == me) {
        send_[k].resize(restricted_send_[s].size() * per_atom + bufextra);
        pack(s, send_[k].data());
        from = send_[k].data();
      }
      for (const int j : restricted_recv_[s]) {
        if (vel)
          avec->unpack_comm_vel(1, j, from);
        else
          avec->unpack_comm(1, j, from);
        from += per_atom;
      }
    }
  }
}

void PairedComm::forward_comm(int dummy) {
  if (dw_ != nullptr) {  // a wedge domain skips swaps in borders(): keep LIGGGHTS' order
    LAMMPS_NS::Comm::forward_comm(dummy);
    return;
  }
  if (restricted_) {
    forward_restricted_swaps();
    return;
  }
  LAMMPS_NS::AtomVec* avec = atom->avec;
  // what LIGGGHTS' forward_comm packs: x only straight into the ghosts' x, or x, v and omega
  const auto pack = [&](int s, double* buffer) {
    return ghost_velocity && !comm_x_only
               ? avec->pack_comm_vel(sendnum[s], sendlist[s], buffer, pbc_flag[s], pbc[s])
               : avec->pack_comm(sendnum[s], sendlist[s], buffer, pbc_flag[s], pbc[s]);
  };
  const auto unpack = [&](int s, double* buffer) {
    if (ghost_velocity)
      avec->unpack_comm_vel(recvnum[s], firstrecv[s], buffer);
    else
      avec->unpack_comm(recvnum[s], firstrecv[s], buffer);
  };
  for (int first = 0; first < nswap; first += 2) {
    const int count = std::min(2, nswap - first);
    MPI_Request requests[4];
    int pending = 0;
    for (int k = 0; k < count; ++k) {  // the receives first, as LIGGGHTS posts them
      const int s = first + k;
      if (sendproc[s] == me || size_forward_recv[s] == 0) continue;
      double* into = nullptr;
      if (comm_x_only) {
        into = atom->x[firstrecv[s]];
      } else {
        recv_[k].resize(size_forward_recv[s]);
        into = recv_[k].data();
      }
      MPI_Irecv(into, size_forward_recv[s], MPI_DOUBLE, recvproc[s], k, world,
                &requests[pending++]);
    }
    for (int k = 0; k < count; ++k) {
      const int s = first + k;
      if (sendproc[s] == me) continue;
      send_[k].resize(static_cast<std::size_t>(sendnum[s]) * maxforward + bufextra);
      const int n = pack(s, send_[k].data());
      if (n > 0)
        MPI_Isend(send_[k].data(), n, MPI_DOUBLE, sendproc[s], k, world, &requests[pending++]);
    }
    MPI_Waitall(pending, requests, MPI_STATUSES_IGNORE);
    for (int k = 0; k < count; ++k) {  // in LIGGGHTS' swap order
      const int s = first + k;
      if (sendproc[s] != me) {
        if (!comm_x_only) unpack(s, recv_[k].data());
      } else if (comm_x_only) {
        if (sendnum[s] > 0) pack(s, atom->x[firstrecv[s]]);
      } else {
        send_[k].resize(static_cast<std::size_t>(sendnum[s]) * maxforward + bufextra);
        pack(s, send_[k].data());
        unpack(s, send_[k].data());
      }
    }
  }
}

void install_paired_comm(LAMMPS_NS::LAMMPS& lmp) {
  // the new Comm's constructor would print its OpenMP line and warning a second time
  FILE* screen = lmp.screen;
  FILE* logfile = lmp.logfile;
  lmp.screen = lmp.logfile = nullptr;
  auto* paired = new PairedComm(&lmp);
  lmp.screen = screen;
  lmp.logfile = logfile;
  paired->nthreads = lmp.comm->nthreads;  // as set by the command line (-sf omp, package omp)
  delete lmp.comm;
  lmp.comm = paired;
}

}  // namespace movbed::coupler
