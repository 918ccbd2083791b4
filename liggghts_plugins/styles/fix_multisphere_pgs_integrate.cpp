// fix multisphere/pgs: the clump integrator (keyword `integrator movbed`, the default). The
// kernels (clump/rigid_body.h: stock's arithmetic to the bit, vectorised and threaded over
// bodies) advance stock's body table in place and place the member spheres, so the table stays
// the owner of record for everything LIGGGHTS does between the hooks (insertion, migration,
// lost clumps, restart, computes, dumps, fix_modify freeze, velocity) and nothing is copied.
// `integrator stock` calls stock's hooks (the tests' oracle).
#include <cstddef>
#include <string>
#include <type_traits>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_multisphere_pgs.h"
#include "liggghts_access.h"
#include "modify.h"
#include "movbed/clump/counting_sort.h"
#include "multisphere.h"
#include "output.h"
#include "update.h"

namespace movbed::styles {
void FixMultispherePgs::find_body_columns() {
  LAMMPS_NS::CustomValueTracker& p = multisphere_.prop();
  const auto find = [&](auto*& column, const char* name) {
    column = p.getElementProperty<std::remove_reference_t<decltype(*column)>>(name);
    if (column == nullptr)
      error->all(FLERR, (std::string("fix multisphere/pgs: internal error: the body table of this "
                                     "LIGGGHTS has no '") +
                         name + "' of the expected type (use integrator stock)")
                            .c_str());
  };
  BodyColumns& c = columns_;
  find(c.xcm, "xcm"), find(c.vcm, "vcm"), find(c.angmom, "angmom"), find(c.omega, "omega");
  find(c.ex, "ex_space"), find(c.ey, "ey_space"), find(c.ez, "ez_space");
  find(c.fcm, "fcm"), find(c.torque, "torque"), find(c.inertia, "inertia");
  find(c.v_integrate, "v_integrate"), find(c.dragforce, "dragforce_cm");
  find(c.hdtorque, "hdtorque_cm"), find(c.quat, "quat"), find(c.masstotal, "masstotal");
  find(c.density, "density"), find(c.fflag, "fflag"), find(c.tflag, "tflag");
  find(c.start_step, "start_step");
}

// The integrator's view of the stock body table (each container holds its bodies' values in one
// contiguous block, body after body, as clump::BodySet expects), read once per hook: the
// storage moves when the table grows.
clump::BodySet FixMultispherePgs::stock_bodies() {
  clump::BodySet o;
  o.n = multisphere_.n_body();
  if (o.n == 0) return o;
  // The first row of a container, after checking that its rows are one block (LIGGGHTS'
  // memory_ns create/grow make them so; a different layout would be read wrongly).
  const auto block = [&](auto* container, const char* name, int width) {
    auto** rows = container->begin();
    if (rows[o.n - 1] != rows[0] + static_cast<std::ptrdiff_t>(width) * (o.n - 1))
      error->one(FLERR, (std::string("fix multisphere/pgs: internal error: the body table's '") +
                         name + "' is not one contiguous block (use integrator stock and sort 0)")
                            .c_str());
    return rows[0];
  };
  const BodyColumns& c = columns_;
  o.x = block(c.xcm, "xcm", 3), o.v = block(c.vcm, "vcm", 3);
  o.angmom = block(c.angmom, "angmom", 3), o.omega = block(c.omega, "omega", 3);
  o.ex = block(c.ex, "ex_space", 3), o.ey = block(c.ey, "ey_space", 3);
  o.ez = block(c.ez, "ez_space", 3), o.quat = block(c.quat, "quat", 4);
  o.f = block(c.fcm, "fcm", 3), o.torque = block(c.torque, "torque", 3);
  o.inertia = block(c.inertia, "inertia", 3), o.v_stream = block(c.v_integrate, "v_integrate", 3);
  o.mass = c.masstotal->begin();
  o.density = c.density->begin();
  o.free_force = block(c.fflag, "fflag", 3);
  o.free_torque = block(c.tflag, "tflag", 3);
  o.start_step = c.start_step->begin();
  return o;
}

clump::StepConstants FixMultispherePgs::step_constants() const {
  clump::StepConstants c;
  c.dtv = dtv, c.dtf = dtf, c.dtq = dtq;
  c.added_mass = CAdd_ * fluidDensity_;
  c.step = static_cast<int>(update->ntimestep);
  c.stream = stream_;
  return c;
}

// Local body -> every image of its spheres on this rank (owned and ghost atoms, as stock's
// set_xv places them), with each image's periodic box counts (from atom->image).
// Atoms and images change only at reneighbouring, which rebuilds this (index_bodies).
void FixMultispherePgs::index_placement() {
  const int nall = atom->nlocal + atom->nghost;
  place_image_.resize(3 * static_cast<std::size_t>(nall));
  std::vector<int>& owner = place_scratch_;
  owner.assign(nall, -1);
  const LAMMPS_NS::tagint* image = atom->image;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int i = 0; i < nall; ++i) {
    if (body_[i] < 0) continue;
    owner[i] = multisphere_.map(body_[i]);
    if (owner[i] < 0) continue;
    place_image_[3 * i] = static_cast<int>((image[i] & IMGMASK) - IMGMAX);
    place_image_[3 * i + 1] = static_cast<int>((image[i] >> IMGBITS & IMGMASK) - IMGMAX);
    place_image_[3 * i + 2] = static_cast<int>((image[i] >> IMG2BITS) - IMGMAX);
  }
  clump::group_by_key(owner.data(), nall, multisphere_.n_body(), place_start_, place_atom_,
                      threads_);
  place_nall_ = nall;
}

