// fix check/timestep/pgs: time-step estimates for runs without pair gran (see the header).
#include "fix_check_timestep_pgs.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_mesh_surface.h"
#include "fix_property_global.h"
#include "keyword_reader.h"
#include "modify.h"
#include "movbed/clump/contact_law.h"
#include "neighbor.h"
#include "tri_mesh.h"
#include "update.h"

namespace movbed::styles {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

FixCheckTimestepPgs::FixCheckTimestepPgs(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : Fix(instance, narg, arg) {
  KeywordReader r(narg, arg, 3);
  try {
    if (narg < 6)
      throw std::invalid_argument(
          "expects nevery fraction_r fraction_h [warn yes|no] [error yes|no] [vmax v] "
          "(nevery an integer 1..1000000000, fraction_r and fraction_h numbers > 0, v >= 0)");
    nevery = r.integer("nevery", 1, 1000000000);
    limit_rayleigh_ = r.number_above("fraction_r", 0.0, true);
    limit_hertz_ = r.number_above("fraction_h", 0.0, true);
    while (!r.done()) {
      const std::string key = r.word();
      if (key == "warn")
        warn_ = r.yes_no(key);
      else if (key == "error")
        stop_ = r.yes_no(key);
      else if (key == "vmax")
        vmax_user_ = r.number_above(key, 0.0, false);
      else
        throw std::invalid_argument("unknown keyword '" + key + "' (allowed: warn, error, vmax)");
    }
  } catch (const std::invalid_argument& e) {
    error->all(FLERR, (std::string("Illegal fix check/timestep/pgs command: ") + e.what()).c_str());
  }
  vector_flag = 1;
  size_vector = 3;
  global_freq = nevery;
  extvector = 0;
}

int FixCheckTimestepPgs::setmask() {
  return LAMMPS_NS::FixConst::END_OF_STEP;
}

void FixCheckTimestepPgs::init() {
  if (!atom->radius_flag || !atom->density_flag)
    error->all(FLERR, "fix check/timestep/pgs needs 'atom_style sphere' (radius, density)");
  const int ntypes = atom->ntypes;
  auto property = [&](const char* name) {
    auto* fix = static_cast<LAMMPS_NS::FixPropertyGlobal*>(
        modify->find_fix_property(name, "property/global", "peratomtype", ntypes, 0, style, false));
    if (fix == nullptr)
      error->all(FLERR, (std::string("fix check/timestep/pgs needs 'fix ID all property/global ") +
                         name + " peratomtype' with " + std::to_string(ntypes) + " values")
                            .c_str());
    return fix;
  };
  LAMMPS_NS::FixPropertyGlobal* Y = property("youngsModulus");
  LAMMPS_NS::FixPropertyGlobal* nu = property("poissonsRatio");
  youngs_.resize(ntypes);
  poisson_.resize(ntypes);
  for (int t = 0; t < ntypes; ++t) {
    youngs_[t] = Y->compute_vector(t);
    poisson_[t] = nu->compute_vector(t);
  }
}

// Largest node speed of the moving meshes (fix mesh/surface*; 0 without). NOTE: Debian's
// LIGGGHTS headers for fix wall/gran do not compile outside LIGGGHTS (style_surface_model.h is
// not installed), so every moving mesh counts, not only those of a wall.
double FixCheckTimestepPgs::largest_mesh_speed() const {
  double vmax = 0.0;
  for (int k = 0; k < modify->nfix; ++k) {
    if (std::strncmp(modify->fix[k]->style, "mesh/surface", 12) != 0) continue;
    LAMMPS_NS::TriMesh* mesh = static_cast<LAMMPS_NS::FixMeshSurface*>(modify->fix[k])->triMesh();
    if (!mesh->isMoving()) continue;
    auto* v = mesh->prop().getElementProperty<LAMMPS_NS::MultiVectorContainer<double, 3, 3>>("v");
    if (v == nullptr) continue;
    double*** nodes = v->begin();
    for (int e = 0; e < mesh->sizeLocal(); ++e)
      for (int n = 0; n < 3; ++n)
        vmax = std::max(
            vmax, std::sqrt(nodes[e][n][0] * nodes[e][n][0] + nodes[e][n][1] * nodes[e][n][1] +
                            nodes[e][n][2] * nodes[e][n][2]));
  }
  double all = 0.0;
  MPI_Allreduce(&vmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return all;
}

// Rayleigh time of the smallest sphere; Hertz time of each sphere hitting its twin at the
// largest relative speed (twice the fastest particle, or particle against moving mesh), with
// vmax as its floor; travel per step against the skin.
void FixCheckTimestepPgs::estimate() {
  double t_rayleigh = 1e300, t_hertz = 1e300, v_particle = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int t = atom->type[i] - 1;
    const double* v = atom->v[i];
    v_particle = std::max(v_particle, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    t_rayleigh = std::min(t_rayleigh, clump::rayleigh_time(atom->radius[i], atom->density[i],
                                                           youngs_[t], poisson_[t]));
  }
  double local[2] = {t_rayleigh, -v_particle}, all[2];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_MIN, world);
  t_rayleigh = all[0];
  v_particle = -all[1];
  const double v_mesh = largest_mesh_speed();
  const double v_rel = std::max({2.0 * v_particle, v_particle + v_mesh, vmax_user_});
  if (v_rel > 0.0)
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(atom->mask[i] & groupbit)) continue;
      const int t = atom->type[i] - 1;
      const double r = atom->radius[i];
      const double mass = 4.0 / 3.0 * kPi * r * r * r * atom->density[i];
      const double y_eff =
          clump::effective_youngs_modulus(youngs_[t], poisson_[t], youngs_[t], poisson_[t]);
      t_hertz = std::min(t_hertz, clump::hertz_time(mass, r, y_eff, v_rel));
    }
  MPI_Allreduce(MPI_IN_PLACE, &t_hertz, 1, MPI_DOUBLE, MPI_MIN, world);
  const double dt = update->dt;
  fraction_rayleigh_ = t_rayleigh < 1e300 ? dt / t_rayleigh : 0.0;
  fraction_hertz_ = t_hertz < 1e300 ? dt / t_hertz : 0.0;
  fraction_skin_ = neighbor->skin > 0 ? v_rel * dt / neighbor->skin : 0.0;
}

