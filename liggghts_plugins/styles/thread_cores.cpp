#include "thread_cores.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace movbed::styles {

namespace {

// One node as its ranks see it: their count, the threads they start in all, the cores they may
// run on together (the union of their affinities) and the node's cores (online).
struct NodeThreads {
  int ranks = 1;
  int threads = 1;
  int cores = 1;
  int online = 1;
};

// This process's CPU affinity; false where it cannot be read.
bool affinity(cpu_set_t& allowed) {
  CPU_ZERO(&allowed);
  return sched_getaffinity(0, sizeof allowed, &allowed) == 0;
}

// The fewest cores any rank of `world` may run on (its CPU affinity; `threads` where the
// affinity cannot be read).
int fewest_cores(int threads, MPI_Comm world) {
  int cores = threads;
  cpu_set_t allowed;
  if (affinity(allowed)) cores = CPU_COUNT(&allowed);
  int fewest = cores;
  MPI_Allreduce(&cores, &fewest, 1, MPI_INT, MPI_MIN, world);
  return fewest;
}

// The node of `world` with the most threads beyond its cores, every rank starting `threads`.
NodeThreads busiest_node(int threads, MPI_Comm world) {
  MPI_Comm node_comm;
  MPI_Comm_split_type(world, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node_comm);
  cpu_set_t allowed;
  int readable = affinity(allowed) ? 1 : 0, all_readable = 0;
  MPI_Allreduce(&readable, &all_readable, 1, MPI_INT, MPI_MIN, node_comm);
  NodeThreads node;
  MPI_Comm_size(node_comm, &node.ranks);
  const int online = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  MPI_Allreduce(&online, &node.online, 1, MPI_INT, MPI_MAX, node_comm);
  MPI_Allreduce(&threads, &node.threads, 1, MPI_INT, MPI_SUM, node_comm);
  node.cores = node.threads;  // unknown: taken as enough
  if (all_readable) {
    cpu_set_t together;
    MPI_Allreduce(&allowed, &together, static_cast<int>(sizeof allowed), MPI_UNSIGNED_CHAR, MPI_BOR,
                  node_comm);
    node.cores = CPU_COUNT(&together);
  }
  MPI_Comm_free(&node_comm);
  // the node with the most threads beyond its cores, told by its lowest world rank
  int me = 0;
  MPI_Comm_rank(world, &me);
  struct {
    int excess;
    int rank;
  } mine{node.threads - node.cores, me}, worst{0, 0};
  MPI_Allreduce(&mine, &worst, 1, MPI_2INT, MPI_MAXLOC, world);
  int values[4] = {node.ranks, node.threads, node.cores, node.online};
  MPI_Bcast(values, 4, MPI_INT, worst.rank, world);
  return {values[0], values[1], values[2], values[3]};
}

std::string thread_core_warning(const std::string& who, int threads, int cores,
                                const NodeThreads& node) {
  char msg[768];
  // the most threads per rank the node's cores allow its ranks
  const int fit = std::max(1, std::max(node.online, node.cores) / node.ranks);
  if (threads > cores) {
    if (fit >= threads)
      std::snprintf(msg, sizeof msg,
                    "%s: threads %d, but a rank may run on only %d core(s) (its CPU affinity; "
                    "mpirun binds every rank to one core unless told otherwise): the threads "
                    "share the cores and run slower than fewer would. Give every rank %d cores "
                    "(mpirun --bind-to none, or --map-by slot:PE=%d) or lower threads",
                    who.c_str(), threads, cores, threads, threads);
    else
      std::snprintf(msg, sizeof msg,
                    "%s: threads %d, but a rank may run on only %d core(s) (its CPU affinity; "
                    "mpirun binds every rank to one core unless told otherwise): the threads "
                    "share the cores and run slower than fewer would. The node has %d core(s) "
                    "for its %d rank(s): lower threads to %d, or run fewer ranks per node",
                    who.c_str(), threads, cores, std::max(node.online, node.cores), node.ranks,
                    fit);
    return msg;
  }
  if (node.threads > node.cores) {
    // NOTE: hand run, cases/packing (0.3 s, 8,571 steps) on the 2-core machine, mpirun -np 2
    // --bind-to none, 2026-12-25: 467.6 s with threads 2 against 2.62 s with threads 1 (the
    // same spheres to the last bit). Each rank's OpenMP runtime sees as many cores as its own
    // threads and keeps them spinning at every barrier while the thread they wait for is off
    // its core; with threads 3 on one rank (more threads than the rank's cores, where the
    // runtime spins less) 5.7 s against 2.5 s.
    std::snprintf(msg, sizeof msg,
                  "%s: threads %d on each of the %d ranks of a node make %d threads, but those "
                  "ranks may run on only %d core(s) together: the threads take turns on the "
                  "cores, and at every step each waits for threads that are not running (many "
                  "times slower than threads 1). Lower threads to %d, or run fewer ranks per "
                  "node",
                  who.c_str(), threads, node.ranks, node.threads, node.cores,
                  std::max(1, node.cores / node.ranks));
    return msg;
  }
  return "";
}

}  // namespace

std::string check_thread_cores(const std::string& who, int threads, MPI_Comm world) {
  int most = threads;  // every rank takes the same branch, whatever its own threads
  MPI_Allreduce(&threads, &most, 1, MPI_INT, MPI_MAX, world);
  if (most < 2) return "";
  const int cores = fewest_cores(threads, world);
  return thread_core_warning(who, threads, cores, busiest_node(threads, world));
}

}  // namespace movbed::styles
