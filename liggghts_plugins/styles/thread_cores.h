// The check of every movbed `threads` keyword against the cores the threads may run on: more
// OpenMP threads than the cores of a rank's CPU affinity (mpirun binds every rank to one core
// unless told otherwise), or more threads in all on a node than the cores its ranks may use
// together, make the threads take turns, slower than fewer threads would be.
#pragma once

#include <mpi.h>

#include <string>

namespace movbed::styles {

// The warning for `who` (e.g. "fix multisphere/pgs") with `threads` on this rank of `world`
// (the same on every rank where every rank runs the same threads): a rank whose affinity allows
// fewer cores than threads, or else a node whose ranks start more threads in all than the cores
// they may run on together (the union of their affinities); empty if neither, and where no rank
// runs more than one thread. Collective: every rank of `world` calls it.
std::string check_thread_cores(const std::string& who, int threads, MPI_Comm world);

}  // namespace movbed::styles
