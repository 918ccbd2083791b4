// The share of a loop of n items that the calling OpenMP thread takes inside a parallel region:
// a contiguous range, the ranges in thread order (as schedule(static) gives them, but written
// out, because some loops rely on that order). Outside a region, or without OpenMP: [0, n).
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace movbed::clump {

inline std::pair<int, int> thread_range(int n) {
  int parts = 1, me = 0;
#ifdef _OPENMP
  parts = omp_get_num_threads(), me = omp_get_thread_num();
#endif
  return {static_cast<int>(static_cast<long>(n) * me / parts),
          static_cast<int>(static_cast<long>(n) * (me + 1) / parts)};
}

// The calling thread's number in its team, and the team's size (0 and 1 outside a parallel
// region or without OpenMP).
inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// The thread whose thread_range(n) holds item (0 <= item < n) in a team of `parts`: the t with
// n t / parts <= item < n (t + 1) / parts (integer division).
inline int thread_of(int item, int n, int parts) {
  return static_cast<int>(((static_cast<long>(item) + 1) * parts - 1) / n);
}

// The first item of each thread's range when `total` items are shared out in thread order by
// measured cost: thread t's share is proportional to 1 / rate[t] (its seconds per item); equal
// shares until every thread has a rate (> 0). bounds gets rate.size() + 1 entries, from 0 to
// total, non-decreasing.
template <class Int>
void split_by_rate(const std::vector<double>& rate, Int total, std::vector<Int>& bounds) {
  const int parts = static_cast<int>(rate.size());
  const bool measured = std::all_of(rate.begin(), rate.end(), [](double r) { return r > 0.0; });
  double speed = 0.0;
  for (int t = 0; t < parts && measured; ++t) speed += 1.0 / rate[t];
  bounds.assign(parts + 1, total);
  double before = 0.0;
  for (int t = 0; t < parts; ++t) {
    bounds[t] = measured
                    ? static_cast<Int>(std::lround(static_cast<double>(total) * (before / speed)))
                    : static_cast<Int>(static_cast<long>(total) * t / parts);
    if (measured) before += 1.0 / rate[t];
  }
  bounds[0] = 0;
  for (int t = 1; t <= parts; ++t) bounds[t] = std::min(total, std::max(bounds[t], bounds[t - 1]));
}

// A loop's items shared out as contiguous ranges, one per thread (thread_range's shares, or
// given bounds), taken in blocks: each thread takes the blocks of its own range from the front,
// and when none is left, the last block left of the range with the most left (from the back).
// Where a core runs late (on a shared host the same share of a step takes 0.5-1.4 ms from one
// step to the next) the other finishes its range, so neither waits long at the end; each
// thread still works mostly on its own range, whose data it used in the stages before. A team
// smaller than the ranges takes the absent threads' ranges from the back too.
// NOTE: hand runs 2026-12-24 (bench scenes, 1000 steps, 2 threads, history liggghts, a busy
// host). With fixed ranges the bed's two pair loops differed by 137 us per step (median; the
// loops took about 900 us each, 460-1430 us from step to step, the same work every step): the
// team waited for the slower thread about 10 % of the contact stage. The pair loop's wait
// summed over the 1000 steps (half the difference of the two threads' loop times, per step),
// in blocks of 512 pairs against one block per range (a probe build, 3 runs each,
// alternating): bed 0.005-0.011 s against 0.078-0.189 s, rain 0.009-0.010 s against
// 0.091-0.115 s; 3,600-9,200 blocks changed threads. The contact stage's own times spread too
// much on that host to compare (bed 1.13-1.38 s against 1.20-1.46 s).
// Hand runs 2026-12-25 (bench scenes, 2000 steps, 2 threads, the cores about 410 ns apart,
// runs alternating): the clump loops and the gather without taking blocks from the other range
// (reset_equal: each thread its own range only) took the bed 1.74-1.79 s against 1.76-1.77 s,
// the rain 3.52-3.58 against 3.48-3.65 s; the difference is within the host's spread.
class StealingRanges {
 public:
  struct Block {
    int first = 0, last = 0;  // items [first, last)
    int range = 0;            // the range it belongs to
    int index = 0;            // its number over all ranges: range t's blocks are
                              // [first_block(t), first_block(t + 1)), in item order
  };

  StealingRanges() = default;
  // Scratch of one loop at a time: a copy starts empty (the owner of a copy, e.g. a copied
  // PairTable, resets it before its own loop).
  StealingRanges(const StealingRanges&) {}
  StealingRanges& operator=(const StealingRanges&) { return *this; }

  // Before the parallel region: range t is items [bounds[t], bounds[t + 1]) (non-decreasing),
  // in blocks of `block` items (a range's last block shorter). No allocation for up to
  // kInline ranges (more: once, at the first reset with that many).
  void reset(const int* bounds, int parts, int block) {
    reset_with(parts, block, [bounds](int t) { return bounds[t]; });
  }
  // thread_range's shares of n items for `parts` threads.
  void reset_equal(int n, int parts, int block) {
    reset_with(parts, block,
               [n, parts](int t) { return static_cast<int>(static_cast<long>(n) * t / parts); });
  }

  // In the region, thread `me`: the next block (false: none is left).
  bool next(int me, Block& b) {
    if (me < parts_ && take(me, true, b)) return true;
    for (;;) {  // the range with the most blocks left
      int victim = -1, most = 0;
      for (int t = 0; t < parts_; ++t) {
        const std::uint64_t s = ranges_[t].state.load(std::memory_order_relaxed);
        const int left = back(s) - front(s);
        if (left > most) most = left, victim = t;
      }
      if (victim < 0) return false;
      if (take(victim, false, b)) return true;
    }
  }

  // After the region: range t's blocks taken by another thread are its blocks from this one
  // on (up to first_block(t + 1)).
  int first_stolen(int t) const {
    return ranges_[t].first_block + front(ranges_[t].state.load(std::memory_order_relaxed));
  }
  int first_block(int t) const { return t < parts_ ? ranges_[t].first_block : blocks_; }
  int blocks() const { return blocks_; }

 private:
  static constexpr int kInline = 16;
  struct alignas(64) Range {  // one cache line each: the owner writes its own at every block
    std::atomic<std::uint64_t> state{0};  // blocks taken: [0, front) by the owner, [back, count)
                                          // by others (front in the low 32 bits)
    int begin = 0, end = 0, first_block = 0, count = 0;
  };
  static std::uint64_t pack(int f, int b) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(b)) << 32 |
           static_cast<std::uint32_t>(f);
  }
  template <class Bound>
  void reset_with(int parts, int block, Bound bound) {
    block_ = std::max(1, block);
    if (parts > kInline && heap_count_ < parts) {
      heap_ = std::make_unique<Range[]>(static_cast<std::size_t>(parts));
      heap_count_ = parts;
    }
    ranges_ = parts > kInline ? heap_.get() : inline_;
    parts_ = parts;
    int blocks = 0;
    for (int t = 0; t < parts; ++t) {
      Range& r = ranges_[t];
      r.begin = bound(t);
      r.end = bound(t + 1);
      r.first_block = blocks;
      r.count = (r.end - r.begin + block_ - 1) / block_;
      blocks += r.count;
      r.state.store(pack(0, r.count), std::memory_order_relaxed);
    }
    blocks_ = blocks;
  }
  static int front(std::uint64_t s) { return static_cast<int>(s & 0xffffffffu); }
  static int back(std::uint64_t s) { return static_cast<int>(s >> 32); }
  // One block of range t: from the front (its owner) or the back; false if none is left.
  bool take(int t, bool from_front, Block& b) {
    Range& r = ranges_[t];
    std::uint64_t s = r.state.load(std::memory_order_relaxed);
    for (;;) {
      const int f = front(s), k = back(s);
      if (f >= k) return false;
      const int got = from_front ? f : k - 1;
      const std::uint64_t want = from_front ? pack(f + 1, k) : pack(f, k - 1);
      if (r.state.compare_exchange_weak(s, want, std::memory_order_relaxed)) {
        b.first = r.begin + got * block_;
        b.last = std::min(r.end, b.first + block_);
        b.range = t;
        b.index = r.first_block + got;
        return true;
      }
    }
  }

  Range inline_[kInline];
  std::unique_ptr<Range[]> heap_;
  int heap_count_ = 0;
  Range* ranges_ = inline_;
  int parts_ = 0, blocks_ = 0, block_ = 1;
};

