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
// The cores (a rank's and its node's) are also those that the process's cgroup allows: a
// container started with a cpuset or a CPU quota (docker --cpus) may show every core of the
// host in its affinity and sysconf, yet run only as many threads at once as the quota allows.
std::string check_thread_cores(const std::string& who, int threads, MPI_Comm world);

// The cores the cgroup of this process allows it, the fewer of its cpuset's CPUs and its CPU
// quota rounded up (the quota of its cgroup and of each ancestor): cgroup v2
// (cpuset.cpus.effective, cpu.max) at `root` or, in the hybrid layout, `root`/unified, and cgroup
// v1 (cpuset/.../cpuset.effective_cpus or cpuset.cpus, cpu/.../cpu.cfs_quota_us over
// cpu.cfs_period_us), the paths from `self` (/proc/self/cgroup); 0 where none limits it or none
// can be read.
int cgroup_cores(const std::string& root = "/sys/fs/cgroup",
                 const std::string& self = "/proc/self/cgroup");
// The CPUs of a Linux CPU list ("0-3,8,10-11" holds 7); -1 where `list` is not one.
int count_cpu_list(const std::string& list);
// The cores that a CPU quota of `quota` per `period` gives, rounded up (150000 per 100000: 2); 0
// where it sets no limit (quota or period <= 0: cgroup v1's -1).
int quota_cores(long quota, long period);

}  // namespace movbed::styles
