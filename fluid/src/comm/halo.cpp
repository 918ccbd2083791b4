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
  CommCounter& counter = counters_[name];
  ++counter.calls;
  for (int a = 0; a < 3; ++a) exchange_axis(f, a, counter);
}

void HaloExchange::exchange(const char* name, std::array<Field, 3>& u) {
  CommCounter& counter = counters_[name];
  ++counter.calls;
  for (int a = 0; a < 3; ++a)
    for (Field& f : u) exchange_axis(f, a, counter);
}

void HaloExchange::exchange_axis(Field& f, int axis, CommCounter& counter) {
  const int h = f.halo(), n = f.n()[axis];
  Index3 lo{-h, -h, -h}, hi{f.n()[0] + h, f.n()[1] + h, f.n()[2] + h};
  if (neighbour_[axis][0] == rank_ && neighbour_[axis][1] == rank_) {
    // NOTE: a periodic axis one cell wide is inactive: no stencil reaches along it, so its
    // ghosts are not filled (in quasi-2-D cases they are the bulk of the halo traffic)
    if (n == 1) return;
    // periodic with one block: copy the images in place (also right when n < h)
    const std::ptrdiff_t s = f.stride(axis);
    for (int side = 0; side < 2; ++side) {
      Index3 glo = lo, ghi = hi;
      glo[axis] = side == 0 ? -h : n;
      ghi[axis] = side == 0 ? 0 : n + h;
      for_each(f, glo, ghi, [&](int i, int j, int k, std::ptrdiff_t c) {
        const int g = axis == 0 ? i : axis == 1 ? j : k;
        const int image = ((g % n) + n) % n;
        f[c] = f[c + static_cast<std::ptrdiff_t>(image - g) * s];
      });
    }
    return;
  }
  // side 0 sends its first h layers down and receives its upper ghosts from above; side 1
  // sends its last h layers up and receives its lower ghosts.
  for (int side = 0; side < 2; ++side) {
    const int to = neighbour_[axis][side], from = neighbour_[axis][1 - side];
    if (to == MPI_PROC_NULL && from == MPI_PROC_NULL) continue;
    Index3 slo = lo, shi = hi, rlo = lo, rhi = hi;
    slo[axis] = side == 0 ? 0 : n - h;
    shi[axis] = slo[axis] + h;
    rlo[axis] = side == 0 ? n : -h;
    rhi[axis] = rlo[axis] + h;
    send_.clear();
    if (to != MPI_PROC_NULL)
      for_each(f, slo, shi, [&](int, int, int, std::ptrdiff_t c) { send_.push_back(f[c]); });
    std::size_t count = 1;
    for (int b = 0; b < 3; ++b) count *= static_cast<std::size_t>(rhi[b] - rlo[b]);
    recv_.resize(count);
    MPI_Sendrecv(send_.data(), static_cast<int>(send_.size()), MPI_DOUBLE, to, 17 + side,
                 recv_.data(), from != MPI_PROC_NULL ? static_cast<int>(count) : 0, MPI_DOUBLE,
                 from, 17 + side, cart_, MPI_STATUS_IGNORE);
    if (to != MPI_PROC_NULL) {
      ++counter.messages;
      counter.bytes += static_cast<std::int64_t>(send_.size() * sizeof(double));
    }
    if (from != MPI_PROC_NULL) {
      std::size_t m = 0;
      for_each(f, rlo, rhi, [&](int, int, int, std::ptrdiff_t c) { f[c] = recv_[m++]; });
    }
  }
}

double HaloExchange::sum(double x) const {
  double r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_SUM, cart_);
  return r;
}
double HaloExchange::max(double x) const {
  double r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MAX, cart_);
  return r;
}
double HaloExchange::min(double x) const {
  double r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MIN, cart_);
  return r;
}
std::int64_t HaloExchange::sum(std::int64_t x) const {
  std::int64_t r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_INT64_T, MPI_SUM, cart_);
  return r;
}

void HaloExchange::sum(double* values, int n) const {
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, cart_);
}

std::string HaloExchange::broadcast(const std::string& text, int root) const {
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, root, cart_);
  std::string out = rank_ == root ? text : std::string(static_cast<std::size_t>(length), ' ');
  MPI_Bcast(out.data(), length, MPI_CHAR, root, cart_);
  return out;
}

}  // namespace movbed::fluid
