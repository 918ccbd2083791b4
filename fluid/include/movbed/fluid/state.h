// The fluid state of one rank: staggered velocity, pressure, water and solid fractions, SGS
// viscosity, and the external acceleration the coupler adds (the forcing stage of solver.h).
#pragma once

#include <array>
#include <cstdint>

#include "movbed/fluid/field.h"

namespace movbed::fluid {

constexpr int kHalo = 2;  // ghost layers: QUICK and THINC stencils reach two cells

struct State {
  std::array<Field, 3> u;      // m/s, u_a on the lower a-face of each cell
  Field p;                     // Pa, cell centres (dynamic + hydrostatic)
  Field f;                     // water volume fraction, in [0, 1] (virtual fluid in solids)
  Field alpha_s;               // solid volume fraction (0 without particles; output only)
  Field nu_t;                  // m^2/s, subgrid viscosity
  std::array<Field, 3> accel;  // m/s^2 on faces, external acceleration (coupler forcing)
  double time = 0;             // s
  std::int64_t step = 0;

  explicit State(const Index3& n = {1, 1, 1}) {
    for (int a = 0; a < 3; ++a) u[a] = Field(n, kHalo), accel[a] = Field(n, kHalo);
    p = Field(n, kHalo);
    f = Field(n, kHalo);
    alpha_s = Field(n, kHalo);
    nu_t = Field(n, kHalo);
  }
};

}  // namespace movbed::fluid
