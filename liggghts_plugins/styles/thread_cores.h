// The check of every movbed `threads` keyword against the cores a rank may run on: more OpenMP
// threads than the cores of a rank's CPU affinity (mpirun binds every rank to one core unless
// told otherwise) make the threads take turns, slower than fewer threads would be.
#pragma once

#include <mpi.h>

#include <string>

namespace movbed::styles {

// The fewest cores any rank of `world` may run on (its CPU affinity; `threads` where the
// affinity cannot be read).
int fewest_cores(int threads, MPI_Comm world);

// The warning for `who` (e.g. "fix multisphere/pgs") when `threads` exceeds `cores`; empty if not.
std::string thread_core_warning(const std::string& who, int threads, int cores);

}  // namespace movbed::styles
