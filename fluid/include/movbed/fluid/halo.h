// The fluid's only MPI code: a 3-D Cartesian communicator over the decomposition, halo exchange
// of fields as named operations with message and byte counters, and global reductions.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "movbed/fluid/decomposition.h"
#include "movbed/fluid/field.h"
#include "movbed/fluid/stage_clock.h"

namespace movbed::fluid {

struct CommCounter {
  std::int64_t calls = 0, messages = 0, bytes = 0;
};

// x summed over the ranks of `comm`, untimed: for code that holds a communicator but no
// HaloExchange (the pressure solver's inner product, called back by hypre).
double sum_over_ranks(MPI_Comm comm, double x);

class HaloExchange {
 public:
  // Ranks of `comm` are laid out as MPI_Cart_create(procs, periods, reorder = 0) does, the
  // layout LIGGGHTS uses for its own processor grid. Throws if the rank count differs.
  HaloExchange(MPI_Comm comm, const Decomposition& decomposition,
               const std::array<bool, 3>& periodic);
  ~HaloExchange();
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;

  // Fills every ghost layer (faces, edges and corners) shared with a neighbour rank or a
  // periodic image; ghosts on a physical boundary are left to the boundary conditions, and so
  // are those of a periodic axis one cell wide (inactive: no stencil reads them). At most two
  // messages per axis, whatever the number of fields (the three velocities travel together).
  void exchange(const char* name, Field& f);
  void exchange(const char* name, std::array<Field, 3>& u);

  double sum(double x) const;
  double max(double x) const;
  double min(double x) const;
  std::int64_t sum(std::int64_t x) const;
  void sum(double* values, int n) const;  // in place, element-wise
  // `text` of rank `root`, on every rank.
  std::string broadcast(const std::string& text, int root) const;

  MPI_Comm comm() const { return cart_; }
  int rank() const { return rank_; }
  const Index3& coords() const { return coords_; }
  bool has_neighbour(int axis, int side) const { return neighbour_[axis][side] != MPI_PROC_NULL; }
  const std::map<std::string, CommCounter>& counters() const { return counters_; }
  // Exchanges and reductions are timed on `clock` (exclusive of the stage that calls them):
  // seconds spent in each since construction.
  void time_on(StageClock* clock) { clock_ = clock; }
  double exchange_seconds() const { return exchange_seconds_; }
  double reduction_seconds() const { return reduction_seconds_; }

 private:
  void exchange_axis(Field* const* fields, int count, int axis, CommCounter& counter);
  MPI_Comm cart_ = MPI_COMM_NULL;
  int rank_ = 0;
  Index3 coords_{};
  std::array<std::array<int, 2>, 3> neighbour_{};
  std::array<std::vector<double>, 2> send_, recv_;  // per side
  std::map<std::string, CommCounter> counters_;
  StageClock* clock_ = nullptr;
  double exchange_seconds_ = 0;
  mutable double reduction_seconds_ = 0;
};

}  // namespace movbed::fluid
