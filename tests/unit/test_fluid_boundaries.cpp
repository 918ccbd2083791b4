// Boundary conditions and the subgrid model of the fluid, against closed forms:
// - inflow by velocity at xlo, outflow (or an open atmosphere face) at xhi, walls elsewhere
//   (single phase): after 20 steps the volume flux through every x-plane equals U times the inlet
//   area, and |div u| h / U < 1e-9 in every cell, the boundary cells included;
// - inflow by discharge Q and depth h (two phases, open top): the inlet face carries exactly Q,
//   and so does the VOF flux (the water entering); the inlet ghost cells hold water where the
//   face lets water in (the partly wet top cell too) and air above; with a bottom b the water
//   enters between b and h only (zero normal velocity below b, where the ghosts still hold water);
// - a uniform pressure gradient G = rho g_x holds a fluid at rest under a gravity tilted along
//   a periodic axis (the air of a tilted flume), which without it accelerates at g_x;
// - Smagorinsky on u = gamma z: nu_t = (C_s Delta)^2 gamma, and with van Driest damping
//   nu_t (1 - exp(-y+/A+))^2, y+ = y sqrt(nu gamma) / nu.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>

#include "../../fluid/src/bc/boundary.h"
#include "../../fluid/src/kernels/kernels.h"
#include "movbed/fluid/solver.h"

namespace movbed::fluid {
namespace {

int ranks() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

double max_divergence(Solver& s) {
  const BlockGeometry& g = s.geometry();
  double worst = 0;
  for_each(s.state().p, {0, 0, 0}, g.n, [&](int i, int j, int k, std::ptrdiff_t) {
    double d = 0;
    for (int a = 0; a < 3; ++a) {
      const int hi[3] = {i + (a == 0), j + (a == 1), k + (a == 2)};
      d += (s.state().u[a](hi[0], hi[1], hi[2]) - s.state().u[a](i, j, k)) / g.grid.spacing[a];
    }
    worst = std::max(worst, std::fabs(d) * g.grid.spacing[0]);
  });
  return s.comm().max(worst);
}

void through_flow(BoundaryKind outlet) {
  const Grid grid = Grid::on_box({0, 0, 0}, {0.4, 0.1, 0.1}, {16, 4, 4});
  Params p;
  p.vof = VofScheme::none;
  p.gravity = {0, 0, 0};
  p.boundary[face_id(0, 0)].kind = BoundaryKind::inflow;
  p.boundary[face_id(0, 0)].inflow_velocity = 0.2;
  p.boundary[face_id(0, 1)].kind = outlet;
  p.tolerance = 1e-12;
  Solver s(MPI_COMM_WORLD, grid, Decomposition::even(grid, {ranks(), 1, 1}), p);
  s.initialise();
  for (int n = 0; n < 20; ++n) s.step(s.stable_dt());
  const BlockGeometry& g = s.geometry();
  const double area = grid.spacing[1] * grid.spacing[2];
  const double expected = 0.2 * 0.1 * 0.1;
  for (int i = 0; i <= g.n[0]; ++i) {
    double flux = 0;
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j) flux += s.state().u[0](i, j, k) * area;
    EXPECT_NEAR(flux, expected, 1e-9 * expected) << "x-plane " << g.block.lo[0] + i;
  }
  EXPECT_LT(max_divergence(s) / 0.2, 1e-9);
}

TEST(FluidBoundaries, InflowVelocityOutflowKeepsTheFlux) {
  through_flow(BoundaryKind::outflow);
}
TEST(FluidBoundaries, InflowThroughAnOpenFace) {
  through_flow(BoundaryKind::atmosphere);
}

// A two-phase box with an open top and an inflow of 0.002 m^3/s by discharge below `depth`
// (above `bottom`), after one step: on the rank that holds the inlet, the inlet face carries
// exactly the discharge, and check(state) looks at the face and its ghosts.
template <class Check>
void inflow_by_discharge(double depth, double bottom, Check&& check) {
  const Grid grid = Grid::on_box({0, 0, 0}, {0.4, 0.1, 0.2}, {16, 2, 8});
  Params p;
  p.boundary[face_id(0, 0)].kind = BoundaryKind::inflow;
  p.boundary[face_id(0, 0)].discharge = 0.002;  // m^3/s
  p.boundary[face_id(0, 0)].depth = depth;
  p.boundary[face_id(0, 0)].bottom = bottom;
  p.boundary[face_id(0, 1)].kind = BoundaryKind::outflow;
  p.boundary[face_id(2, 1)].kind = BoundaryKind::atmosphere;
  Solver s(MPI_COMM_WORLD, grid, Decomposition::even(grid, {ranks(), 1, 1}), p);
  s.initialise();
  s.step(1e-3);
  const BlockGeometry& g = s.geometry();
  if (!g.physical[0][0]) return;  // the inlet lies on the first rank
  double q = 0;
  const double area = grid.spacing[1] * grid.spacing[2];
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j) q += s.state().u[0](0, j, k) * area;
  EXPECT_NEAR(q, 0.002, 1e-12);
  // the water that entered (the VOF fluxes through the inlet) is the discharge too
  EXPECT_NEAR(s.water_budget().inflow, 0.002 * 1e-3, 1e-12 * 0.002 * 1e-3);
  check(s.state());
}

