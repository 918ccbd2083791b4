// Every user choice of the fluid solver, in SI units, with its default. The fix movbed/fluid
// fills this from its keywords; Params::check() refuses out-of-range values naming the keyword.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "movbed/fluid/grid.h"

namespace movbed::fluid {

// Boundary kind of one face of the box (docs/commands/fix_movbed_fluid.md, "Boundaries").
enum class BoundaryKind { wall, slip, periodic, inflow, outflow, atmosphere };
enum class VofScheme { none, donor, thinc };
enum class LesModel { none, smagorinsky };
enum class MomentumScheme { quick, tvd, central };
enum class Preconditioner { pfmg, smg };

struct BoundaryFace {
  BoundaryKind kind = BoundaryKind::wall;
  Real3 wall_velocity{};       // m/s, tangential velocity of a moving wall (lid)
  double inflow_velocity = 0;  // m/s into the domain, uniform over the wetted part
  double discharge = 0;        // m^3/s; > 0 selects inflow by discharge Q and depth
  double depth = 0;            // m above the lower box face along gravity's axis; 0: full face
  double bottom = 0;           // m above the lower box face: the inflow enters above it only
};

struct Phase {
  double rho = 0;  // kg/m^3
  double mu = 0;   // Pa s
};

// Face order of Params::boundary: xlo, xhi, ylo, yhi, zlo, zhi (face = 2 axis + side).
inline int face_id(int axis, int side) {
  return 2 * axis + side;
}
const char* face_name(int face);

struct Params {
  Phase water{1000.0, 1.0e-3};
  Phase air{1.2, 1.8e-5};
  Real3 gravity{0.0, 0.0, -9.81};
  // Pa/m, a uniform pressure gradient on top of the solved pressure's (the mean gradient a
  // periodic axis cannot carry): e.g. rho_air g_x, the air's hydrostatic pressure along a
  // tilted flume, so that the air above the water is not driven by its own weight
  Real3 pressure_gradient{0.0, 0.0, 0.0};
  std::array<BoundaryFace, 6> boundary{};

  VofScheme vof = VofScheme::thinc;
  double thinc_beta = 3.5;  // interface steepness of THINC (Xiao et al. 2005)
  LesModel les = LesModel::none;
  double c_s = 0.1;         // Smagorinsky constant
  bool van_driest = false;  // wall damping 1 - exp(-y+/A+)
  double a_plus = 26.0;
  MomentumScheme momentum = MomentumScheme::tvd;

  double cfl = 0.5;  // advective Courant number target (sum over axes), (0, 1]
  double dt_max = std::numeric_limits<double>::infinity();  // s, user cap
  double dt_min = 0;         // s, a smaller stable step stops the run; 0: 1e-6 of the first step
  double tolerance = 1e-10;  // relative residual of the pressure solve (last RK stage)
  double stage_tolerance = 1e-4;  // the same for the first two RK stages (max with tolerance)
  // pressure solves per step: 3, one per SSP-RK3 stage; 1, the last stage only, the first two
  // subtracting the gradient of the step's starting pressure instead (docs/theory/fluid.md)
  int projections = 1;
  int max_iterations = 200;
  // OpenMP threads of the fluid kernels (momentum, projection, mixture, SGS, VOF, assembly,
  // checks) and of hypre's solve when hypre has OpenMP. Any count gives the same result.
  int threads = 1;
  Preconditioner preconditioner = Preconditioner::pfmg;

  // Throws std::invalid_argument("<keyword>: ...") for the first value out of range.
  void check() const;
  bool periodic(int axis) const {
    return boundary[face_id(axis, 0)].kind == BoundaryKind::periodic;
  }
  // The axis of gravity's largest component (z when gravity is zero): inflow depths are
  // measured along it.
  int vertical_axis() const;
};

}  // namespace movbed::fluid
