#include "thread_cores.h"

#include <sched.h>

#include <cstdio>

namespace movbed::styles {

int fewest_cores(int threads, MPI_Comm world) {
  int cores = threads;
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) cores = CPU_COUNT(&allowed);
  int fewest = cores;
  MPI_Allreduce(&cores, &fewest, 1, MPI_INT, MPI_MIN, world);
  return fewest;
}

std::string thread_core_warning(const std::string& who, int threads, int cores) {
  if (threads <= cores) return "";
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "%s: threads %d, but a rank may run on only %d core(s) (its CPU affinity; "
                "mpirun binds every rank to one core unless told otherwise): the threads share "
                "the cores and run slower than fewer would. Give every rank %d cores (mpirun "
                "--bind-to none, or --map-by slot:PE=%d) or lower threads",
                who.c_str(), threads, cores, threads, threads);
  return msg;
}

}  // namespace movbed::styles
