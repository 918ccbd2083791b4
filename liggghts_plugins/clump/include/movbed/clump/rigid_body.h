// Rigid-clump time integration on structure-of-arrays body data: velocity-Verlet translation,
// angular momentum and the Richardson quaternion update, and the placement of member spheres
// from the body pose. The arithmetic is stock LIGGGHTS fix multisphere's (its
// initial_integrate / final_integrate, MathExtra::angmom_to_omega, richardson, mq_to_omega,
// q_to_exyz, set_xv, set_v) operation by operation in the same order, so that the results are
// bit-identical to stock's; the equations are in docs/theory/clump_contacts.md ("Rigid clumps
// and their integration"). No LIGGGHTS, no MPI: the glue (styles/) copies the bodies in and out.
#pragma once

#include <array>
#include <vector>

namespace movbed::clump {

// Bodies, one array per component (body b of component k at `x[k][b]`).
struct BodySet {
  int n = 0;
  std::array<std::vector<double>, 3> x, v, f, torque, angmom, omega, inertia, ex, ey, ez;
  std::array<std::vector<double>, 4> quat;
  std::array<std::vector<double>, 3> v_stream;  // velocity while an inserted clump streams in
  std::vector<double> mass, density;
  std::vector<unsigned char> free_force, free_torque;  // bit k set: component k integrated
  std::vector<int> start_step;                         // insert/stream: moves freely from here
  // Sets n; grows the arrays only when n exceeds their size (no allocation in steady state).
  void resize(int count);
};

// The step's constants, as stock fix multisphere holds them: dtv = dt, dtf = dt/2 (force->ftm2v
// folded in), dtq = dt/2; added_mass = CAdd * rho_fluid (0 without CAddRhoFluid).
struct StepConstants {
  double dtv = 0, dtf = 0, dtq = 0, added_mass = 0;
  int step = 0;         // update->ntimestep (as stock's int)
  bool stream = false;  // a fix insert/stream exists: bodies before their start_step stream
};

// initial_integrate: half a step of v and angular momentum, a full step of x and the quaternion,
// the axes from the new quaternion, omega at the half step (what the spheres get).
void first_half_step(BodySet& bodies, const StepConstants& c, int threads);
// final_integrate: half a step of v and angular momentum, omega from the new axes.
void second_half_step(BodySet& bodies, const StepConstants& c, int threads);

// Member spheres of each body, every image on this rank (owned and ghost atoms):
// atom[start[b] .. start[b + 1]) are body b's; displace (3 per atom) the body-frame offset and
// image (3 per atom) the periodic image's box counts, both in atom order; period the box
// lengths (its image is shifted by image * period).
struct Members {
  const int* start = nullptr;
  const int* atom = nullptr;
  const double* displace = nullptr;
  const int* image = nullptr;
  double period[3] = {0, 0, 0};
};

// set_xv (positions = true) or set_v: each member's x (x = R d + (x_cm - image * period)),
// v (v_cm + omega x R d) and omega (the body's), into 3-per-atom arrays in atom order.
void place_spheres(const BodySet& bodies, const Members& members, bool positions, double* x,
                   double* v, double* omega, int threads);

}  // namespace movbed::clump
