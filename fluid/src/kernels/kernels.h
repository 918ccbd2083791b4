// Pure kernels of the fluid step (no MPI, no I/O, no hypre). Each works on the owned faces or
// cells of one block and reads ghosts that the caller has filled to width 2 (kHalo).
#pragma once

#include <array>
#include <vector>

#include "movbed/fluid/block_geometry.h"
#include "movbed/fluid/field.h"
#include "movbed/fluid/immersed.h"
#include "movbed/fluid/params.h"

namespace movbed::fluid::kernels {

using Vec = std::array<Field, 3>;

// rho = f rho_w + (1 - f) rho_a, likewise mu_mix; mu_eff = mu_mix + rho nu_t; on every cell
// including ghosts. Particles are not part of the mixture: the fluid fills their volume as
// virtual fluid driven to the rigid motion (docs/theory/coupling.md).
void mixture(const Params& p, const Field& f, const Field& nu_t, Field& rho, Field& mu_eff);

// beta_a = 1/rho on a-faces, rho of the face the mean of its two cells; faces 0..n.
void face_beta(const BlockGeometry& g, const Field& rho, Vec& beta);

// The viscosity on the cell edges parallel to axis k (edge[k]; lower corner of cell e in the
// two other axes): the harmonic mean of the four cells around the edge, so that an edge of the
// free surface carries the air's viscosity, not the water's (continuity of the shear stress
// across the interface; with the arithmetic mean an air face next to the water would carry a
// quarter of the water's eddy viscosity divided by the air's density). Every edge whose four
// cells are in the block (ghosts included).
void edge_viscosity(const BlockGeometry& g, const Field& mu_eff, Vec& edge);

// The momentum rate on the faces the momentum equation updates (the other entries of rhs are
// not written):
//   rhs_a = -div(u u_a) + beta_a div(mu_eff (grad u + grad u^T))_a + g_a - beta_a G_a + accel_a.
// Advection in flux form with transport velocities averaged to the control-volume faces and
// TVD-limited QUICK, QUICK (Leonard 1979) or central values (p.momentum); normal stresses with
// the cell mu_eff, shear stresses with the edge viscosity of edge_viscosity; G the uniform
// pressure gradient (p.pressure_gradient) over the face density, accel the external
// acceleration. One pass over the faces.
void momentum_rate(const BlockGeometry& g, const Params& p, const Vec& u, const Field& mu_eff,
                   const Vec& edge, const Vec& beta, const Vec& accel, Vec& rhs);

// nu_t = (C_s Delta D)^2 |S|, |S| = sqrt(2 S:S), Delta = cube root of the cell volume over the
// active axes, D = 1 - exp(-y+/A+) with van Driest damping (y+ from the local strain, NOTE in
// the .cpp), else 1. Owned cells.
void smagorinsky(const BlockGeometry& g, const Params& p, const Vec& u, Field& nu_t);

// div u on owned cells, 1/s.
void divergence(const BlockGeometry& g, const Vec& u, Field& div);

// u_a -= beta_a d(phi)/dx_a on the faces in [lo(a), hi(a)) (the updated faces plus open faces).
void subtract_gradient(const BlockGeometry& g, const Field& phi, const Vec& beta,
                       const std::array<Index3, 3>& lo, const std::array<Index3, 3>& hi, Vec& u);

// Largest advective rate max_cell sum_a (|u_a,lo| + |u_a,hi|) / (2 h_a) (1/s; dt times it is the
// Courant number as OpenFOAM defines it), over owned cells, and viscous rate
// max_face sum_a 2 nu/h_a^2 with nu = beta times the largest viscosity in the face's stresses
// (its two cells and its four edges), over the updated faces.
double advective_rate(const BlockGeometry& g, const Vec& u, Index3* where = nullptr);
double viscous_rate(const BlockGeometry& g, const Field& mu_eff, const Vec& edge, const Vec& beta);
double max_axis_courant(const BlockGeometry& g, const Vec& u, double dt);

// Water volumes (cell units) of one VOF sweep: clipped to keep f bounded, and crossing the
// block's physical boundary faces into and out of the domain.
struct VofVolumes {
  double clipped = 0, inflow = 0, outflow = 0;
  VofVolumes& operator+=(const VofVolumes& o) {
    clipped += o.clipped, inflow += o.inflow, outflow += o.outflow;
    return *this;
  }
};

// One directional VOF sweep along axis a over owned cells (Weymouth & Yue 2010 split form):
//   f_new = f - (F_{i+1/2} - F_{i-1/2}) + f_c (C_{i+1/2} - C_{i-1/2}),   C = u_a dt / h_a,
// F the volume (in cell units) crossing a face: donor-cell upwind f_D C, or THINC/WLIC
// (Xiao et al. 2005, Yokoi 2007). f_c = 1 where f > 1/2 at the start of the step. f is
// bounded by [0, 1]. Precondition: ghosts of f filled for transport (what enters through a
// physical face is its ghost's water). scratch and row_sums: work space.
VofVolumes vof_sweep(const BlockGeometry& g, VofScheme scheme, double beta_thinc, int a,
                     const Field& u_a, double dt, const Field& f_c, Field& f, Field& scratch,
                     std::vector<double>& row_sums);

// Immersed solids (immersed.h). The face density is rho_q = 1/beta_q; dV the cell volume.
// M_q += sign rho_q alpha_q u_q dV (the solid part's momentum at the start, sign -1, and the
// end, +1, of a step) and M_q -= dt rho_q alpha_q (g_a + accel_a) dV (its weight in the step;
// B_q, the body-force part, takes the same).
void add_solid_momentum(const Vec& u, const Vec& beta, double dV, double sign, SolidFaces& s);
void subtract_solid_body_force(const Real3& gravity, const Vec& accel, const Vec& beta, double dV,
                               double dt, SolidFaces& s);

// Direct forcing of one RK stage on the predicted u* (before its projection), with the
// pressure estimate phi_est = stage_dt p of the projection to come:
//   delta_q = alpha_q (u_s,q - u*_q + beta_q (phi_est(c) - phi_est(c - s_a)) / h_a),
//   u*_q += delta_q,   M_q -= weight rho_q delta_q dV.
// Precondition: ghosts of p filled (the last projection's). Owned faces only.
void apply_direct_forcing(const BlockGeometry& g, const Field& p, const Vec& beta, double stage_dt,
                          double weight, SolidFaces& s, Vec& u);

// The force density on the solid part at the current state, for a coupling interval that
// starts without a step behind it: M_q = alpha_q (rho_q (rhs_q - g_a - accel_a) - dp/dx_a) dV
// (N), rhs the momentum right-hand side with gravity (L(u) + g + accel), p with ghosts filled;
// B_q = -alpha_q rho_q (g_a + accel_a) dV, its body-force part.
void solid_force_density(const BlockGeometry& g, const Field& p, const Vec& rhs, const Vec& beta,
                         const Real3& gravity, const Vec& accel, SolidFaces& s);

}  // namespace movbed::fluid::kernels
