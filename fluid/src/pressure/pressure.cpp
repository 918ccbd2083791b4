// PressureSolver: the hypre build that runs it (pressure_backend.h). One thread takes Debian's
// serial hypre; more take hypre with OpenMP when the build has it (MOVBED_HYPRE_OPENMP).
#include "movbed/fluid/pressure.h"

#include "pressure_backend.h"

namespace movbed::fluid {

namespace {
// NOTE: with the OpenMP build on one thread the 144^2 dam break of bench/fluid_vs_openfoam took
// 0.73 against 0.55 us per cell-step (its PCG iterations and results unchanged): about 1 us per
// parallel region times thousands of loops per solve on the coarse levels. Measured apart, a
// million empty `omp parallel for` regions cost 1.1 us each on 1 thread (with or without an
// `if` clause; strace counts one futex call per region) and 2.8 us on 2. At 128^3 (in.box3d) the
// two builds were equal on one thread (0.585-0.588 against 0.574-0.596 us).
detail::MakePressureBackend backend_for(const Params& params) {
#ifdef MOVBED_HYPRE_OPENMP
  if (params.threads > 1) return detail::hypre_openmp::make;
#else
  (void)params;
#endif
  return detail::hypre_serial::make;
}
}  // namespace

PressureSolver::PressureSolver(MPI_Comm cart, const Grid& grid, const Block& block,
                               const Params& params)
    : backend_(backend_for(params)(cart, grid, block, params)) {}

PressureSolver::~PressureSolver() = default;

void PressureSolver::set_coefficients(const std::array<Field, 3>& beta) {
  backend_->set_coefficients(beta);
}

SolveStats PressureSolver::solve(const Field& rhs, Field& phi, double tolerance) {
  return backend_->solve(rhs, phi, tolerance);
}

bool PressureSolver::singular() const {
  return backend_->singular();
}

const char* PressureSolver::description() const {
  return backend_->description();
}

}  // namespace movbed::fluid