TEST(FluidBoundaries, InflowByDischargeAndDepth) {
  inflow_by_discharge(0.0625, 0.0, [](const State& st) {  // 2.5 cells of 0.025 m
    EXPECT_DOUBLE_EQ(st.f(-1, 0, 0), 1.0);
    EXPECT_DOUBLE_EQ(st.f(-1, 0, 2), 1.0);  // half wet, but what enters there is water
    EXPECT_DOUBLE_EQ(st.f(-1, 0, 3), 0.0);
  });
}

TEST(FluidBoundaries, InflowAboveABottom) {
  // 4.5 cells of water, the lowest 1.5 closed: 3 cells of open face
  inflow_by_discharge(0.1125, 0.0375, [](const State& st) {
    const double speed = 0.002 / (0.1 * 0.075);
    EXPECT_DOUBLE_EQ(st.u[0](0, 0, 0), 0.0);            // below the bottom
    EXPECT_NEAR(st.u[0](0, 0, 1), 0.5 * speed, 1e-12);  // half open
    EXPECT_NEAR(st.u[0](0, 1, 2), speed, 1e-12);
    EXPECT_NEAR(st.u[0](0, 0, 4), 0.5 * speed, 1e-12);  // half wet
    EXPECT_DOUBLE_EQ(st.f(-1, 0, 0), 1.0);              // water stands below the bottom
    EXPECT_DOUBLE_EQ(st.f(-1, 0, 4), 1.0);              // half wet: water enters
    EXPECT_DOUBLE_EQ(st.f(-1, 0, 5), 0.0);              // above the depth: air
  });
}

double speed_after_tilted_gravity(double pressure_gradient) {
  const Grid grid = Grid::on_box({0, 0, 0}, {0.2, 0.1, 0.1}, {8, 4, 4});
  Params p;
  p.vof = VofScheme::none;  // one fluid, of the air's density
  p.water = {1.2, 1.8e-5};
  p.gravity = {0.392, 0, -9.802};
  p.pressure_gradient = {pressure_gradient, 0, 0};
  p.boundary[face_id(0, 0)].kind = p.boundary[face_id(0, 1)].kind = BoundaryKind::periodic;
  p.boundary[face_id(1, 0)].kind = p.boundary[face_id(1, 1)].kind = BoundaryKind::periodic;
  p.tolerance = 1e-12;
  Solver s(MPI_COMM_WORLD, grid, Decomposition::even(grid, {ranks(), 1, 1}), p);
  s.initialise();
  for (int n = 0; n < 10; ++n) s.step(1e-3);
  return s.max_velocity();
}

TEST(FluidBoundaries, PressureGradientHoldsTheAirOfATiltedBox) {
  EXPECT_NEAR(speed_after_tilted_gravity(0.0), 0.392 * 1e-2, 1e-9);  // g_x t, free
  EXPECT_LT(speed_after_tilted_gravity(1.2 * 0.392), 1e-12);         // held by G = rho g_x
}

TEST(FluidSgs, SmagorinskyInSimpleShear) {
  const Grid grid = Grid::on_box({0, 0, 0}, {1, 1, 1}, {8, 8, 8});
  Params p;
  p.les = LesModel::smagorinsky;
  p.c_s = 0.17;
  const BlockGeometry g(grid, Decomposition::even(grid, {1, 1, 1}).block({0, 0, 0}), p);
  std::array<Field, 3> u;
  for (Field& f : u) f = Field(g.n, kHalo);
  const double gamma = 3.0, h = 1.0 / 8;
  for (std::size_t c = 0; c < u[0].size(); ++c) u[0].data()[c] = 0;
  for_each(u[0], {-2, -2, -2}, {10, 10, 10},
           [&](int, int, int k, std::ptrdiff_t c) { u[0][c] = gamma * (k + 0.5) * h; });
  Field nu_t(g.n, kHalo);
  kernels::smagorinsky(g, p, u, nu_t);
  const double plain = std::pow(p.c_s * h, 2) * gamma;
  EXPECT_NEAR(nu_t(3, 4, 5), plain, 1e-12 * plain);
  p.van_driest = true;
  kernels::smagorinsky(g, p, u, nu_t);
  const double nu = p.water.mu / p.water.rho, y = 2.5 * h;  // cell k = 2 from the floor
  const double damping = 1.0 - std::exp(-(y * std::sqrt(nu * gamma) / nu) / p.a_plus);
  EXPECT_NEAR(nu_t(3, 4, 2), plain * damping * damping, 1e-12 * plain);
}

}  // namespace
}  // namespace movbed::fluid
