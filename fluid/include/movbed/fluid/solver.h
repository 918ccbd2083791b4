// The one-fluid LES/VOF solver on one rank's block. One time step is an ordered list of stages
// (solver.cpp, Solver::step):
//   1. vof        advance f with u^n (directional THINC/WLIC or donor-cell sweeps, sub-cycled
//                 so that every sweep has Courant number <= 0.5), f in [0, 1]
//   2. sgs        nu_t (Smagorinsky) from u^n
//   3. mixture    rho, mu_eff from f^{n+1} and nu_t; beta = 1/rho on faces; matrix
//   4. momentum   three SSP-RK3 stages (Shu & Osher 1988), each
//                   u* = combination of u^n and u^(s-1) + dt L(u^(s-1)),
//                   L(u) = -div(u u) + (1/rho) div(mu_eff (grad u + grad u^T)) + g + accel
//                 with accel (State::accel) a body acceleration field (e.g. a slope);
//   4b. forcing   last stage, with particles (set_solids): direct forcing of the covered faces
//                 towards the rigid particle velocity (immersed.h): the only place where
//                 particles act on the fluid;
//   5. project    each stage (projections 3) or the last (projections 1; the first two add
//                 dt times the pressure acceleration -beta^n grad p^n of the step's start):
//                 div(beta grad phi) = div u*,  u = u* - beta grad phi,
//                 p = phi / (c_s dt) with c_s the stage weight (hypre PCG, pressure.h)
//   6. check      a NaN (also looked for in u* before each projection, where it still marks
//                 its cell, and in the pressure right-hand side), a Courant number above
//                 max(1, 2 cfl) after the step, or a water volume that leaves its budget
//                 (initial + inflow - outflow through the physical faces) stops the run with
//                 the step, cell and field; so does a stable step below dt_min (advance_to).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "movbed/fluid/block_geometry.h"
#include "movbed/fluid/halo.h"
#include "movbed/fluid/immersed.h"
#include "movbed/fluid/pressure.h"
#include "movbed/fluid/stage_clock.h"
#include "movbed/fluid/state.h"

namespace movbed::fluid {

// A run that cannot go on (NaN, Courant explosion): the message names step, cell and field and
// is the same on every rank.
class FluidError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Water bookkeeping since initialise(), m^3, global: the volume then, what entered and left
// through the physical faces (VOF fluxes), and what keeping f bounded clipped (|change|).
struct WaterBudget {
  double initial = 0, inflow = 0, outflow = 0, clipped = 0;
  double expected() const { return initial + inflow - outflow; }
};

struct StepReport {
  double dt = 0;        // s
  double courant = 0;   // advective Courant number of the step (sum over axes)
  int iterations = 0;   // pressure iterations, summed over the RK stages
  double residual = 0;  // final relative residual of the last stage's solve
  int vof_substeps = 0;
  double clipped = 0;  // water volume clipped to keep f bounded, m^3 (global)
  double water = 0;    // water volume after the step, m^3 (VOF only)
  double balance = 0;  // water - budget.expected(), m^3 (VOF only)
};

// Wall time per stage, s, accumulated since construction (for the benchmark's cost shares).
// Each row is exclusive: the halo exchanges and global reductions a stage calls are in `halo`
// and `reductions`, the checks it makes (NaN, Courant number, time step) in `check`.
struct StageTimes {
  double vof = 0, sgs = 0, mixture = 0, pressure_setup = 0, momentum = 0, forcing = 0,
         pressure_solve = 0, projection = 0, check = 0, halo = 0, reductions = 0;
  double total() const {
    return vof + sgs + mixture + pressure_setup + momentum + forcing + pressure_solve + projection +
           check + halo + reductions;
  }
};

// Pressure solves since construction and their PCG iterations: all of them, and those of the
// last RK stage (the solve that sets div u).
struct SolveCounts {
  std::int64_t solves = 0, iterations = 0, last_stage_solves = 0, last_stage_iterations = 0;
};

class Solver {
 public:
  Solver(MPI_Comm comm, const Grid& grid, const Decomposition& decomposition, const Params& params);
  ~Solver();

