// bench/dem_vs_stock/cross_core.cpp: what moving data between two cores costs on this machine,
// the limit of threads that share arrays (docs/theory/clump_contacts.md, "Performance and its
// limit"). Three numbers, each the median of several trials, printed as one line for report.py:
//  - round trip: core A sets a flag, core B sees it and clears it, A sees that (one cache line
//    moving there and back);
//  - reading lines last written by the other core against lines this core wrote itself
//    (8 MB, one double per 64-byte line in a scattered order), in ns per line;
//  - reading memory in sequence (256 MB per core, far beyond the caches) on core A alone and
//    on both cores at once, each its own array, in GB/s: what two threads can draw from memory
//    together against one (a part of a step bound by memory gains nothing from a second core
//    where the two at once draw no more than one).
// Usage: cross_core CORE_A CORE_B   (build: g++ -O2 -pthread cross_core.cpp)
// NOTE: hand runs on the bench machine, 2026-12-24. The sequential read gave 17-31 GB/s on one
// core and 25-42 GB/s on both at once in a quiet hour (1.3-1.6x), and 10-19 GB/s on one core
// and 15-26 GB/s on both in a busy one (once less on both than on one). In the quiet hour two
// serial runs of the bench's rain (1000 steps, history liggghts, one per core, taskset) took
// 2.8-3.3 and 3.6-4.0 s at once against 2.7-3.2 s alone, and a compute loop in registers lost
// nothing to a second copy: the cores are separate, their caches and memory shared. In the busy
// hour the serial rain's contact stage (1000 steps) took 2.2 and 2.4 s, best and median of 6
// runs alternating with 2 threads, against 0.77 and 1.2 s on 2 threads (0.93 against 0.43 s in
// a quieter moment), and a serial run was faster with a compute loop busy on the other core
// (3.8 against 4.5-5.1 s): contention from outside falls more on a serial run than on one that
// keeps both cores.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

void pin(int core) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0) {
    std::fprintf(stderr, "cross_core: cannot pin a thread to core %d\n", core);
    std::exit(1);
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

alignas(64) std::atomic<int> flag{0};

double round_trip_ns(int a, int b) {
  const int n = 200000;
  flag.store(0);
  std::thread other([&] {
    pin(b);
    for (int k = 0; k < n; ++k) {
      while (flag.load(std::memory_order_acquire) != 1) {
      }
      flag.store(0, std::memory_order_release);
    }
  });
  pin(a);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    flag.store(1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 0) {
    }
  }
  const double t = seconds_since(start);
  other.join();
  return 1e9 * t / n;
}

// ns per line for core `reader` reading lines that core `writer` wrote just before.
double read_ns(int writer, int reader, std::vector<double>& data, const std::vector<int>& order,
               int trial) {
  std::thread w([&] {
    pin(writer);
    for (std::size_t k = 0; k < data.size(); ++k) data[k] = 0.5 * static_cast<double>(k) + trial;
  });
  w.join();
  double sum = 0.0, t = 0.0;
  std::thread r([&] {
    pin(reader);
    const auto start = std::chrono::steady_clock::now();
    for (const int line : order) sum += data[8 * static_cast<std::size_t>(line)];
    t = seconds_since(start);
  });
  r.join();
  if (sum < 0) std::printf("%g\n", sum);  // keeps the loop
  return 1e9 * t / static_cast<double>(order.size());
}

// Seconds for core `core` to read `data` in sequence (a sum the compiler cannot drop).
double stream_seconds(int core, const std::vector<double>& data, double& sum) {
  pin(core);
  const auto start = std::chrono::steady_clock::now();
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (std::size_t k = 0; k + 3 < data.size(); k += 4) {
    s0 += data[k];
    s1 += data[k + 1];
    s2 += data[k + 2];
    s3 += data[k + 3];
  }
  const double t = seconds_since(start);
  sum = s0 + s1 + s2 + s3;
  return t;
}

// GB/s drawn from memory by core a alone (alone) and by cores a and b at once (both: the
// bytes of both over the slower one's time).
void stream_gbs(int a, int b, const std::vector<double>& mine, const std::vector<double>& theirs,
                double& alone, double& both) {
  const double bytes = 8.0 * static_cast<double>(mine.size());
  double sum_a = 0.0, sum_b = 0.0, t_a = 0.0, t_b = 0.0;
  std::thread solo([&] { t_a = stream_seconds(a, mine, sum_a); });
  solo.join();
  alone = bytes / t_a / 1e9;
  std::thread ta([&] { t_a = stream_seconds(a, mine, sum_a); });
  std::thread tb([&] { t_b = stream_seconds(b, theirs, sum_b); });
  ta.join();
  tb.join();
  both = 2.0 * bytes / std::max(t_a, t_b) / 1e9;
  if (sum_a + sum_b < 0) std::printf("%g\n", sum_a + sum_b);  // keeps the loops
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: cross_core CORE_A CORE_B\n");
    return 1;
  }
  const int a = std::atoi(argv[1]), b = std::atoi(argv[2]);
  const std::size_t lines = (8u << 20) / 64;
  std::vector<double> data(8 * lines);
  std::vector<int> order(lines);
  for (std::size_t k = 0; k < lines; ++k) order[k] = static_cast<int>((k * 7919) % lines);
  std::vector<double> trip, own, other;
  for (int trial = 0; trial < 5; ++trial) {
    trip.push_back(round_trip_ns(a, b));
    own.push_back(read_ns(a, a, data, order, trial));
    other.push_back(read_ns(b, a, data, order, trial));
  }
  std::vector<double> mine((256u << 20) / 8, 1.0), theirs(mine.size(), 2.0), alone, both;
  for (int trial = 0; trial < 3; ++trial) {
    double one = 0.0, two = 0.0;
    stream_gbs(a, b, mine, theirs, one, two);
    alone.push_back(one);
    both.push_back(two);
  }
  std::printf(
      "cross_core: cores %d and %d: round trip %.0f ns; reading lines written by the "
      "same core %.1f ns per line, by the other core %.1f ns per line; reading memory in "
      "sequence %.1f GB/s on one core, %.1f GB/s on both at once\n",
      a, b, median(trip), median(own), median(other), median(alone), median(both));
  return 0;
}
