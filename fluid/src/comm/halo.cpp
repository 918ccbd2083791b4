// Halo exchange and reductions (see halo.h). One exchange sweeps x, then y, then z; each sweep
// sends whole slabs including the ghosts of the other axes, so edges and corners are filled.
#include "movbed/fluid/halo.h"

#include <stdexcept>
#include <string>

namespace movbed::fluid {

HaloExchange::HaloExchange(MPI_Comm comm, const Decomposition& decomposition,
                           const std::array<bool, 3>& periodic) {
  int size = 0;
  MPI_Comm_size(comm, &size);
  const Index3& procs = decomposition.procs();
  if (size != decomposition.block_count())
    throw std::invalid_argument("fluid: the decomposition has " +
                                std::to_string(decomposition.block_count()) + " blocks for " +
                                std::to_string(size) + " ranks");
  int dims[3] = {procs[0], procs[1], procs[2]};
  int periods[3] = {periodic[0], periodic[1], periodic[2]};
  MPI_Cart_create(comm, 3, dims, periods, 0, &cart_);
  MPI_Comm_rank(cart_, &rank_);
  int c[3];
  MPI_Cart_coords(cart_, rank_, 3, c);
  for (int a = 0; a < 3; ++a) {
    coords_[a] = c[a];
    MPI_Cart_shift(cart_, a, 1, &neighbour_[a][0], &neighbour_[a][1]);
  }
}

HaloExchange::~HaloExchange() {
  if (cart_ != MPI_COMM_NULL) MPI_Comm_free(&cart_);
}

void HaloExchange::exchange(const char* name, Field& f) {
  StageClock::Scope timer(clock_, exchange_seconds_, true);
  CommCounter& counter = counters_[name];
  ++counter.calls;
  Field* fields[1] = {&f};
  for (int a = 0; a < 3; ++a) exchange_axis(fields, 1, a, counter);
}

void HaloExchange::exchange(const char* name, std::array<Field, 3>& u) {
  StageClock::Scope timer(clock_, exchange_seconds_, true);
  CommCounter& counter = counters_[name];
  ++counter.calls;
  Field* fields[3] = {&u[0], &u[1], &u[2]};
  for (int a = 0; a < 3; ++a) exchange_axis(fields, 3, a, counter);
}

namespace {
// The slabs of one side along `axis`: the h layers a block sends that way, and the ghost layers
// it receives from the other way. Both span the ghosts of the other axes (edges, corners).
struct Slabs {
  Index3 send_lo, send_hi, recv_lo, recv_hi;
};
Slabs slabs(const Field& f, int axis, int side) {
  const int h = f.halo(), n = f.n()[axis];
  Slabs s;
  s.send_lo = s.recv_lo = {-h, -h, -h};
  s.send_hi = s.recv_hi = {f.n()[0] + h, f.n()[1] + h, f.n()[2] + h};
  // side 0 sends its first h layers down and receives its upper ghosts from above; side 1 sends
  // its last h layers up and receives its lower ghosts
  s.send_lo[axis] = side == 0 ? 0 : n - h;
  s.send_hi[axis] = s.send_lo[axis] + h;
  s.recv_lo[axis] = side == 0 ? n : -h;
  s.recv_hi[axis] = s.recv_lo[axis] + h;
  return s;
}
std::size_t volume(const Index3& lo, const Index3& hi) {
  std::size_t v = 1;
  for (int b = 0; b < 3; ++b) v *= static_cast<std::size_t>(hi[b] - lo[b]);
  return v;
}
// Periodic with one block: the ghosts are copies of the block's own images (also right when
// n < h).
void copy_images(Field& f, int axis) {
  const int h = f.halo(), n = f.n()[axis];
  const std::ptrdiff_t stride = f.stride(axis);
  for (int side = 0; side < 2; ++side) {
    Index3 lo{-h, -h, -h}, hi{f.n()[0] + h, f.n()[1] + h, f.n()[2] + h};
    lo[axis] = side == 0 ? -h : n;
    hi[axis] = side == 0 ? 0 : n + h;
    for_each(f, lo, hi, [&](int i, int j, int k, std::ptrdiff_t c) {
      const int g = axis == 0 ? i : axis == 1 ? j : k;
      const int image = ((g % n) + n) % n;
      f[c] = f[c + static_cast<std::ptrdiff_t>(image - g) * stride];
    });
  }
}
}  // namespace

// One message each way along `axis` carrying the slabs of every field, posted non-blocking so
// that both directions travel at once.
void HaloExchange::exchange_axis(Field* const* fields, int count, int axis, CommCounter& counter) {
  if (neighbour_[axis][0] == rank_ && neighbour_[axis][1] == rank_) {
    // NOTE: a periodic axis one cell wide is inactive: no stencil reaches along it, so its
    // ghosts are not filled (in quasi-2-D cases they are the bulk of the halo traffic)
    for (int q = 0; q < count; ++q)
      if (fields[q]->n()[axis] > 1) copy_images(*fields[q], axis);
    return;
  }
  MPI_Request requests[4];
  int pending = 0;
  for (int side = 0; side < 2; ++side) {
    const int from = neighbour_[axis][1 - side];
    if (from == MPI_PROC_NULL) continue;
    std::size_t size = 0;
    for (int q = 0; q < count; ++q) {
      const Slabs s = slabs(*fields[q], axis, side);
      size += volume(s.recv_lo, s.recv_hi);
    }
    recv_[side].resize(size);
    MPI_Irecv(recv_[side].data(), static_cast<int>(size), MPI_DOUBLE, from, 17 + side, cart_,
              &requests[pending++]);
  }
  for (int side = 0; side < 2; ++side) {
    const int to = neighbour_[axis][side];
    if (to == MPI_PROC_NULL) continue;
    std::vector<double>& buffer = send_[side];
    buffer.clear();
    for (int q = 0; q < count; ++q) {
      const Field& f = *fields[q];
      const Slabs s = slabs(f, axis, side);
      for_each(f, s.send_lo, s.send_hi,
               [&](int, int, int, std::ptrdiff_t c) { buffer.push_back(f[c]); });
    }
    MPI_Isend(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, to, 17 + side, cart_,
              &requests[pending++]);
    ++counter.messages;
    counter.bytes += static_cast<std::int64_t>(buffer.size() * sizeof(double));
  }
  MPI_Waitall(pending, requests, MPI_STATUSES_IGNORE);
  for (int side = 0; side < 2; ++side) {
    if (neighbour_[axis][1 - side] == MPI_PROC_NULL) continue;
    std::size_t m = 0;
    for (int q = 0; q < count; ++q) {
      Field& f = *fields[q];
      const Slabs s = slabs(f, axis, side);
      for_each(f, s.recv_lo, s.recv_hi,
               [&](int, int, int, std::ptrdiff_t c) { f[c] = recv_[side][m++]; });
    }
  }
}

double sum_over_ranks(MPI_Comm comm, double x) {
  double r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_SUM, comm);
  return r;
}

double HaloExchange::sum(double x) const {
  StageClock::Scope timer(clock_, reduction_seconds_, true);
  return sum_over_ranks(cart_, x);
}
double HaloExchange::max(double x) const {
  StageClock::Scope timer(clock_, reduction_seconds_, true);
  double r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MAX, cart_);
  return r;
}
double HaloExchange::min(double x) const {
  StageClock::Scope timer(clock_, reduction_seconds_, true);
  double r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MIN, cart_);
  return r;
}
std::int64_t HaloExchange::sum(std::int64_t x) const {
  StageClock::Scope timer(clock_, reduction_seconds_, true);
  std::int64_t r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_INT64_T, MPI_SUM, cart_);
  return r;
}

void HaloExchange::sum(double* values, int n) const {
  StageClock::Scope timer(clock_, reduction_seconds_, true);
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, cart_);
}

std::string HaloExchange::broadcast(const std::string& text, int root) const {
  StageClock::Scope timer(clock_, reduction_seconds_, true);
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, root, cart_);
  std::string out = rank_ == root ? text : std::string(static_cast<std::size_t>(length), ' ');
  MPI_Bcast(out.data(), length, MPI_CHAR, root, cart_);
  return out;
}

}  // namespace movbed::fluid
