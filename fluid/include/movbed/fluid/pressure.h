// The variable-coefficient pressure Poisson solve of the projection,
//   div(beta grad phi) = rhs,   beta = 1/rho on faces,
// on the rank's block, with hypre Struct PCG preconditioned by PFMG or SMG. Homogeneous
// Neumann on walls, inflow and outflow, phi = 0 on an atmosphere face, periodic images.
// hypre is hidden behind this class: pressure_hypre.cpp, compiled once per hypre build
// (pressure_backend.h), is the only file that includes it.
#pragma once

#include <mpi.h>

#include <array>
#include <memory>

#include "movbed/fluid/decomposition.h"
#include "movbed/fluid/field.h"
#include "movbed/fluid/params.h"

namespace movbed::fluid {

namespace detail {
class PressureBackend;
}

struct SolveStats {
  int iterations = 0;
  double residual = 0;  // final relative residual norm
};

class PressureSolver {
 public:
  PressureSolver(MPI_Comm cart, const Grid& grid, const Block& block, const Params& params);
  ~PressureSolver();
  PressureSolver(const PressureSolver&) = delete;
  PressureSolver& operator=(const PressureSolver&) = delete;

  // Assembles the matrix from beta (1/rho on the faces of the block, faces 0..n along each
  // axis) and sets the preconditioner up. Call again when rho changes.
  void set_coefficients(const std::array<Field, 3>& beta);
  // Solves for phi (its value on entry is the initial guess) given rhs on the block's cells.
  // Without a Dirichlet face the system is singular: rhs must then sum to zero.
  // `tolerance` (relative residual) overrides Params::tolerance when > 0.
  SolveStats solve(const Field& rhs, Field& phi, double tolerance = 0);
  bool singular() const;
  // The preconditioner as set up, e.g. "PFMG (weighted Jacobi: periodic axis)".
  const char* description() const;

 private:
  std::unique_ptr<detail::PressureBackend> backend_;
};

}  // namespace movbed::fluid