// A loop of n chunks whose outputs must come out in chunk order: run(n, threads, work, joined)
// calls work(c, out) for every chunk c on `threads` OpenMP threads as they come free (dynamic
// scheduling), each chunk appending to its thread's list `out`, and then appends the chunks'
// outputs to `joined` in chunk order: what one thread running the chunks in order gives.
// run_owned does the same with a thread of choice for each chunk: each thread runs its own
// chunks first, in chunk order, then takes from the back those another has left
// (StealingRanges), so that it mostly reads what it wrote in the stage before, and neither
// waits long at the end. Keeps its lists between calls (no allocation once they have grown).
class OrderedChunks {
 public:
  template <class Work>
  void run(int n, int threads, Work work, std::vector<int>& joined) {
    start(n, threads);
#pragma omp parallel num_threads(threads)
    {
      const int me = thread_index();
      std::vector<int>& out = lists_[me].items;
      out.clear();
#pragma omp for schedule(dynamic, 1)
      for (int c = 0; c < n; ++c) run_chunk(c, me, out, work);
    }
    join(joined);
  }

  // chunks[bounds[t] .. bounds[t + 1]) are the chunks that thread t takes first, in that order
  // (bounds: threads + 1 entries from 0 to n, the n chunks each once).
  template <class Work>
  void run_owned(const std::vector<int>& chunks, const std::vector<int>& bounds, int threads,
                 Work work, std::vector<int>& joined) {
    start(static_cast<int>(chunks.size()), threads);
    share_.reset(bounds.data(), threads, 1);
#pragma omp parallel num_threads(threads)
    {
      const int me = thread_index();
      std::vector<int>& out = lists_[me].items;
      out.clear();
      StealingRanges::Block block;
      while (share_.next(me, block))
        for (int k = block.first; k < block.last; ++k) run_chunk(chunks[k], me, out, work);
    }
    join(joined);
  }

