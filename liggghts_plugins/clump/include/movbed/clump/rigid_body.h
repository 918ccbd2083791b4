// Rigid-clump time integration on the body table, in place: velocity-Verlet translation,
// angular momentum and the Richardson quaternion update, and the placement of member spheres
// from the body pose. The arithmetic is stock LIGGGHTS fix multisphere's (its
// initial_integrate / final_integrate, MathExtra::angmom_to_omega, richardson, mq_to_omega,
// q_to_exyz, set_xv, set_v) operation by operation in the same order, so that the results are
// bit-identical to stock's; the equations are in docs/theory/clump_contacts.md ("Rigid clumps
// and their integration"). No LIGGGHTS, no MPI: the glue (styles/) points the kernels at
// stock's body table.
#pragma once

namespace movbed::clump {

// The bodies, as views of the caller's arrays in stock LIGGGHTS' body-table layout (one record
// per body: body b's 3-vectors at x[3b .. 3b+2], its quaternion at quat[4b .. 4b+3], its
// scalars at mass[b]). The kernels advance them in place, so the caller's table stays the
// owner of record and nothing is copied.
struct BodySet {
  int n = 0;
  double *x = nullptr, *v = nullptr, *angmom = nullptr, *omega = nullptr;  // advanced
  double *ex = nullptr, *ey = nullptr, *ez = nullptr, *quat = nullptr;     // advanced
  const double *f = nullptr, *torque = nullptr, *inertia = nullptr;
  const double* v_stream = nullptr;  // velocity while an inserted clump streams in
  const double *mass = nullptr, *density = nullptr;
  const bool *free_force = nullptr, *free_torque = nullptr;  // 3 per body: component integrated
  const int* start_step = nullptr;      // insert/stream: moves freely from here
  const unsigned char* rest = nullptr;  // per body, a Rest value, or nullptr: every body awake
};

// A clump put to sleep (fix multisphere/pgs keyword sleep) is held where it is, at rest: the
// half steps leave it unchanged, and its spheres are placed once more (with zero velocity), after
// which only their ghost images are (place_spheres).
enum Rest : unsigned char {
  kAwake = 0,
  kAsleep = 1,        // asleep since the last placement: its spheres still to be placed at rest
  kAsleepPlaced = 2,  // asleep, its spheres placed at rest: only its ghost images are placed
};

// The step's constants, as stock fix multisphere holds them: dtv = dt, dtf = dt/2 (force->ftm2v
// folded in), dtq = dt/2; added_mass = CAdd * rho_fluid (0 without CAddRhoFluid).
struct StepConstants {
  double dtv = 0, dtf = 0, dtq = 0, added_mass = 0;
  int step = 0;         // update->ntimestep (as stock's int)
  bool stream = false;  // a fix insert/stream exists: bodies before their start_step stream
};

// initial_integrate: half a step of v and angular momentum, a full step of x and the quaternion,
// the axes from the new quaternion, omega at the half step (what the spheres get). Both half
// steps leave sleeping bodies (bodies.rest) exactly as they are.
void first_half_step(const BodySet& bodies, const StepConstants& c, int threads);
// final_integrate: half a step of v and angular momentum, omega from the new axes.
void second_half_step(const BodySet& bodies, const StepConstants& c, int threads);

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
  int n_owned = 0;  // atoms [0, n_owned) are owned, the others ghost images
};

// set_xv (positions = true) or set_v: each member's x (x = R d + (x_cm - image * period)),
// v (v_cm + omega x R d) and omega (the body's), into 3-per-atom arrays in atom order. Of
// bodies at kAsleepPlaced only the ghost images are placed (the owned spheres hold these values
// already; a ghost image holds its owner's values moved by the periods until the placement
// writes the body's, which go to the owner: the glue's exchange after the placement).
void place_spheres(const BodySet& bodies, const Members& members, bool positions, double* x,
                   double* v, double* omega, int threads);

}  // namespace movbed::clump
