// Covered faces and the per-sphere force and torque (see covered_faces.h).
#include "movbed/coupler/covered_faces.h"

namespace movbed::coupler {

void build_covered_faces(const fluid::BlockGeometry& g, const SolidFraction& sf,
                         const Spheres& spheres, CoveredFaces& out) {
  out.faces.clear();
  out.owner.clear();
  out.position.clear();
  out.centroid.clear();
  const fluid::Field& alpha = sf.alpha;
  for (int a = 0; a < 3; ++a) {
    if (!g.active[a]) continue;
    const std::ptrdiff_t sa = alpha.stride(a);
    fluid::for_each(alpha, g.face_lo(a), g.face_hi(a), [&](int i, int j, int k, std::ptrdiff_t c) {
      const int ia = a == 0 ? i : a == 1 ? j : k;
      // NOTE: the half of a boundary cell next to a physical boundary face (whose velocity the
      // wall or inlet sets) joins the cell's interior face, so that the faces still hold all the
      // solid volume: a clump resting on the floor keeps its buoyancy. Such a face can hold up
      // to 1.5 face volumes of solid; it is kept whole (the forcing caps its weight at 1).
      const double lo = g.physical[a][0] && ia == 1 ? 1.0 : 0.5;
      const double hi = g.physical[a][1] && ia == g.n[a] - 1 ? 1.0 : 0.5;
      const double below = lo * alpha[c - sa], above = hi * alpha[c], alpha_q = below + above;
      if (alpha_q <= 0.0) return;
      const std::ptrdiff_t cell = sf.share[c] >= sf.share[c - sa] ? c : c - sa;
      const int owner = sf.owner[static_cast<std::size_t>(cell)];
      if (owner < 0) return;  // unreachable: a cell with solid has an owner
      fluid::Real3 x = g.centre(i, j, k);
      x[a] -= 0.5 * g.grid.spacing[a];  // the lower a-face of cell (i, j, k)
      // the centroid of the face's solid: each cell's solid at its own centroid, split between
      // its two a-faces as alpha_q splits it
      fluid::Real3 y = x;
      for (int b = 0; b < 3; ++b)
        y[b] += (lo * sf.moment[b][c - sa] + hi * sf.moment[b][c]) / alpha_q;
      y[a] += 0.5 * g.grid.spacing[a] * (above - below) / alpha_q;
      out.faces.add(a, c, alpha_q, spheres.rigid_velocity(owner, x)[a]);
      out.owner.push_back(owner);
      out.position.insert(out.position.end(), x.begin(), x.end());
      out.centroid.insert(out.centroid.end(), y.begin(), y.end());
    });
  }
}

void sphere_forces(const CoveredFaces& cf, const Spheres& spheres, double duration,
                   std::vector<double>& force, std::vector<double>& torque) {
  force.assign(3 * spheres.size(), 0.0);
  torque.assign(3 * spheres.size(), 0.0);
  const double inv_t = 1.0 / duration;
  for (std::size_t q = 0; q < cf.size(); ++q) {
    const int i = cf.owner[q], a = cf.faces.axis[q];
    const double m = cf.faces.momentum[q] * inv_t, body = cf.faces.body[q] * inv_t;
    force[3 * i + a] += m;
    // (arm x e_a) f: components b = a + 1 and c = a + 2 (cyclic) are arm_c f and -arm_b f; the
    // exchange with the fluid at the face centre, the weight at the solid's centroid
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const double* face = &cf.position[3 * q];
    const double* solid = &cf.centroid[3 * q];
    const double centre[3] = {spheres.x[i], spheres.y[i], spheres.z[i]};
    torque[3 * i + b] += (face[c] - centre[c]) * (m - body) + (solid[c] - centre[c]) * body;
    torque[3 * i + c] -= (face[b] - centre[b]) * (m - body) + (solid[b] - centre[b]) * body;
  }
}

}  // namespace movbed::coupler