void FixCheckTimestepPgs::end_of_step() {
  estimate();
  std::string problems;
  char line[256];
  if (fraction_skin_ >= 0.5) {
    std::snprintf(line, sizeof line,
                  "time step too large or skin too small: particles may approach by %g m per "
                  "step, half the skin is %g m",
                  fraction_skin_ * neighbor->skin, 0.5 * neighbor->skin);
    problems += line;
  }
  if (fraction_rayleigh_ > limit_rayleigh_) {
    std::snprintf(line, sizeof line, "%stime step is %g %% of the Rayleigh time (limit %g %%)",
                  problems.empty() ? "" : "; ", 100.0 * fraction_rayleigh_,
                  100.0 * limit_rayleigh_);
    problems += line;
  }
  if (fraction_hertz_ > limit_hertz_) {
    std::snprintf(line, sizeof line, "%stime step is %g %% of the Hertz time (limit %g %%)",
                  problems.empty() ? "" : "; ", 100.0 * fraction_hertz_, 100.0 * limit_hertz_);
    problems += line;
  }
  if (problems.empty()) return;
  const std::string msg = "fix check/timestep/pgs at step " +
                          std::to_string(static_cast<long>(update->ntimestep)) + ": " + problems;
  if (stop_) error->all(FLERR, msg.c_str());
  if (warn_ && comm->me == 0) error->warning(FLERR, msg.c_str());
}

double FixCheckTimestepPgs::compute_vector(int i) {
  if (i == 0) return fraction_rayleigh_;
  if (i == 1) return fraction_hertz_;
  if (i == 2) return fraction_skin_;
  return 0.0;
}

}  // namespace movbed::styles
