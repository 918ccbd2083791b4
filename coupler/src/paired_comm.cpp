#include "paired_comm.h"

#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>

#include "atom.h"
#include "atom_vec.h"
#include "lammps.h"

namespace movbed::coupler {

void PairedComm::forward_comm(int dummy) {
  if (dw_ != nullptr) {  // a wedge domain skips swaps in borders(): keep LIGGGHTS' order
    LAMMPS_NS::Comm::forward_comm(dummy);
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