 private:
  struct Span {  // a chunk's output: its thread's list, [from, to)
    int thread = 0;
    std::size_t from = 0, to = 0;
  };
  void start(int n, int threads) {
    spans_.resize(static_cast<std::size_t>(std::max(n, 0)));
    if (static_cast<int>(lists_.size()) < threads) lists_.resize(threads);
  }
  template <class Work>
  void run_chunk(int c, int me, std::vector<int>& out, Work& work) {
    Span& span = spans_[c];
    span.thread = me;
    span.from = out.size();
    work(c, out);
    span.to = out.size();
  }
  void join(std::vector<int>& joined) const {
    for (const Span& span : spans_) {
      const std::vector<int>& list = lists_[span.thread].items;
      joined.insert(joined.end(), list.begin() + static_cast<std::ptrdiff_t>(span.from),
                    list.begin() + static_cast<std::ptrdiff_t>(span.to));
    }
  }
  // NOTE: hand runs 2026-12-25, bench rain, 2000 steps, 2 threads, history liggghts, the cores
  // 403-435 ns apart, 6 pairs alternating with the headers side by side in one line: loop
  // 3.96-4.08 s (median 4.04) against 3.97-4.25 s (4.08), the rebuild 1.67-1.70 against
  // 1.68-1.95 s; the same kinetic energy at every thermo line.
  struct alignas(64) List {  // one cache line per thread's list header: each push_back writes it
    std::vector<int> items;
  };
  std::vector<List> lists_;
  std::vector<Span> spans_;
  StealingRanges share_;  // run_owned
};

}  // namespace movbed::clump
