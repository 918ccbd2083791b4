// Keyword parsing of fix movbed/fluid (see fix_movbed_fluid.h); the keyword table is in
// docs/commands/fix_movbed_fluid.md. Values are range-checked here or in fluid::Params::check.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>

#include "fix_movbed_fluid.h"
#include "styles/keyword_reader.h"

namespace movbed::styles {
namespace {

using fluid::BoundaryKind;

using Reader = KeywordReader;

int face_of(const std::string& name) {
  for (int f = 0; f < 6; ++f)
    if (name == fluid::face_name(f)) return f;
  throw std::invalid_argument("keyword 'boundary' expects a face xlo|xhi|ylo|yhi|zlo|zhi, got '" +
                              name + "'");
}

void parse_boundary(Reader& r, FluidFixSettings& s) {
  const int face = face_of(r.value("boundary", "a face xlo|xhi|ylo|yhi|zlo|zhi"));
  const std::string key = std::string("boundary ") + fluid::face_name(face);
  if (s.boundary_set[face])
    throw std::invalid_argument("keyword '" + key + "' given twice (one kind per face)");
  fluid::BoundaryFace& b = s.params.boundary[face];
  b = fluid::BoundaryFace{};
  const std::string kind =
      r.value(key, "wall|lid ux uy uz|slip|periodic|inflow ...|outflow|atmosphere");
  if (kind == "wall")
    b.kind = BoundaryKind::wall;
  else if (kind == "slip")
    b.kind = BoundaryKind::slip;
  else if (kind == "periodic")
    b.kind = BoundaryKind::periodic;
  else if (kind == "outflow")
    b.kind = BoundaryKind::outflow;
  else if (kind == "atmosphere")
    b.kind = BoundaryKind::atmosphere;
  else if (kind == "lid") {
    b.kind = BoundaryKind::wall;
    for (double& v : b.wall_velocity) v = r.number(key + " lid");
    if (b.wall_velocity[face / 2] != 0)
      throw std::invalid_argument("keyword '" + key + " lid': a lid moves along the face; its " +
                                  std::string("xyz").substr(face / 2, 1) +
                                  " velocity must be 0, got " +
                                  std::to_string(b.wall_velocity[face / 2]));
  } else if (kind == "inflow") {
    b.kind = BoundaryKind::inflow;
    const std::string how = r.value(key + " inflow", "velocity U or discharge Q");
    if (how == "velocity") {
      b.inflow_velocity = r.number(key + " inflow velocity");
      if (!(b.inflow_velocity > 0))
        throw std::invalid_argument("keyword '" + key +
                                    " inflow velocity' must be > 0 m/s (into "
                                    "the box; use outflow for water leaving it), got " +
                                    std::to_string(b.inflow_velocity));
    } else if (how == "discharge")
      b.discharge = r.number(key + " inflow discharge");
    else
      throw std::invalid_argument("keyword '" + key +
                                  " inflow' expects velocity U or discharge Q, got '" + how + "'");
    if (r.peek("depth")) {
      r.word();
      b.depth = r.number(key + " inflow depth");
      if (r.peek("bottom")) {
        r.word();
        b.bottom = r.number(key + " inflow bottom");
        if (!(b.bottom >= 0 && b.bottom < b.depth))
          throw std::invalid_argument("keyword '" + key + " inflow bottom' must be in [0, " +
                                      std::to_string(b.depth) + ") m (below the depth), got " +
                                      std::to_string(b.bottom));
      }
    }
    if (b.discharge > 0 && b.depth <= 0)
      throw std::invalid_argument("keyword '" + key +
                                  " inflow discharge' needs 'depth h' (h > 0 m)");
  } else {
    throw std::invalid_argument("keyword '" + key +
                                "' expects wall|lid ux uy uz|slip|periodic|inflow ...|outflow|"
                                "atmosphere, got '" +
                                kind + "'");
  }
  s.boundary_set[face] = true;
}

// Grid, water, material and boundary keywords; false if `key` is not one of them.
bool parse_grid_and_physics(const std::string& key, Reader& r, FluidFixSettings& s, int& every) {
  fluid::Params& p = s.params;
  if (key == "every")
    every = r.integer(key, 1, 1000000000);
  else if (key == "cells")
    for (int& n : s.cells) n = r.integer(key, 1, 1 << 20);
  else if (key == "dx") {
    s.dx = r.number(key);
    if (!(s.dx > 0)) throw std::invalid_argument("keyword 'dx' must be > 0 m");
  } else if (key == "zrange") {
    s.zrange = true;
    s.z_lo = r.number(key + " z_lo");
    s.z_hi = r.number(key + " z_hi");
    if (!(s.z_hi > s.z_lo))
      throw std::invalid_argument("keyword 'zrange' needs z_lo < z_hi, got " +
                                  std::to_string(s.z_lo) + " and " + std::to_string(s.z_hi));
  } else if (key == "water")
    s.water_region = r.value(key, "a region ID");
  else if (key == "initial_flow") {
    r.choice<int>(key, {{"log", 0}});
    s.flow_ustar = r.number_above(key + " log ustar", 0.0, true);
    s.flow_z0 = r.number_above(key + " log z0", 0.0, true);
    s.flow_zbed = r.number(key + " log zbed");
  } else if (key == "rho_water")
    p.water.rho = r.number(key);
  else if (key == "mu_water")
    p.water.mu = r.number(key);
  else if (key == "rho_air")
    p.air.rho = r.number(key);
  else if (key == "mu_air")
    p.air.mu = r.number(key);
  else if (key == "gravity")
    for (double& g : p.gravity) g = r.number(key);
  else if (key == "pressure_gradient")
    for (double& g : p.pressure_gradient) g = r.number(key);
  else if (key == "boundary")
    parse_boundary(r, s);
  else
    return false;
  return true;
}

// Scheme, solver and output keywords; false if `key` is not one of them.
bool parse_numerics_and_output(const std::string& key, Reader& r, FluidFixSettings& s) {
  fluid::Params& p = s.params;
  if (key == "vof")
    p.vof = r.choice<fluid::VofScheme>(key, {{"thinc", fluid::VofScheme::thinc},
                                             {"donor", fluid::VofScheme::donor},
                                             {"none", fluid::VofScheme::none}});
  else if (key == "thinc_beta")
    p.thinc_beta = r.number(key);
  else if (key == "les")
    p.les = r.choice<fluid::LesModel>(
        key, {{"none", fluid::LesModel::none}, {"smagorinsky", fluid::LesModel::smagorinsky}});
  else if (key == "cs")
    p.c_s = r.number(key);
  else if (key == "van_driest")
    p.van_driest = r.choice<bool>(key, {{"yes", true}, {"no", false}});
  else if (key == "momentum")
    p.momentum =
        r.choice<fluid::MomentumScheme>(key, {{"quick", fluid::MomentumScheme::quick},
                                              {"tvd", fluid::MomentumScheme::tvd},
                                              {"central", fluid::MomentumScheme::central}});
  else if (key == "cfl")
    p.cfl = r.number(key);
  else if (key == "dt_max")
    p.dt_max = r.number(key);
  else if (key == "dt_min")
    p.dt_min = r.number(key);
  else if (key == "tolerance")
    p.tolerance = r.number(key);
  else if (key == "stage_tolerance")
    p.stage_tolerance = r.number(key);
  else if (key == "projections")
    p.projections = r.integer(key, 1, 3);
  else if (key == "threads")
    p.threads = r.integer(key, 1, kMaxThreads);
  else if (key == "max_iterations")
    p.max_iterations = r.integer(key, 1, 100000);
  else if (key == "preconditioner")
    p.preconditioner = r.choice<fluid::Preconditioner>(
        key, {{"pfmg", fluid::Preconditioner::pfmg}, {"smg", fluid::Preconditioner::smg}});
  else if (key == "output") {
    s.output_every = r.integer(key, 0, 1000000000);
    s.output_prefix = r.value(key, "a file prefix after N");
  } else if (key == "restart") {
    s.restart_every = r.integer(key, 0, 1000000000);
    s.restart_prefix = r.value(key, "a file prefix after N");
  } else if (key == "read_restart")
    s.read_restart = r.value(key, "a restart file");
  else if (key == "couple")
    s.couple = r.value(key, "the ID of a fix multisphere, multisphere/pgs or nve/sphere");
  else if (key == "progress")
    s.progress_every = r.integer(key, 0, 1000000000);
  else
    return false;
  return true;
}

}  // namespace

FluidFixSettings parse_fluid_fix_arguments(int narg, char** arg, int& every) {
  FluidFixSettings s;
  Reader r(narg, arg);
  every = 1;
  std::set<std::string> seen;
  while (!r.done()) {
    const std::string key = r.word();
    if (key != "boundary" && !seen.insert(key).second)
      throw std::invalid_argument("keyword '" + key + "' given twice");
    if (!parse_grid_and_physics(key, r, s, every) && !parse_numerics_and_output(key, r, s))
      throw std::invalid_argument(
          "unknown keyword '" + key +
          "' (allowed: every, cells, dx, zrange, water, initial_flow, rho_water, mu_water, "
          "rho_air, mu_air, gravity, pressure_gradient, boundary, vof, thinc_beta, les, cs, "
          "van_driest, momentum, cfl, dt_max, dt_min, tolerance, stage_tolerance, projections, "
          "threads, max_iterations, preconditioner, output, restart, read_restart, progress, "
          "couple)");
  }
  for (const auto& [key, n] : {std::pair<const char*, int>{"output", s.output_every},
                               std::pair<const char*, int>{"restart", s.restart_every}})
    if (n % every != 0)
      throw std::invalid_argument("keyword '" + std::string(key) + "': every " + std::to_string(n) +
                                  " DEM steps is not a multiple of 'every " +
                                  std::to_string(every) + "'");
  if (seen.count("initial_flow") && seen.count("read_restart"))
    throw std::invalid_argument(
        "keyword 'initial_flow' sets the flow of a new run; a run continued by 'read_restart' "
        "takes the restart file's");
  // NOTE: coupled runs keep one projection per RK stage. With `projections 1` the first two
  // stages use the pressure of the step's start, which holds the direct forcing's pressure of
  // the last step: a sphere dropped onto a bed (coupler.hard.drop) blew up, and water over a
  // resting bed (coupler.resting_bed_zrange) did not stay still (docs/theory/fluid.md).
  if (!s.couple.empty()) {
    if (seen.count("projections") && s.params.projections == 1)
      throw std::invalid_argument(
          "keyword 'projections': 1 is for the fluid alone; with 'couple' it must be 3 (the "
          "default there)");
    s.params.projections = 3;
  }
  if (!seen.count("threads")) s.params.threads = default_threads();
  if (seen.count("cells") && seen.count("dx"))
    throw std::invalid_argument("give the grid by 'cells nx ny nz' or by 'dx h', not both");
  if (s.dx <= 0 && (s.cells[0] < 1 || s.cells[1] < 1 || s.cells[2] < 1))
    throw std::invalid_argument("the grid is not set: give 'cells nx ny nz' or 'dx h'");
  s.params.check();
  return s;
}

}  // namespace movbed::styles
