// The cores a process's cgroup allows (movbed::styles::cgroup_cores), which the check of every
// movbed `threads` keyword takes with the CPU affinity: cgroup v2 and v1 trees written into a
// temporary folder (a container's cpuset and CPU quota, the quota of an ancestor), the CPU list
// and quota arithmetic, and no limit where nothing can be read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "styles/thread_cores.h"

namespace movbed::testing {
namespace {

namespace fs = std::filesystem;

class CgroupTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("movbed_cgroup_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  // writes `text` to root/relative, making its folders
  void write(const std::string& relative, const std::string& text) const {
    const fs::path path = root_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text << "\n";
  }
  int cores() const {
    return styles::cgroup_cores((root_ / "sys").string(), (root_ / "self").string());
  }
  fs::path root_;
};

TEST(CpuList, CountsRangesAndSingles) {
  EXPECT_EQ(styles::count_cpu_list("0-3,8,10-11"), 7);
  EXPECT_EQ(styles::count_cpu_list("5"), 1);
  EXPECT_EQ(styles::count_cpu_list("0-1\n"), 2);
  EXPECT_EQ(styles::count_cpu_list(""), -1);
  EXPECT_EQ(styles::count_cpu_list("max"), -1);
  EXPECT_EQ(styles::count_cpu_list("3-1"), -1);
}

TEST(CpuQuota, RoundsUpAndNoLimit) {
  EXPECT_EQ(styles::quota_cores(200000, 100000), 2);
  EXPECT_EQ(styles::quota_cores(150000, 100000), 2);
  EXPECT_EQ(styles::quota_cores(50000, 100000), 1);
  EXPECT_EQ(styles::quota_cores(-1, 100000), 0);
  EXPECT_EQ(styles::quota_cores(100000, 0), 0);
}

TEST_F(CgroupTree, V2QuotaOfAnAncestorAndCpuset) {
  write("self", "0::/pod/box");
  write("sys/cgroup.controllers", "cpuset cpu io memory");
  write("sys/pod/box/cpuset.cpus.effective", "0-7");
  write("sys/pod/box/cpu.max", "max 100000");
  write("sys/pod/cpu.max", "250000 100000");
  EXPECT_EQ(cores(), 3);  // the pod's 2.5 cores, rounded up, of the 8 CPUs
  write("sys/pod/box/cpuset.cpus.effective", "4-5");
  EXPECT_EQ(cores(), 2);  // the cpuset is tighter
}

TEST_F(CgroupTree, V2NoLimitAtTheRoot) {
  write("self", "0::/");
  write("sys/cgroup.controllers", "cpuset cpu");
  write("sys/cpu.max", "max 100000");
  EXPECT_EQ(cores(), 0);
}

TEST_F(CgroupTree, V1CpusetAndQuotaHybridLayout) {
  write("self", "12:cpuset:/job\n4:cpu,cpuacct:/job\n0::/");
  write("sys/unified/cgroup.controllers", "");
  write("sys/cpuset/job/cpuset.effective_cpus", "0-5");
  write("sys/cpu,cpuacct/cpu.cfs_period_us", "100000");
  write("sys/cpu,cpuacct/job/cpu.cfs_quota_us", "300000");
  write("sys/cpu,cpuacct/job/cpu.cfs_period_us", "100000");
  EXPECT_EQ(cores(), 3);
  write("sys/cpu,cpuacct/job/cpu.cfs_quota_us", "-1");
  EXPECT_EQ(cores(), 6);  // no quota: the cpuset's CPUs
}

TEST_F(CgroupTree, NothingReadableIsNoLimit) {
  EXPECT_EQ(cores(), 0);  // no /proc/self/cgroup
  write("self", "0::/gone");
  EXPECT_EQ(cores(), 0);  // no cgroup tree
}

}  // namespace
}  // namespace movbed::testing