clump::Members FixMultispherePgs::placement() {
  const int nbody = multisphere_.n_body();
  if (place_nall_ != atom->nlocal + atom->nghost ||
      static_cast<int>(place_start_.size()) != nbody + 1)
    index_placement();  // a run's first step, or atoms changed outside a rebuild
  // the box lengths of this step (a deforming box changes them between rebuilds)
  return {place_start_.data(),
          place_atom_.data(),
          displace_ ? displace_[0] : nullptr,
          place_image_.data(),
          {domain->xprd, domain->yprd, domain->zprd},
          atom->nlocal};
}

void FixMultispherePgs::initial_integrate(int vflag) {
  if (integrator_ == Integrator::stock) {
    FixMultisphere::initial_integrate(vflag);
    return;
  }
  clump::BodySet bodies = stock_bodies();
  {
    StageTimer stage(stage_seconds_[kIntegrate]);
    if (sleep_) {
      index_rest();
      bodies.rest = rest_.data();
    }
    clump::first_half_step(bodies, step_constants(), threads_);
  }
  // stock's virial of the placement (v_tally) is never read: FixMultisphere has no virial_flag
  if (vflag)
    v_setup(vflag);
  else
    evflag = 0;
  if (bodies.n > 0) {
    StageTimer stage(stage_seconds_[kPlace]);
    clump::place_spheres(bodies, placement(), true, atom->x[0], atom->v[0], atom->omega[0],
                         threads_);
  }
  if (sleep_) mark_placed_at_rest();
  StageTimer stage(stage_seconds_[kBodyExchange]);
  reverse_sphere_motion();  // stock's reverse x/v/omega exchange, flagged ghosts only
}

// Whether anything can read the spheres' end-of-step velocities before the next step's
// initial_integrate: an end-of-step fix that Modify calls at this step (averages, prints, the
// fluid coupling, time-step checks), output at this step (thermo computes, dumps, restart
// files), the run's last step (the commands after the run, the next run's set-up), or any fix
// with a pre_initial_integrate hook (none in LIGGGHTS 3.8, but it would run first).
bool FixMultispherePgs::end_state_read() const {
  const LAMMPS_NS::bigint step = update->ntimestep;
  return step >= update->laststep || step == output->next || modify->n_pre_initial_integrate > 0 ||
         end_of_step_fires(*modify, step);
}

void FixMultispherePgs::final_integrate() {
  if (integrator_ == Integrator::stock) {
    FixMultisphere::final_integrate();
    return;
  }
  {
    StageTimer stage(stage_seconds_[kClumpSums]);
    calc_force(false);
  }
  clump::BodySet bodies = stock_bodies();
  {
    StageTimer stage(stage_seconds_[kIntegrate]);
    if (sleep_) {  // wake before the half step (a woken clump gets its kick), sleep after it
      index_rest();
      bodies.rest = rest_.data();
      wake_bodies(bodies);
    }
    clump::second_half_step(bodies, step_constants(), threads_);
    if (sleep_) put_to_sleep(bodies);
  }
  // The spheres' end-of-step velocities are read only by what runs between this step and the
  // next one's initial_integrate, which places every sphere again from its body (x, v and
  // omega, before any force, wall or insertion reads them). Stock sets them at every step;
  // here only where something can read them (end_state_read), and with them their two
  // exchanges between ranks.
  if (!end_state_read()) return;
  if (bodies.n > 0) {
    StageTimer stage(stage_seconds_[kPlace]);
    clump::place_spheres(bodies, placement(), false, atom->x[0], atom->v[0], atom->omega[0],
                         threads_);
  }
  StageTimer stage(stage_seconds_[kBodyExchange]);
  rev_comm_flag_ = LAMMPS_NS::MS_COMM_REV_V_OMEGA;
  reverse_comm();
  fw_comm_flag_ = LAMMPS_NS::MS_COMM_FW_V_OMEGA;
  forward_comm();
}

}  // namespace movbed::styles
