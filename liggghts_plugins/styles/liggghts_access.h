// Access to protected LIGGGHTS 3.8 members that fix multisphere/pgs needs: the computed
// properties of a `fix particletemplate/multisphere` (to replace its Monte Carlo mass
// properties by exact ones before any clump is inserted) and the per-atom restart records a
// read_restart left for fixes not (yet) defined (to continue stock pair gran contact history),
// the ghost swaps of Comm (for the fix's own clump exchanges between ranks), the flag by which
// an integrator leaves the clearing of the atoms' forces to others, and what Neighbor's skin
// check reads (for the fix's own, threaded check), Modify's post_force list and what a
// primitive fix wall/gran's post_force sets and reads (for the fix's threaded wall contacts and
// neighbour lists), and what fix gravity's post_force reads and sets (for its pass, done by the
// fix on the atoms outside clumps only).
// The only file of movbed::styles that touches protected LIGGGHTS members (liggghts_access.cpp).
#pragma once

namespace LAMMPS_NS {
class Comm;
class FixGravity;
class FixMultisphere;
class FixPropertyAtom;
class FixTemplateMultisphere;
class FixWallGran;
class Integrate;
class Modify;
class Neighbor;
class PrimitiveWall;
template <typename T>
class ScalarContainer;
}  // namespace LAMMPS_NS
namespace LIGGGHTS::Walls {
class IGranularWall;
}  // namespace LIGGGHTS::Walls

namespace movbed::styles {

// References into one template; valid while the template fix exists.
struct TemplateView {
  int& nspheres;
  double**& x_sphere;     // sphere centres relative to the template's centre of mass, m
  double*& r_sphere;      // radii, m
  double (&x_bound)[3];   // bounding-sphere centre relative to the centre of mass, m
  double& r_equiv;        // radius of the sphere of equal volume, m
  bool& mass_set;         // the user gave mass and inertia_tensor explicitly
  double (&moi)[3][3];    // inertia tensor about the centre of mass, kg m^2
  double (&inertia)[3];   // principal moments, kg m^2
  double (&ex_space)[3];  // principal axes
  double (&ey_space)[3];
  double (&ez_space)[3];
  double**& displace;  // sphere centres in the principal frame, m
  double (&xcm_to_xb_body)[3];
  double& volume_expect;  // m^3
  double& mass_expect;    // kg
};

TemplateView template_view(LAMMPS_NS::FixTemplateMultisphere& fix);

// Index into atom->extra of the per-atom restart records of the fix `id` read by the last
// read_restart, or -1 if there are none (or they were already consumed by a first run).
int restart_peratom_index(LAMMPS_NS::Modify& modify, const char* id);

// Whether Modify::end_of_step calls any fix at `step` (the same test: a fix on its list whose
// cached nevery divides the step).
bool end_of_step_fires(LAMMPS_NS::Modify& modify, long long step);

// Comm's ghost swaps since the last borders(): in swap s this rank sends the atoms
// sendlist[s][0 .. sendnum[s]) to sendproc[s] and receives recvnum[s] ghosts, stored from
// firstrecv[s] on, from recvproc[s] (forward direction; a reverse exchange runs the swaps
// backwards with the roles swapped). A processor equal to this rank is a periodic self swap.
struct GhostSwaps {
  int nswap;
  const int* sendproc;
  const int* recvproc;
  const int* sendnum;
  const int* recvnum;
  const int* firstrecv;
  int* const* sendlist;
};
GhostSwaps ghost_swaps(LAMMPS_NS::Comm& comm);

// Integrate::external_force_clear: nonzero, Verlet::force_clear() clears nothing (package omp
// sets it and clears per thread; fix multisphere/pgs sets it and clears in its contact pass).
int& external_force_clear(LAMMPS_NS::Integrate& integrate);

// What Neighbor::check_distance reads: an atom that moved more than sqrt(trigger_sq) (half the
// skin) since the last build (positions xhold, owned atoms) triggers a rebuild; box_check: the
// box changes (the trigger then shrinks with it).
struct SkinCheckView {
  double trigger_sq;
  double** xhold;
  bool box_check;
};
SkinCheckView skin_check_view(LAMMPS_NS::Neighbor& neighbor);

// Modify's list of the fixes that Modify::post_force calls in order (indices into modify->fix;
// modify->n_post_force of them). Modify::init rebuilds it before every run.
int*& post_force_list(LAMMPS_NS::Modify& modify);

// One fix wall/gran: the members that its post_force sets before the contact loop of a
// primitive wall (post_force_wall, LIGGGHTS 3.8.0 fix_wall_gran.cpp), the contact model and
// history that the loop uses, and the options under which post_force does more than that loop.
struct WallGranView {
  int& computeflag;
  int& shearupdate;
  int& addflag;
  int& nlocal;
  double**& x;
  double**& f;
  double*& radius;
  double*& rmass;
  double& cutneighmax;
  LIGGGHTS::Walls::IGranularWall* model;  // the granular contact model; null for legacy styles
  LAMMPS_NS::FixPropertyAtom* history;    // per-atom contact history (dnum values), or null
  LAMMPS_NS::PrimitiveWall* primitive;    // the member itself (primitiveWall() reads it in the
                                          // library: equal if the two agree on the layout)
  bool moving;                            // shear (a primitive moving in its plane or turning)
  bool multicontact;                      // multi-contact data (fix_store_multicontact_data_)
  bool sum_normal_force;                  // a per-atom sum of normal forces is kept
  double r0;                              // the radius for atoms without one
  bool& rebuild_list;  // set by its pre_neighbor: its pre_force then builds the neighbour list
};
WallGranView wall_gran_view(LAMMPS_NS::FixWallGran& wall);

// A primitive wall's neighbour list (PrimitiveWall::buildNeighList: the owned atoms within the
// threshold of its surface, in index order), to be filled by the fix's threads.
LAMMPS_NS::ScalarContainer<int>& primitive_neighbours(LAMMPS_NS::PrimitiveWall& wall);

// One fix gravity: what its post_force reads and sets (LIGGGHTS 3.8.0 fix_gravity.cpp): the
// acceleration (magnitude times the unit direction; set once where no part is a variable), the
// potential energy it sums over the atoms it pulls (egrav; eflag 0: not yet summed over the
// ranks for compute_scalar) and the clump fix whose atoms it leaves out (fm: their weight is
// added per clump).
struct GravityView {
  bool constant;  // varflag CONSTANT: no variable to evaluate at each step
  const double& xacc;
  const double& yacc;
  const double& zacc;
  int& eflag;
  double& egrav;
  LAMMPS_NS::FixMultisphere* multisphere;
};
GravityView gravity_view(LAMMPS_NS::FixGravity& gravity);

}  // namespace movbed::styles
