#include "thread_cores.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace movbed::styles {

int count_cpu_list(const std::string& list) {
  std::istringstream in(list);
  std::string part;
  int count = 0;
  bool any = false;
  while (std::getline(in, part, ',')) {
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.back()))) part.pop_back();
    if (part.empty()) continue;
    int first = -1, last = -1;
    char extra = 0;
    const int read = std::sscanf(part.c_str(), "%d-%d%c", &first, &last, &extra);
    if (read == 1) last = first;
    if ((read != 1 && read != 2) || first < 0 || last < first) return -1;
    count += last - first + 1;
    any = true;
  }
  return any ? count : -1;
}

int quota_cores(long quota, long period) {
  if (quota <= 0 || period <= 0) return 0;
  return static_cast<int>(std::ceil(static_cast<double>(quota) / static_cast<double>(period)));
}

namespace {

// The first line of a file; empty where it cannot be read.
std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

bool readable(const std::string& path) {
  return std::ifstream(path).good();
}

// The fewer of `limit` and `cores` (> 0: a limit; 0: none).
int tighter(int limit, int cores) {
  if (cores <= 0) return limit;
  return limit <= 0 ? cores : std::min(limit, cores);
}

// The CPU quota of the cgroup `dir` under `mount` and of each of its ancestors, the tightest
// (v2: cpu.max "quota period" or "max period"; v1: cpu.cfs_quota_us, -1 for none, over
// cpu.cfs_period_us); 0 where none is set.
int quota_up_from(const std::string& mount, std::string dir, bool v2) {
  int limit = 0;
  for (;;) {
    const std::string at = mount + (dir == "/" ? "" : dir);
    if (v2) {
      std::istringstream max(first_line(at + "/cpu.max"));
      std::string quota;
      long period = 0;
      if (max >> quota >> period && quota != "max")
        limit = tighter(limit, quota_cores(std::atol(quota.c_str()), period));
    } else {
      const std::string quota = first_line(at + "/cpu.cfs_quota_us");
      const std::string period = first_line(at + "/cpu.cfs_period_us");
      if (!quota.empty() && !period.empty())
        limit = tighter(limit, quota_cores(std::atol(quota.c_str()), std::atol(period.c_str())));
    }
    if (dir.empty() || dir == "/") break;
    const std::size_t cut = dir.find_last_of('/');
    dir = cut == 0 || cut == std::string::npos ? "/" : dir.substr(0, cut);
  }
  return limit;
}

}  // namespace

// NOTE: hand run on the 2-core bench machine (cgroup v1 beside an empty v2), 2026-12-25: a
// process put into a new cpu cgroup with cpu.cfs_quota_us 100000 (one core) and threads 2 got
// "threads 2, but a rank may run on only 1 core(s) ... lower threads to 1"; the binary before
// this check printed nothing (its affinity held both cores).
int cgroup_cores(const std::string& root, const std::string& self) {
  std::ifstream in(self);
  std::string line;
  int limit = 0;
  while (std::getline(in, line)) {
    // "hierarchy:controllers:path": v2 "0::/path", v1 "3:cpuset:/path", "1:cpu,cpuacct:/path"
    const std::size_t a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = "," + line.substr(a + 1, b - a - 1) + ",";
    const std::string path = line.substr(b + 1);
    if (controllers == ",,") {  // v2: at the root, or under unified/ where v1 holds the rest
      for (const std::string& mount : {root, root + "/unified"}) {
        if (!readable(mount + "/cgroup.controllers")) continue;
        const std::string at = mount + (path == "/" ? "" : path);
        limit = tighter(limit, count_cpu_list(first_line(at + "/cpuset.cpus.effective")));
        limit = tighter(limit, quota_up_from(mount, path, true));
        break;
      }
      continue;
    }
    const std::string name = line.substr(a + 1, b - a - 1);
    if (controllers.find(",cpuset,") != std::string::npos) {
      const std::string at = root + "/cpuset" + (path == "/" ? "" : path);
      int cpus = count_cpu_list(first_line(at + "/cpuset.effective_cpus"));
      if (cpus <= 0) cpus = count_cpu_list(first_line(at + "/cpuset.cpus"));
      limit = tighter(limit, cpus);
    }
    if (controllers.find(",cpu,") != std::string::npos) {
      for (const std::string& mount : {root + "/" + name, root + "/cpu"}) {
        if (!readable(mount + "/cpu.cfs_period_us")) continue;
        limit = tighter(limit, quota_up_from(mount, path, false));
        break;
      }
    }
  }
  return limit;
}

namespace {

// One node as its ranks see it: their count, the threads they start in all, the cores they may
// run on together (the union of their affinities) and the node's cores (online; both no more
// than their cgroup allows).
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

// The fewest cores any rank of `world` may run on (its CPU affinity, or fewer where its cgroup
// allows fewer: cgroup_limit > 0; `threads` where neither can be read).
int fewest_cores(int threads, MPI_Comm world, int cgroup_limit) {
  int cores = threads;
  cpu_set_t allowed;
  if (affinity(allowed)) cores = CPU_COUNT(&allowed);
  cores = tighter(cgroup_limit, cores);
  int fewest = cores;
  MPI_Allreduce(&cores, &fewest, 1, MPI_INT, MPI_MIN, world);
  return fewest;
}

// The node of `world` with the most threads beyond its cores, every rank starting `threads`.
NodeThreads busiest_node(int threads, MPI_Comm world, int cgroup_limit) {
  MPI_Comm node_comm;
  MPI_Comm_split_type(world, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node_comm);
  cpu_set_t allowed;
  int readable = affinity(allowed) ? 1 : 0, all_readable = 0;
  MPI_Allreduce(&readable, &all_readable, 1, MPI_INT, MPI_MIN, node_comm);
  NodeThreads node;
  MPI_Comm_size(node_comm, &node.ranks);
  // the cores of the node that its ranks' cgroups allow (a container's cpuset and CPU quota)
  const int online = tighter(cgroup_limit, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  MPI_Allreduce(&online, &node.online, 1, MPI_INT, MPI_MAX, node_comm);
  MPI_Allreduce(&threads, &node.threads, 1, MPI_INT, MPI_SUM, node_comm);
  node.cores = node.threads;  // unknown: taken as enough
  if (all_readable) {
    cpu_set_t together;
    MPI_Allreduce(&allowed, &together, static_cast<int>(sizeof allowed), MPI_UNSIGNED_CHAR, MPI_BOR,
                  node_comm);
    node.cores = CPU_COUNT(&together);
  }
  node.cores = std::min(node.cores, node.online);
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
                    "%s: threads %d, but a rank may run on only %d core(s) (its CPU affinity "
                    "and its cgroup's cpuset and CPU quota; mpirun binds every rank to one core "
                    "unless told otherwise): the threads "
                    "share the cores and run slower than fewer would. Give every rank %d cores "
                    "(mpirun --bind-to none, or --map-by slot:PE=%d) or lower threads",
                    who.c_str(), threads, cores, threads, threads);
    else
      std::snprintf(msg, sizeof msg,
                    "%s: threads %d, but a rank may run on only %d core(s) (its CPU affinity "
                    "and its cgroup's cpuset and CPU quota; mpirun binds every rank to one core "
                    "unless told otherwise): the threads "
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
  const int limit = cgroup_cores();
  const int cores = fewest_cores(threads, world, limit);
  return thread_core_warning(who, threads, cores, busiest_node(threads, world, limit));
}

}  // namespace movbed::styles
