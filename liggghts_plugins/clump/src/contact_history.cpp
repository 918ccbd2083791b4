// Per-sphere contact history (see contact_history.h).
#include "movbed/clump/contact_history.h"

#include <algorithm>

namespace movbed::clump {

void ContactHistory::clear_all() {
  std::fill(span_.begin(), span_.end(), Span{});
  pool_.clear();
}

// Appends at the pool's end: a list that ends elsewhere is copied there first.
void ContactHistory::add(int i, int partner, const double shear[3]) {
  Span& s = span_[i];
  const std::size_t need = pool_.size() + static_cast<std::size_t>(s.count) + 1;
  if (pool_.capacity() < need) pool_.reserve(std::max(need, 2 * pool_.capacity()));
  if (s.begin + s.count != static_cast<int>(pool_.size())) {  // (no reallocation: reserved)
    const int begin = static_cast<int>(pool_.size());
    for (int k = 0; k < s.count; ++k) pool_.push_back(pool_[s.begin + k]);
    s.begin = begin;
  }
  HistoryRecord r;
  r.partner = partner;
  for (int a = 0; a < 3; ++a) r.shear[a] = shear[a];
  pool_.push_back(r);
  ++s.count;
}

const HistoryRecord* ContactHistory::find(int i, int partner) const {
  const Span s = span_[i];
  for (int k = s.begin; k < s.begin + s.count; ++k)
    if (pool_[k].partner == partner) return &pool_[k];
  return nullptr;
}

int ContactHistory::pack(int i, double* buf) const {
  const Span s = span_[i];
  int m = 0;
  buf[m++] = static_cast<double>(s.count);
  for (int k = s.begin; k < s.begin + s.count; ++k) {
    buf[m++] = static_cast<double>(pool_[k].partner);
    for (int a = 0; a < 3; ++a) buf[m++] = pool_[k].shear[a];
  }
  return m;
}

int ContactHistory::unpack(int i, const double* buf) {
  int m = 0;
  const int n = static_cast<int>(buf[m++]);
  span_[i] = Span{static_cast<int>(pool_.size()), n};
  for (int k = 0; k < n; ++k) {
    HistoryRecord r;
    r.partner = static_cast<int>(buf[m++]);
    for (int a = 0; a < 3; ++a) r.shear[a] = buf[m++];
    pool_.push_back(r);
  }
  return m;
}

}  // namespace movbed::clump
