// The hypre implementation behind PressureSolver (pressure.h), compiled once per hypre build
// from pressure_hypre.cpp: against Debian's libhypre (serial), and, when scripts/build-hypre.sh
// has built it, against hypre with OpenMP, whose symbols that script renames so that both live
// in one binary. PressureSolver runs on the serial one with one thread: hypre's OpenMP loops
// cost about 1 us each even on one thread (a parallel region ends in a futex call), which on a
// small grid's coarse levels is more than the loop itself.
#pragma once

#include <mpi.h>

#include <array>
#include <memory>

#include "movbed/fluid/decomposition.h"
#include "movbed/fluid/field.h"
#include "movbed/fluid/params.h"
#include "movbed/fluid/pressure.h"

namespace movbed::fluid::detail {

class PressureBackend {
 public:
  virtual ~PressureBackend() = default;
  virtual void set_coefficients(const std::array<Field, 3>& beta) = 0;
  virtual SolveStats solve(const Field& rhs, Field& phi, double tolerance) = 0;
  virtual bool singular() const = 0;
  virtual const char* description() const = 0;
};

using MakePressureBackend = std::unique_ptr<PressureBackend> (*)(MPI_Comm, const Grid&,
                                                                 const Block&, const Params&);

namespace hypre_serial {
std::unique_ptr<PressureBackend> make(MPI_Comm cart, const Grid& grid, const Block& block,
                                      const Params& params);
}
namespace hypre_openmp {
std::unique_ptr<PressureBackend> make(MPI_Comm cart, const Grid& grid, const Block& block,
                                      const Params& params);
}

}  // namespace movbed::fluid::detail
