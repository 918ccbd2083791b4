// Between the solid fraction and the fluid's forcing: the MAC faces that particles cover, with
// their rigid target velocity and the sphere that receives their momentum, and the conversion
// of that momentum into a force and a torque per sphere (docs/theory/coupling.md).
//
//   alpha_q = (alpha(c - e_a) + alpha(c)) / 2   on the a-face between cells c - e_a and c
//             (a cell next to a physical boundary face gives all of its solid to its other face),
//   u_s,q   = v_i + w_i x (x_q - x_i),  i the owner of the cell of the two with more solid,
//             x_q the face's centre,
//   y_q     = the centroid of the face's solid: the two cells' solid centroids (x_c + m / alpha,
//             solid_fraction.h) weighted as alpha_q weights their fractions,
//   F_i     = sum_{q of i} M_q e_a / T,
//   tau_i   = sum_{q of i} [(x_q - x_i) x e_a (M_q - B_q) + (y_q - x_i) x e_a B_q] / T,
//
// T the coupling interval, M_q the momentum exchanged by face q and B_q its body-force part,
// the weight of the face's virtual fluid (fluid/immersed.h): the exchange with the fluid acts at
// the face, the weight at the centre of mass of what it weighs. The faces of an axis hold every
// cell's solid once, so sum_q alpha_q y_q is the mapped solid's first moment and a uniform body
// force (the buoyancy in still water: M_q = B_q, proportional to alpha_q) has no torque about
// the mapped solid's centroid; with x_q as its arm a clump lying across a few cells got a
// spurious torque (docs/theory/coupling.md, "Torque arms"). Torque is about each sphere's
// centre, so that a clump's body sum  sum_i [(x_i - x_cm) x F_i + tau_i]  equals the face sum
// about x_cm exactly.
#pragma once

#include <vector>

#include "movbed/coupler/solid_fraction.h"
#include "movbed/coupler/spheres.h"
#include "movbed/fluid/block_geometry.h"
#include "movbed/fluid/immersed.h"

namespace movbed::coupler {

struct CoveredFaces {
  fluid::SolidFaces faces;       // what the fluid solver forces
  std::vector<int> owner;        // per face: the sphere that receives its momentum
  std::vector<double> position;  // per face: x, y, z of the face centre x_q, m
  std::vector<double> centroid;  // per face: x, y, z of its solid's centroid y_q, m
  std::size_t size() const { return owner.size(); }
};

// The covered faces among those the momentum equation updates (block faces on a physical
// boundary excluded), for the active axes. Precondition: `sf` mapped for `spheres`.
void build_covered_faces(const fluid::BlockGeometry& g, const SolidFraction& sf,
                         const Spheres& spheres, CoveredFaces& out);

// force[3 i + a] and torque[3 i + a] (N, N m) of every sphere i from the faces' momentum M_q
// exchanged over an interval of `duration` s (set, not added; spheres without faces get 0).
void sphere_forces(const CoveredFaces& cf, const Spheres& spheres, double duration,
                   std::vector<double>& force, std::vector<double>& torque);

}  // namespace movbed::coupler
