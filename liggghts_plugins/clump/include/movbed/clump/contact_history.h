// Per-sphere contact history (the shear displacement of each contact), kept with the sphere
// so that it survives neighbour rebuilds, migration to another rank and restart files.
// Records are indexed like LIGGGHTS atoms: record list i belongs to atom i.
//
// Layout: one pool of records and, per atom, the span of the pool that holds its list. A
// pair table stores all lists at once (assign: the pool built anew in atom order, so the
// lookups of the next rebuild, in the spatial order of the spheres, read it nearly in
// sequence); between rebuilds lists are copied (LIGGGHTS' copy_arrays: the span only),
// cleared, unpacked or added to at the pool's end. Records in the pool are never changed, so
// two atoms may share a span.
#pragma once

#include <vector>

namespace movbed::clump {

struct HistoryRecord {
  int partner = 0;       // tag (global id) of the other sphere
  double shear[3] = {};  // m, in the orientation (lower tag, higher tag) of the pair
};

class ContactHistory {
 public:
  void resize(int nmax) { span_.resize(nmax); }
  void clear(int i) { span_[i] = Span{}; }
  void clear_all();
  void copy(int from, int to) { span_[to] = span_[from]; }
  void add(int i, int partner, const double shear[3]);
  // The record of atom i for `partner`, or nullptr.
  const HistoryRecord* find(int i, int partner) const;
  int count(int i) const { return span_[i].count; }
  // Serialised as [n, partner_1, shear_1 (3), ...]: 1 + 4 n doubles.
  int packed_size(int i) const { return 1 + 4 * count(i); }
  int pack(int i, double* buf) const;
  int unpack(int i, const double* buf);  // returns the doubles read

  // Every list at once: atom i < n gets records [start[i], start[i + 1]), record k written by
  // fill(k, record) (on `threads` OpenMP threads, each k once); the atoms from n on get none.
  template <class Fill>
  void assign(int n, const std::vector<int>& start, Fill fill, int threads = 1);

 private:
  struct Span {
    int begin = 0, count = 0;
  };
  std::vector<Span> span_;           // per atom: its records in pool_
  std::vector<HistoryRecord> pool_;  // the records of all lists
  std::vector<HistoryRecord> next_;  // assign: the new pool
};

template <class Fill>
void ContactHistory::assign(int n, const std::vector<int>& start, Fill fill, int threads) {
  const int total = n > 0 ? start[n] : 0;
  next_.resize(total);
  const int atoms = static_cast<int>(span_.size());
#pragma omp parallel num_threads(threads)
  {
#pragma omp for schedule(static) nowait
    for (int k = 0; k < total; ++k) fill(k, next_[k]);
#pragma omp for schedule(static)
    for (int i = 0; i < atoms; ++i)
      span_[i] = i < n ? Span{start[i], start[i + 1] - start[i]} : Span{};
  }
  pool_.swap(next_);
}

}  // namespace movbed::clump