  State& state() { return state_; }
  const State& state() const { return state_; }
  const BlockGeometry& geometry() const { return geometry_; }
  const Params& params() const { return params_; }
  HaloExchange& comm() { return *halo_; }
  const PressureSolver& pressure() const { return *pressure_; }

  // After the initial f and u are set: fills ghosts and, with `project_velocity`, makes u
  // divergence free and solves for the pressure of that state (the first step's pressure
  // estimate). Call once before the first step; after reading a restart call it with false,
  // so that the run continues exactly.
  void initialise(bool project_velocity = true);
  // The faces that particles cover (immersed.h), forced at stage 4b of every step and
  // accumulating their exchanged momentum; nullptr: no particles. Not owned.
  void set_solids(SolidFaces* solids) { solids_ = solids; }
  // Sets s.momentum to the force (N) on the solid part of each face at the current state,
  // alpha (rho L(u) - grad p) dV: the coupler's force before the first interval.
  void solid_force(SolidFaces& s);
  // out[q] = alpha_q rho_q u_q dV (N s): the momentum of the virtual fluid of each face.
  void solid_momentum(const SolidFaces& s, std::vector<double>& out) const;
  // Largest stable step: min(cfl / advective rate, viscous limit, sqrt-gravity limit, dt_max,
  // 1.2 times the previous stable step). Remembers the result for the growth limit.
  double stable_dt();
  // The step stable_dt() would give now, without remembering it (collective): what the next
  // step may be, for a caller that chooses its interval (the coupler).
  double next_stable_dt();
  StepReport step(double dt);
  // Steps until time t_end (the last step shortened to land on it), calling on_step (if set)
  // after every step; returns the last report.
  StepReport advance_to(double t_end,
                        const std::function<void(const StepReport&)>& on_step = nullptr);

  double water_volume();  // m^3, global
  // Momentum of the fluid, sum of rho u dV over the faces the block updates (global, kg m/s),
  // less the solid part alpha rho u dV of the faces in `solids` (the virtual fluid inside
  // particles), so that fluid + particles is the momentum of the whole system.
  Real3 momentum(const SolidFaces* solids = nullptr);
  // Largest |u_a| over the block's faces and components (global, m/s).
  double max_velocity();
  const WaterBudget& water_budget() const { return budget_; }
  // Smallest stable step before the run stops: Params::dt_min, or 1e-6 of the first stable
  // step of this run (0 before the first step).
  double dt_min() const { return dt_min_; }
  StageTimes times() const;
  const SolveCounts& solve_counts() const { return solve_counts_; }
  double previous_dt() const { return dt_previous_; }  // last stable step (restart)
  void set_previous_dt(double dt) { dt_previous_ = dt; }

 private:
  struct Work;
  void fill_velocity(std::array<Field, 3>& u, bool projected = false);
  void update_mixture();
  SolveStats project(std::array<Field, 3>& u, double weight_dt, double tolerance = 0);
  void subtract_gradient(const Field& phi, std::array<Field, 3>& u);
  void save_pressure_acceleration();
  double viscous_limit() const;  // the explicit-diffusion step limit, times 1 / rate
  void momentum_rhs(std::array<Field, 3>& u, std::array<Field, 3>& rhs);
  int advect_vof(double dt, double& clipped);
  void check_state(StepReport& report);
  void check_time_step(double dt);
  void check_divergence(const Field& div);
  void check_velocity(int stage);
  void check_pressure(const SolveStats& stats);
  bool find_non_finite(int fields, const char* when, std::ostringstream& message);
  void stop_if(bool bad, const std::ostringstream& message);
  bool balance_outflow(std::array<Field, 3>& u);  // true if it changed u

  Params params_;
  BlockGeometry geometry_;
  std::unique_ptr<HaloExchange> halo_;
  std::unique_ptr<PressureSolver> pressure_;
  State state_;
  std::unique_ptr<Work> work_;
  SolidFaces* solids_ = nullptr;
  double dt_previous_ = 0;
  double dt_min_ = 0;
  WaterBudget budget_;
  bool matrix_ready_ = false;
  StageTimes times_;
  StageClock clock_;
  SolveCounts solve_counts_;
};

}  // namespace movbed::fluid
