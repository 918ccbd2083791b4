// Range checks of the solver parameters (see params.h); messages name the input keyword.
#include "movbed/fluid/params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace movbed::fluid {
namespace {

constexpr double kMaxGravity = 1e6;  // m/s^2, 1e5 g: beyond any centrifuge

void require(bool ok, const std::string& keyword, const std::string& what, double value) {
  if (ok) return;
  std::ostringstream s;
  s << keyword << ": " << what << ", got " << value;
  throw std::invalid_argument(s.str());
}

}  // namespace

const char* face_name(int face) {
  static const char* const kNames[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  return face >= 0 && face < 6 ? kNames[face] : "?";
}

int Params::vertical_axis() const {
  int v = 2;
  for (int a = 0; a < 3; ++a)
    if (std::fabs(gravity[a]) > std::fabs(gravity[v])) v = a;
  return v;
}

void Params::check() const {
  require(water.rho > 0, "rho_water", "density must be > 0 kg/m^3", water.rho);
  require(air.rho > 0, "rho_air", "density must be > 0 kg/m^3", air.rho);
  require(water.mu >= 0, "mu_water", "viscosity must be >= 0 Pa s", water.mu);
  require(air.mu >= 0, "mu_air", "viscosity must be >= 0 Pa s", air.mu);
  require(cfl > 0 && cfl <= 1, "cfl", "Courant number must be in (0, 1]", cfl);
  require(dt_max > 0, "dt_max", "must be > 0 s", dt_max);
  require(dt_min >= 0 && dt_min < dt_max, "dt_min", "must be >= 0 s and below dt_max", dt_min);
  for (double g : gravity)
    require(std::fabs(g) <= kMaxGravity, "gravity", "each component must be within +-1e6 m/s^2", g);
  for (double g : pressure_gradient)
    require(std::fabs(g) <= 1e9, "pressure_gradient", "each component must be within +-1e9 Pa/m",
            g);
  require(tolerance > 0 && tolerance < 1, "tolerance", "must be in (0, 1)", tolerance);
  require(stage_tolerance > 0 && stage_tolerance < 1, "stage_tolerance", "must be in (0, 1)",
          stage_tolerance);
  require(projections == 1 || projections == 3, "projections", "must be 1 or 3", projections);
  require(threads >= 1 && threads <= 1024, "threads", "must be in 1..1024", threads);
  require(max_iterations >= 1, "max_iterations", "must be >= 1", max_iterations);
  require(c_s >= 0 && c_s <= 1, "cs", "the Smagorinsky constant must be in [0, 1]", c_s);
  require(a_plus > 0, "van_driest", "A+ must be > 0", a_plus);
  require(thinc_beta >= 0.5 && thinc_beta <= 10, "thinc_beta", "must be in [0.5, 10]", thinc_beta);
  for (int a = 0; a < 3; ++a) {
    const bool lo = boundary[face_id(a, 0)].kind == BoundaryKind::periodic;
    const bool hi = boundary[face_id(a, 1)].kind == BoundaryKind::periodic;
    if (lo != hi)
      throw std::invalid_argument(std::string("boundary: ") + face_name(face_id(a, 0)) + " and " +
                                  face_name(face_id(a, 1)) + " must both be periodic or neither");
  }
  bool inflow = false, outlet = false;
  for (const BoundaryFace& b : boundary) {
    inflow = inflow || b.kind == BoundaryKind::inflow;
    outlet = outlet || b.kind == BoundaryKind::outflow || b.kind == BoundaryKind::atmosphere;
  }
  if (inflow && !outlet)
    throw std::invalid_argument(
        "boundary: an inflow face needs an outflow or atmosphere face (the volume must leave)");
  for (int face = 0; face < 6; ++face) {
    const BoundaryFace& b = boundary[face];
    const std::string key = std::string("boundary ") + face_name(face);
    require(b.depth >= 0, key, "inflow depth must be >= 0 m", b.depth);
    require(b.bottom >= 0 && (b.bottom < b.depth || b.bottom == 0), key,
            "inflow bottom must be >= 0 m and below the inflow depth", b.bottom);
    require(b.discharge >= 0, key, "discharge must be >= 0 m^3/s", b.discharge);
    require(std::isfinite(b.inflow_velocity), key, "inflow velocity must be finite",
            b.inflow_velocity);
    require(b.kind != BoundaryKind::inflow || b.discharge > 0 || b.inflow_velocity > 0, key,
            "inflow velocity must be > 0 m/s (into the box)", b.inflow_velocity);
  }
}

}  // namespace movbed::fluid
