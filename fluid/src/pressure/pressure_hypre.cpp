// hypre Struct life-cycle for the pressure Poisson solve (see pressure.h): grid and 7-point
// stencil once; matrix values, solver and preconditioner set up whenever beta changes.
// The assembled operator is the SPD form  A phi = -rhs,  A = -div(beta grad).
// Compiled once per hypre build (pressure_backend.h): MOVBED_HYPRE_NS names the backend
// (hypre_serial, hypre_openmp); the OpenMP build's renamed symbols come in through the header
// scripts/build-hypre.sh writes, included first on the command line.
#include "movbed/fluid/halo.h"
#include "pressure_backend.h"

#include <HYPRE_struct_ls.h>
#include <HYPRE_utilities.h>
#include <_hypre_struct_ls.h>
#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#ifndef MOVBED_HYPRE_NS
#error "MOVBED_HYPRE_NS (hypre_serial or hypre_openmp) must be defined"
#endif
#ifdef HYPRE_USING_OPENMP
#define MOVBED_HYPRE_LABEL ", hypre with OpenMP"
#else
#define MOVBED_HYPRE_LABEL ""
#endif

namespace movbed::fluid::detail::MOVBED_HYPRE_NS {

struct Impl {
  MPI_Comm comm = MPI_COMM_NULL;
  Grid grid;
  Block block;
  Params params;
  HYPRE_StructGrid hgrid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix A = nullptr;
  HYPRE_StructVector b = nullptr, x = nullptr;
  HYPRE_StructSolver pcg = nullptr, pre = nullptr;
  HYPRE_Int lower[3]{}, upper[3]{};
  std::vector<double> values, cells;

  void destroy_solver() {
    if (pcg) HYPRE_StructPCGDestroy(pcg);
    if (pre && params.preconditioner == Preconditioner::pfmg) HYPRE_StructPFMGDestroy(pre);
    if (pre && params.preconditioner == Preconditioner::smg) HYPRE_StructSMGDestroy(pre);
    pcg = pre = nullptr;
  }
};

namespace {
// hypre's OpenMP loops (when hypre is built with OpenMP) run on omp_get_max_threads() threads:
// every hypre call runs under this guard, with the fluid's `threads`, and the caller's setting
// (LIGGGHTS') is restored after it.
class HypreThreads {
 public:
  explicit HypreThreads(int threads) : saved_(omp_get_max_threads()) {
    omp_set_num_threads(threads);
  }
  ~HypreThreads() { omp_set_num_threads(saved_); }
  HypreThreads(const HypreThreads&) = delete;
  HypreThreads& operator=(const HypreThreads&) = delete;

