// Boundary conditions: fill the ghost layers and boundary faces of a block's physical faces
// (periodic and inter-rank ghosts come from the halo exchange, which must run first).
//   wall        u_n = 0, tangential ghost 2 U_wall - u (no slip, optionally moving)
//   slip        u_n = 0, tangential ghost = mirror (zero shear)
//   inflow      u_n = inflow velocity on the wetted part (by velocity or Q / wetted area),
//               tangential 0, f = 1 below the inflow depth
//   outflow     zero normal gradient of u and f (the solver rescales u_n to balance inflow
//               when there is no atmosphere face)
//   atmosphere  zero gradient of u; phi = 0 on the face in the pressure solve; f: zero gradient
//               for the mixture, air (f = 0) for the VOF fluxes, so what enters is air
#pragma once

#include <array>

#include "movbed/fluid/block_geometry.h"
#include "movbed/fluid/field.h"
#include "movbed/fluid/params.h"

namespace movbed::fluid::bc {

// Wetted fraction of the boundary cell (j, k) of face `face` for an inflow with `depth` (the
// water below depth, the bed's pores below `bottom` included), the fraction of the cell face
// the inflow enters through (between bottom and depth), and the inflow velocity into the
// domain (m/s) there.
double inflow_wet_fraction(const BlockGeometry& g, const Params& p, int face, int i, int j, int k);
double inflow_open_fraction(const BlockGeometry& g, const Params& p, int face, int i, int j, int k);
// The water fraction of an inflow ghost cell: 1 where its face lets water in (the band between
// bottom and depth carries water only, also in its partly wet top cell, so that the water flux is
// the discharge), else its wet fraction (water below the depth: the closed pores below the
// bottom; air above).
double inflow_water_fraction(const BlockGeometry& g, const Params& p, int face, int i, int j,
                             int k);
double inflow_speed(const BlockGeometry& g, const Params& p, int face);

// With `projected` (u just projected), the normal velocity on outflow and atmosphere faces is
// kept (the projection made it consistent with div u = 0); only the ghosts beyond are filled.
void apply_velocity(const BlockGeometry& g, const Params& p, std::array<Field, 3>& u,
                    bool projected = false);
// Which ghost values a cell field gets on the physical faces.
enum class ScalarGhosts {
  mirror,    // zero gradient on every face (nu_t, alpha_s)
  water,     // f for the mixture: inflow faces inflow_water_fraction, else mirror
  transport  // f for the VOF fluxes: as `water`, but air (0) beyond atmosphere faces
};
void apply_scalar(const BlockGeometry& g, const Params& p, Field& q,
                  ScalarGhosts kind = ScalarGhosts::mirror);
// phi ghosts for the gradient correction: mirror on Neumann faces, -phi on atmosphere faces.
void apply_pressure(const BlockGeometry& g, const Params& p, Field& phi);

}  // namespace movbed::fluid::bc
