// Particles -> fluid: the solid volume fraction alpha_s of every cell of a block (and one ghost
// layer) from the spheres the rank sees, each clump's spheres taken as their union (overlaps
// counted once), and the sphere that covers each cell (docs/theory/coupling.md, "Solid
// fraction").
//
//   alpha(cell) = min(1, sum over clumps B of |cell ∩ (U_{i in B} sphere_i)| / |cell|)
//
// A cell is classified against each sphere by the signed distance of its centre,
// d_i = |x_c - x_i| - r_i: inside (d_i <= -h/2, h the cell diagonal), outside (d_i >= h/2) or
// cut. A cut cell is integrated exactly along z and by the midpoint rule on m x m columns in
// x and y: the union of the spheres' chords in each column is a union of intervals. m is
// chosen from the smallest radius r of the clump, m = ceil(14 dx / r) in [1, 8] (tests: a
// clump's summed volume within 0.5 % of its exact volume at D/dx >= 4). The same quadrature
// gives the first moment of each cell's solid about the cell centre,
//
//   m(cell) = sum over clumps B of  int_{cell ∩ U_B} (x - x_c) dV / |cell|     (m; 0 inside),
//
// so that x_c + m / alpha is the centroid of the solid in the cell: the covered faces apply the
// weight of their virtual fluid there (covered_faces.h), which makes the torque of the buoyancy
// in still water vanish about the mapped solid's centroid.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "movbed/coupler/spheres.h"
#include "movbed/fluid/block_geometry.h"
#include "movbed/fluid/field.h"
#include "movbed/fluid/state.h"

namespace movbed::coupler {

struct SolidFraction {
  fluid::Field alpha;      // solid fraction, on the block and one ghost layer
  std::vector<int> owner;  // per Field::index: the sphere covering the cell (-1: none); of the
                           // clump with the largest fraction there, the sphere whose centre is
                           // deepest inside (smallest d_i)
  fluid::Field share;      // the owner clump's own fraction of the cell (scratch)
  std::array<fluid::Field, 3> moment;  // per axis: the first moment m(cell) above (m)
};

struct MappingStats {
  std::int64_t clumps = 0;     // connected clumps (periodic images counted apart)
  std::int64_t cells = 0;      // cells tested against a clump
  std::int64_t cut_cells = 0;  // cells integrated by columns
  std::int64_t columns = 0;    // columns integrated
};

// Fills `out` (sized to the block with fluid::kHalo ghost layers on first use). Clumps are the
// connected groups of overlapping spheres with one body key, so the periodic images of one
// body are separate clumps.
MappingStats map_solid_fraction(const fluid::BlockGeometry& g, const Spheres& spheres,
                                SolidFraction& out);

// The columns per axis used for a clump whose smallest sphere has radius r on cells of edge dx.
int columns_per_axis(double r_min, double dx);

// Volume of the ball of radius r centred at height z below the plane at height `plane` (the
// spherical cap, 0 ... 4/3 pi r^3): the part of a sphere under a fluid grid's floor (fix
// movbed/fluid zrange), where the water is taken at rest.
double volume_below(double z, double r, double plane);

// The fraction of sphere `self`'s part below `plane` that is its own share of its clump's
// union: each point of the union shared equally among the clump's spheres that cover it (as
// LIGGGHTS' volumeweight shares the whole union), by the midpoint rule on n x n x n points
// over self's bounding box below the plane (1 where no other sphere of the clump overlaps it
// there). `clump` lists the clump's sphere indices (self may be among them). Times
// volume_below: self's share of the union's volume below the plane; summed over the clump's
// spheres, the union's volume below it (to the quadrature's error on the overlaps).
double own_fraction_below(const Spheres& s, const std::vector<int>& clump, int self, double plane,
                          int n);

}  // namespace movbed::coupler
