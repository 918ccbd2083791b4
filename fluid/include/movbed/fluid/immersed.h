// Faces covered by particles: the immersed solids of the coupler (docs/theory/coupling.md).
// Volume-fraction direct forcing (Kajishima et al. 2001, once per step on the last RK stage; the
// forcing on the predicted velocity with the pressure of the last solve, Uhlmann 2005) drives
// each covered MAC face towards the rigid velocity of the particle covering it,
//   u*_q += delta_q,  delta_q = min(alpha_q, 1) (u_s,q - (u*_q - beta_q d(phi_est)/dx_a)),
// and every face records the momentum that its solid part took from the fluid,
//   M_q = sum over steps of [ rho alpha (u^{n+1} - u^n) - dt rho alpha (g + a) ] dV
//         - sum over steps of rho delta dV   (the last stage's delta enters u^{n+1} whole)
// (N s; rho = 1/beta of the face), which the coupler turns into the particle forces; the part
//   B_q = - sum over steps of dt rho alpha (g + a) dV
// is kept apart too: the weight of the face's virtual fluid (and its frame force), a body force
// acting at the centroid of the face's solid, where the rest acts at the face. The sum
// over the covered faces of what the fluid receives is minus the sum of M: momentum is
// exchanged, not created (Breugem 2012, Kempe & Froehlich 2012: the virtual fluid inside the
// particle is integrated, not assumed rigid).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace movbed::fluid {

struct SolidFaces {
  std::vector<std::int8_t> axis;      // velocity component a of the face
  std::vector<std::ptrdiff_t> index;  // linear index in the block's fields (Field::index)
  // solid volume the face holds per dV: (0, 1], up to 1.5 at a face next to a wall (it holds the
  // boundary cell's solid too); the forcing's weight is min(alpha, 1)
  std::vector<double> alpha;
  std::vector<double> target;    // u_s,a: the covering particle's rigid velocity, m/s
  std::vector<double> momentum;  // M_q, N s, accumulated since reset_momentum()
  std::vector<double> body;      // B_q, the body-force part of M_q, N s

  std::size_t size() const { return index.size(); }
  void clear() {
    axis.clear(), index.clear(), alpha.clear(), target.clear(), momentum.clear(), body.clear();
  }
  void add(int a, std::ptrdiff_t c, double alpha_q, double target_q) {
    axis.push_back(static_cast<std::int8_t>(a));
    index.push_back(c);
    alpha.push_back(alpha_q);
    target.push_back(target_q);
    momentum.push_back(0.0);
    body.push_back(0.0);
  }
  void reset_momentum() {
    std::fill(momentum.begin(), momentum.end(), 0.0);
    std::fill(body.begin(), body.end(), 0.0);
  }
};

}  // namespace movbed::fluid