 private:
  int saved_;
};

// PCG's inner products, summed in an order that does not depend on the thread count: each
// (j, k) row of a box serially, then the rows in order, then the ranks. hypre's own OpenMP
// reduction splits the sum by thread, so its last bits (and with them the pressure) would change
// with `threads`. Same signature as hypre_StructKrylovInnerProd.
HYPRE_Real row_ordered_inner_product(void* vx, void* vy) {
  auto* x = static_cast<hypre_StructVector*>(vx);
  auto* y = static_cast<hypre_StructVector*>(vy);
  thread_local std::vector<double> rows;
  double local = 0;
  hypre_BoxArray* boxes = hypre_StructGridBoxes(hypre_StructVectorGrid(y));
  for (HYPRE_Int b = 0; b < hypre_BoxArraySize(boxes); ++b) {
    hypre_Box* box = hypre_BoxArrayBox(boxes, b);
    hypre_Box* xd = hypre_BoxArrayBox(hypre_StructVectorDataSpace(x), b);
    hypre_Box* yd = hypre_BoxArrayBox(hypre_StructVectorDataSpace(y), b);
    const double* xp = hypre_StructVectorBoxData(x, b) + hypre_BoxIndexRank(xd, hypre_BoxIMin(box));
    const double* yp = hypre_StructVectorBoxData(y, b) + hypre_BoxIndexRank(yd, hypre_BoxIMin(box));
    const int nx = hypre_BoxSizeD(box, 0), ny = hypre_BoxSizeD(box, 1);
    const int rows_count = ny * hypre_BoxSizeD(box, 2);
    const std::ptrdiff_t xj = hypre_BoxSizeD(xd, 0), xk = xj * hypre_BoxSizeD(xd, 1);
    const std::ptrdiff_t yj = hypre_BoxSizeD(yd, 0), yk = yj * hypre_BoxSizeD(yd, 1);
    rows.resize(static_cast<std::size_t>(rows_count));
    double* row_sum = rows.data();  // thread_local: the workers must not name `rows` themselves
#pragma omp parallel for schedule(static) if (rows_count > 1)
    for (int r = 0; r < rows_count; ++r) {
      const int j = r % ny, k = r / ny;
      const double* xr = xp + j * xj + k * xk;
      const double* yr = yp + j * yj + k * yk;
      double sum = 0;
      for (int i = 0; i < nx; ++i) sum += xr[i] * yr[i];
      row_sum[r] = sum;
    }
    for (double sum : rows) local += sum;
  }
  return sum_over_ranks(hypre_StructVectorComm(x), local);
}

// hypre's Struct PCG (HYPRE_StructPCGCreate) with the row-ordered inner product.
HYPRE_StructSolver create_pcg() {
  hypre_PCGFunctions* functions = hypre_PCGFunctionsCreate(
      hypre_StructKrylovCAlloc, hypre_StructKrylovFree, hypre_StructKrylovCommInfo,
      hypre_StructKrylovCreateVector, hypre_StructKrylovDestroyVector,
      hypre_StructKrylovMatvecCreate, hypre_StructKrylovMatvec, hypre_StructKrylovMatvecDestroy,
      row_ordered_inner_product, hypre_StructKrylovCopyVector, hypre_StructKrylovClearVector,
      hypre_StructKrylovScaleVector, hypre_StructKrylovAxpy, hypre_StructKrylovIdentitySetup,
      hypre_StructKrylovIdentity);
  return static_cast<HYPRE_StructSolver>(hypre_PCGCreate(functions));
}

// Stencil entries: centre, then -x, +x, -y, +y, -z, +z.
constexpr int kOffsets[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
class HyprePressure final : public PressureBackend {
 public:
  HyprePressure(MPI_Comm cart, const Grid& grid, const Block& block, const Params& params);
  ~HyprePressure() override;
  HyprePressure(const HyprePressure&) = delete;
  HyprePressure& operator=(const HyprePressure&) = delete;
  void set_coefficients(const std::array<Field, 3>& beta) override;
  SolveStats solve(const Field& rhs, Field& phi, double tolerance) override;
  bool singular() const override { return singular_; }
  const char* description() const override;

 private:
  void assemble(const std::array<Field, 3>& beta);
  void create_solver();
  Impl impl_;
  bool singular_ = true;
  bool jacobi_ = false;  // PFMG relaxation: weighted Jacobi with a periodic axis
};

}  // namespace

std::unique_ptr<PressureBackend> make(MPI_Comm cart, const Grid& grid, const Block& block,
                                      const Params& params) {
  return std::make_unique<HyprePressure>(cart, grid, block, params);
}

HyprePressure::HyprePressure(MPI_Comm cart, const Grid& grid, const Block& block,
                             const Params& params) {
  // NOTE: each set-up (every step with VOF) frees and allocates PFMG's coarse levels, tens of MB
  // each at 128^3. glibc serves blocks that large from fresh mappings, whose pages fault in again
  // at every set-up; from the heap they are reused. On in.box3d at 128^3 (bench/fluid_vs_openfoam,
  // 20 steps, hypre with OpenMP, the same settings given through glibc's MALLOC_MMAP_MAX_ and
  // MALLOC_TRIM_THRESHOLD_) this took 0.83 to 0.60-0.63 us per cell-step at 1 thread and 0.51
  // to 0.34-0.37 at 2; Debian's serial hypre was not slowed by the mappings (0.57-0.59 either
  // way). It is process-wide: the heap then keeps its peak size until exit.
  static const bool initialised = [] {
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    return HYPRE_Init() == 0;
  }();
  (void)initialised;
  const HypreThreads threads(params.threads);
  Impl& m = impl_;
  m.comm = cart;
  m.grid = grid;
  m.block = block;
  m.params = params;
  HYPRE_Int periodic[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    m.lower[a] = block.lo[a];
    m.upper[a] = block.hi[a] - 1;
    // NOTE: a periodic axis one cell wide has no coupling at all (quasi-2-D cases).
    if (params.periodic(a) && grid.cells[a] > 1) periodic[a] = grid.cells[a], jacobi_ = true;
    for (int s = 0; s < 2; ++s)
      if (params.boundary[face_id(a, s)].kind == BoundaryKind::atmosphere) singular_ = false;
  }
  HYPRE_StructGridCreate(cart, 3, &m.hgrid);
  HYPRE_StructGridSetExtents(m.hgrid, m.lower, m.upper);
  HYPRE_StructGridSetPeriodic(m.hgrid, periodic);
  HYPRE_StructGridAssemble(m.hgrid);
  HYPRE_StructStencilCreate(3, 7, &m.stencil);
  for (int e = 0; e < 7; ++e) {
    HYPRE_Int off[3] = {kOffsets[e][0], kOffsets[e][1], kOffsets[e][2]};
    HYPRE_StructStencilSetElement(m.stencil, e, off);
  }
  HYPRE_StructMatrixCreate(cart, m.hgrid, m.stencil, &m.A);
  HYPRE_StructMatrixInitialize(m.A);
  HYPRE_StructVectorCreate(cart, m.hgrid, &m.b);
  HYPRE_StructVectorCreate(cart, m.hgrid, &m.x);
  HYPRE_StructVectorInitialize(m.b);
  HYPRE_StructVectorInitialize(m.x);
  m.cells.resize(static_cast<std::size_t>(block.count()));
}

HyprePressure::~HyprePressure() {
  Impl& m = impl_;
  const HypreThreads threads(m.params.threads);
  m.destroy_solver();
  HYPRE_StructVectorDestroy(m.x);
  HYPRE_StructVectorDestroy(m.b);
  HYPRE_StructMatrixDestroy(m.A);
  HYPRE_StructStencilDestroy(m.stencil);
  HYPRE_StructGridDestroy(m.hgrid);
}

// Stencil values of A = -div(beta grad) on the block, boundary faces folded into the diagonal.
void HyprePressure::assemble(const std::array<Field, 3>& beta) {
  Impl& m = impl_;
  const Index3 n = beta[0].n();
  m.values.resize(static_cast<std::size_t>(m.block.count()) * 7);
  // every entry of a cell is written by the cell's own row: rows run on the fluid's threads
  for_each_row_parallel(beta[0], {0, 0, 0}, n, m.params.threads, [&](int j, int k, std::ptrdiff_t) {
    double* q = m.values.data() + 7 * (static_cast<std::size_t>(k * n[1] + j) * n[0]);
    for (int i = 0; i < n[0]; ++i, q += 7) {
      std::fill(q, q + 7, 0.0);
      const int idx[3] = {i, j, k};
      for (int a = 0; a < 3; ++a) {
        const double inv_h2 = 1.0 / (m.grid.spacing[a] * m.grid.spacing[a]);
        const bool coupled = m.grid.cells[a] > 1 || !m.params.periodic(a);
        for (int s = 0; s < 2; ++s) {
          int fi = i, fj = j, fk = k;  // the face between the cell and its neighbour
          if (s == 1) (a == 0 ? fi : a == 1 ? fj : fk) += 1;
          const double w = beta[a](fi, fj, fk) * inv_h2;
          const int global = m.block.lo[a] + idx[a] + (s == 0 ? -1 : 1);
          const bool outside = global < 0 || global >= m.grid.cells[a];
          if (outside && !m.params.periodic(a)) {
            // boundary face: Neumann adds nothing; phi = 0 on the face doubles the weight
            if (m.params.boundary[face_id(a, s)].kind == BoundaryKind::atmosphere) q[0] += 2.0 * w;
            continue;
          }
          if (!coupled) continue;
          q[0] += w;
          q[1 + 2 * a + s] = -w;
        }
      }
    }
  });
  // NOTE: without a Dirichlet face the operator is singular and PFMG's cycle breaks PCG down
  // (hypre reports "did not converge" with gamma = 0). Adding the diagonal once more in global
  // cell (0, 0, 0) makes it regular; for a zero-sum rhs the solution is then phi_000 = 0 and
  // solves the singular system exactly (sum the rows: the extra term must vanish).
  if (singular_ && m.block.lo[0] == 0 && m.block.lo[1] == 0 && m.block.lo[2] == 0)
    m.values[0] *= 2.0;
  HYPRE_Int entries[7] = {0, 1, 2, 3, 4, 5, 6};
  HYPRE_StructMatrixSetBoxValues(m.A, m.lower, m.upper, 7, entries, m.values.data());
  HYPRE_StructMatrixAssemble(m.A);
}

// PCG with one PFMG or SMG cycle as preconditioner, set up on the assembled matrix.
void HyprePressure::create_solver() {
  Impl& m = impl_;
  m.destroy_solver();
  m.pcg = create_pcg();
  HYPRE_StructPCGSetTol(m.pcg, m.params.tolerance);
  HYPRE_StructPCGSetMaxIter(m.pcg, m.params.max_iterations);
  HYPRE_StructPCGSetTwoNorm(m.pcg, 1);
  HYPRE_StructPCGSetLogging(m.pcg, 1);
  if (m.params.preconditioner == Preconditioner::pfmg) {
    HYPRE_StructPFMGCreate(m.comm, &m.pre);
    HYPRE_StructPFMGSetMaxIter(m.pre, 1);
    HYPRE_StructPFMGSetTol(m.pre, 0.0);
    HYPRE_StructPFMGSetZeroGuess(m.pre);
    // NOTE: symmetric red-black Gauss-Seidel (2) keeps PCG SPD, but on a periodic axis that
    // PFMG coarsens to 1, 2 or 4 cells the red-black colouring couples a cell to itself and
    // PCG stalls (tests fluid.periodic_axes); weighted Jacobi (1) converges there in as many
    // iterations and costs about 1.4x per iteration, so it is used only with a periodic axis.
    HYPRE_StructPFMGSetRelaxType(m.pre, jacobi_ ? 1 : 2);
    // NOTE: two sweeps before and after the coarse-grid correction, measured on the 64^3 box of
    // bench/fluid_vs_openfoam (in.box3d): 7.9 PCG iterations per solve against 11.4 with one,
    // 12 % less solve time (three sweeps: 7.2 iterations, slower again); the 144^2 dam break:
    // 9.3 against 13.5 iterations, 4 % less fluid time. Weighted Jacobi keeps one (its periodic
    // cases were measured with it).
    const int sweeps = jacobi_ ? 1 : 2;
    HYPRE_StructPFMGSetNumPreRelax(m.pre, sweeps);
    HYPRE_StructPFMGSetNumPostRelax(m.pre, sweeps);
    HYPRE_StructPCGSetPrecond(m.pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, m.pre);
  } else {
    HYPRE_StructSMGCreate(m.comm, &m.pre);
    HYPRE_StructSMGSetMemoryUse(m.pre, 0);
    HYPRE_StructSMGSetMaxIter(m.pre, 1);
    HYPRE_StructSMGSetTol(m.pre, 0.0);
    HYPRE_StructSMGSetZeroGuess(m.pre);
    HYPRE_StructSMGSetNumPreRelax(m.pre, 1);
    HYPRE_StructSMGSetNumPostRelax(m.pre, 1);
    HYPRE_StructPCGSetPrecond(m.pcg, HYPRE_StructSMGSolve, HYPRE_StructSMGSetup, m.pre);
  }
  HYPRE_StructPCGSetup(m.pcg, m.A, m.b, m.x);
}

const char* HyprePressure::description() const {
  if (impl_.params.preconditioner == Preconditioner::smg) return "PCG + SMG" MOVBED_HYPRE_LABEL;
  return jacobi_ ? "PCG + PFMG (weighted Jacobi relaxation: a periodic axis breaks "
                   "red-black)" MOVBED_HYPRE_LABEL
                 : "PCG + PFMG (red-black Gauss-Seidel relaxation)" MOVBED_HYPRE_LABEL;
}

void HyprePressure::set_coefficients(const std::array<Field, 3>& beta) {
  const HypreThreads threads(impl_.params.threads);
  assemble(beta);
  create_solver();
}

SolveStats HyprePressure::solve(const Field& rhs, Field& phi, double tolerance) {
  Impl& m = impl_;
  if (!m.pcg) throw std::logic_error("PressureSolver::solve before set_coefficients");
  const HypreThreads hypre_threads(m.params.threads);
  HYPRE_StructPCGSetTol(m.pcg, tolerance > 0 ? tolerance : m.params.tolerance);
  const Index3 n = rhs.n();
  const int threads = m.params.threads;
  auto row_start = [&](int j, int k) {
    return m.cells.data() + static_cast<std::size_t>(k * n[1] + j) * n[0];
  };
  auto copy_in = [&](const Field& src, double sign, HYPRE_StructVector v) {
    for_each_row_parallel(src, {0, 0, 0}, n, threads, [&](int j, int k, std::ptrdiff_t c) {
      double* q = row_start(j, k);
      for (int i = 0; i < n[0]; ++i) q[i] = sign * src[c + i];
    });
    HYPRE_StructVectorSetBoxValues(v, m.lower, m.upper, m.cells.data());
    HYPRE_StructVectorAssemble(v);
  };
  copy_in(rhs, -1.0, m.b);
  copy_in(phi, 1.0, m.x);
  HYPRE_StructPCGSolve(m.pcg, m.A, m.b, m.x);
  HYPRE_ClearAllErrors();  // not converging is reported through stats, not hypre's flag
  HYPRE_StructVectorGetBoxValues(m.x, m.lower, m.upper, m.cells.data());
  for_each_row_parallel(phi, {0, 0, 0}, n, threads, [&](int j, int k, std::ptrdiff_t c) {
    const double* q = row_start(j, k);
    for (int i = 0; i < n[0]; ++i) phi[c + i] = q[i];
  });
  SolveStats stats;
  HYPRE_Int iterations = 0;
  HYPRE_StructPCGGetNumIterations(m.pcg, &iterations);
  HYPRE_StructPCGGetFinalRelativeResidualNorm(m.pcg, &stats.residual);
  stats.iterations = static_cast<int>(iterations);
  return stats;
}

}  // namespace movbed::fluid::detail::MOVBED_HYPRE_NS
