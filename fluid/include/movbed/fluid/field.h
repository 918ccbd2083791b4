// A scalar field on one rank's block of cells with a halo of ghost layers, stored x-fastest.
// Cell-centred quantities (p, f, alpha_s, nu_t) and the staggered velocity components use the
// same index space: u_a(i, j, k) lives on the lower face of cell (i, j, k) along axis a, so the
// faces of a block with n_a cells along a are indices 0..n_a (face n_a sits in the first ghost
// layer and belongs to the neighbour or to the boundary).
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "movbed/fluid/grid.h"

namespace movbed::fluid {

class Field {
 public:
  Field() = default;
  Field(const Index3& n, int halo, double value = 0.0)
      : n_(n),
        h_(halo),
        sx_(n[0] + 2 * halo),
        sxy_(static_cast<std::ptrdiff_t>(n[0] + 2 * halo) * (n[1] + 2 * halo)),
        data_(static_cast<std::size_t>(sxy_) * (n[2] + 2 * halo), value) {}

  std::ptrdiff_t index(int i, int j, int k) const {
    return (i + h_) + sx_ * (j + h_) + sxy_ * (k + h_);
  }
  double& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  double operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }
  double& operator[](std::ptrdiff_t c) { return data_[c]; }
  double operator[](std::ptrdiff_t c) const { return data_[c]; }

  // Offset between neighbours along `axis` (1, row length, plane size).
  std::ptrdiff_t stride(int axis) const { return axis == 0 ? 1 : axis == 1 ? sx_ : sxy_; }
  const Index3& n() const { return n_; }
  int halo() const { return h_; }
  double* data() { return data_.data(); }
  const double* data() const { return data_.data(); }
  std::size_t size() const { return data_.size(); }
  void fill(double v) { std::fill(data_.begin(), data_.end(), v); }

 private:
  Index3 n_{};
  int h_ = 0;
  std::ptrdiff_t sx_ = 0, sxy_ = 0;
  std::vector<double> data_;
};

// Calls body(i, j, k, c) over the index box [lo, hi) with c the linear index in `f`.
template <class Body>
void for_each(const Field& f, const Index3& lo, const Index3& hi, Body&& body) {
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j) {
      std::ptrdiff_t c = f.index(lo[0], j, k);
      for (int i = lo[0]; i < hi[0]; ++i, ++c) body(i, j, k, c);
    }
}

// The x rows of the box [lo, hi), numbered r = (j - lo[1]) + (k - lo[2]) * (hi[1] - lo[1]).
struct XRows {
  XRows(const Index3& lo, const Index3& hi)
      : lo_j(lo[1]),
        lo_k(lo[2]),
        per_k(hi[1] - lo[1]),
        count(per_k > 0 && hi[2] > lo[2] ? static_cast<long>(per_k) * (hi[2] - lo[2]) : 0) {}
  int j(long r) const { return lo_j + static_cast<int>(r % per_k); }
  int k(long r) const { return lo_k + static_cast<int>(r / per_k); }
  int lo_j, lo_k, per_k;
  long count;
};

// Calls row(j, k, c) for each x row of the box [lo, hi), c the linear index of (lo[0], j, k),
// the rows shared among `threads` OpenMP threads: for kernels whose row writes only its own
// entries and reads nothing another row writes, so that any thread count gives the same result.
template <class Row>
void for_each_row_parallel(const Field& f, const Index3& lo, const Index3& hi, int threads,
                           Row&& row) {
  const XRows rows(lo, hi);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && rows.count > 1)
  for (long r = 0; r < rows.count; ++r) {
    const int j = rows.j(r), k = rows.k(r);
    row(j, k, f.index(lo[0], j, k));
  }
}

// The sum of value(i, j, k, c) over the box [lo, hi) as for_each_row_parallel runs it: each x
// row summed in order, then the rows in order, so the same at any thread count. `row_sums` is
// scratch (it keeps its storage between calls).
template <class Value>
double sum_rows_parallel(const Field& f, const Index3& lo, const Index3& hi, int threads,
                         std::vector<double>& row_sums, Value&& value) {
  const XRows rows(lo, hi);
  row_sums.resize(static_cast<std::size_t>(rows.count));
  double* out = row_sums.data();
  for_each_row_parallel(f, lo, hi, threads, [&](int j, int k, std::ptrdiff_t c) {
    double sum = 0;
    for (int i = lo[0]; i < hi[0]; ++i, ++c) sum += value(i, j, k, c);
    out[(j - rows.lo_j) + static_cast<long>(k - rows.lo_k) * rows.per_k] = sum;
  });
  double total = 0;
  for (double sum : row_sums) total += sum;
  return total;
}

// The largest value(i, j, k, c) over the box [lo, hi) and 0, the rows shared among `threads`
// threads (a maximum does not depend on the order of the cells); NaN if any value is NaN.
template <class Value>
double max_parallel(const Field& f, const Index3& lo, const Index3& hi, int threads,
                    Value&& value) {
  const XRows rows(lo, hi);
  double best = 0;
  bool nan = false;
  // clang-format off
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && rows.count > 1) \
    reduction(max : best) reduction(|| : nan)
  // clang-format on
  for (long r = 0; r < rows.count; ++r) {
    const int j = rows.j(r), k = rows.k(r);
    std::ptrdiff_t c = f.index(lo[0], j, k);
    for (int i = lo[0]; i < hi[0]; ++i, ++c) {
      const double v = value(i, j, k, c);
      best = v > best ? v : best;
      nan = nan || v != v;
    }
  }
  return nan ? std::numeric_limits<double>::quiet_NaN() : best;
}

// Whether any cell of the box [lo, hi) of `f` is NaN or infinite (threaded as max_parallel).
inline bool any_non_finite(const Field& f, const Index3& lo, const Index3& hi, int threads) {
  const double m = max_parallel(f, lo, hi, threads, [&](int, int, int, std::ptrdiff_t c) {
    return f[c] - f[c];  // 0 for a finite value, NaN for NaN and +-inf
  });
  return m != 0;
}

// for_each over the rows of for_each_row_parallel.
template <class Body>
void for_each_parallel(const Field& f, const Index3& lo, const Index3& hi, int threads,
                       Body&& body) {
  for_each_row_parallel(f, lo, hi, threads, [&](int j, int k, std::ptrdiff_t c) {
    for (int i = lo[0]; i < hi[0]; ++i, ++c) body(i, j, k, c);
  });
}

}  // namespace movbed::fluid
