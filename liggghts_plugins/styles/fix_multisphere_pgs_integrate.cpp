// fix multisphere/pgs: the clump integrator (keyword `integrator movbed`, the default). Stock's
// body table stays the owner of record: each hook copies the bodies into movbed's
// structure-of-arrays set (clump::BodySet), advances them there (clump/rigid_body.h, stock's
// arithmetic to the bit, threaded over bodies), places the member spheres, and copies back what
// it changed, so that everything LIGGGHTS does between the hooks (insertion, migration, lost
// clumps, restart, computes, dumps, fix_modify freeze, velocity) reads and writes the stock
// table as before. `integrator stock` calls stock's hooks (the tests' oracle).
#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_multisphere_pgs.h"
#include "modify.h"
#include "movbed/clump/counting_sort.h"
#include "multisphere.h"
#include "update.h"

namespace movbed::styles {
namespace {
using V3 = LAMMPS_NS::VectorContainer<double, 3>;
using V4 = LAMMPS_NS::VectorContainer<double, 4>;
using B3 = LAMMPS_NS::VectorContainer<bool, 3>;
using S = LAMMPS_NS::ScalarContainer<double>;
using I = LAMMPS_NS::ScalarContainer<int>;
}  // namespace

// The stock containers, looked up once per hook (their storage moves when the table grows).
struct FixMultispherePgs::StockBodies {
  double **x, **v, **f, **torque, **angmom, **omega, **quat, **inertia, **ex, **ey, **ez,
      **v_stream;
  double *mass, *density;
  bool **fflag, **tflag;
  int* start_step;
  explicit StockBodies(LAMMPS_NS::CustomValueTracker& p)
      : x(p.getElementProperty<V3>("xcm")->begin()),
        v(p.getElementProperty<V3>("vcm")->begin()),
        f(p.getElementProperty<V3>("fcm")->begin()),
        torque(p.getElementProperty<V3>("torque")->begin()),
        angmom(p.getElementProperty<V3>("angmom")->begin()),
        omega(p.getElementProperty<V3>("omega")->begin()),
        quat(p.getElementProperty<V4>("quat")->begin()),
        inertia(p.getElementProperty<V3>("inertia")->begin()),
        ex(p.getElementProperty<V3>("ex_space")->begin()),
        ey(p.getElementProperty<V3>("ey_space")->begin()),
        ez(p.getElementProperty<V3>("ez_space")->begin()),
        v_stream(p.getElementProperty<V3>("v_integrate")->begin()),
        mass(p.getElementProperty<S>("masstotal")->begin()),
        density(p.getElementProperty<S>("density")->begin()),
        fflag(p.getElementProperty<B3>("fflag")->begin()),
        tflag(p.getElementProperty<B3>("tflag")->begin()),
        start_step(p.getElementProperty<I>("start_step")->begin()) {}
};

clump::StepConstants FixMultispherePgs::step_constants() const {
  clump::StepConstants c;
  c.dtv = dtv, c.dtf = dtf, c.dtq = dtq;
  c.added_mass = CAdd_ * fluidDensity_;
  c.step = static_cast<int>(update->ntimestep);
  c.stream = modify->n_fixes_style("insert/stream") > 0;
  return c;
}

void FixMultispherePgs::load_bodies(const StockBodies& s) {
  const int n = multisphere_.n_body();
  bodies_.resize(n);
  clump::BodySet& o = bodies_;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int b = 0; b < n; ++b) {
    for (int k = 0; k < 3; ++k) {
      o.x[k][b] = s.x[b][k], o.v[k][b] = s.v[b][k], o.f[k][b] = s.f[b][k];
      o.torque[k][b] = s.torque[b][k], o.angmom[k][b] = s.angmom[b][k];
      o.omega[k][b] = s.omega[b][k], o.inertia[k][b] = s.inertia[b][k];
      o.ex[k][b] = s.ex[b][k], o.ey[k][b] = s.ey[b][k], o.ez[k][b] = s.ez[b][k];
      o.v_stream[k][b] = s.v_stream[b][k];
    }
    for (int k = 0; k < 4; ++k) o.quat[k][b] = s.quat[b][k];
    o.mass[b] = s.mass[b], o.density[b] = s.density[b], o.start_step[b] = s.start_step[b];
    o.free_force[b] =
        static_cast<unsigned char>(s.fflag[b][0] | s.fflag[b][1] << 1 | s.fflag[b][2] << 2);
    o.free_torque[b] =
        static_cast<unsigned char>(s.tflag[b][0] | s.tflag[b][1] << 1 | s.tflag[b][2] << 2);
  }
}

// What a half step changed back into the stock table (the pose only after the first half).
void FixMultispherePgs::store_bodies(StockBodies& s, bool pose) {
  const clump::BodySet& o = bodies_;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int b = 0; b < o.n; ++b) {
    for (int k = 0; k < 3; ++k) {
      s.v[b][k] = o.v[k][b], s.angmom[b][k] = o.angmom[k][b], s.omega[b][k] = o.omega[k][b];
      if (!pose) continue;
      s.x[b][k] = o.x[k][b], s.ex[b][k] = o.ex[k][b], s.ey[b][k] = o.ey[k][b];
      s.ez[b][k] = o.ez[k][b];
    }
    if (pose)
      for (int k = 0; k < 4; ++k) s.quat[b][k] = o.quat[k][b];
  }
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
  for (int i = 0; i < nall; ++i) {
    if (body_[i] < 0) continue;
    owner[i] = multisphere_.map(body_[i]);
    if (owner[i] < 0) continue;
    place_image_[3 * i] = static_cast<int>((image[i] & IMGMASK) - IMGMAX);
    place_image_[3 * i + 1] = static_cast<int>((image[i] >> IMGBITS & IMGMASK) - IMGMAX);
    place_image_[3 * i + 2] = static_cast<int>((image[i] >> IMG2BITS) - IMGMAX);
  }
  clump::group_by_key(owner.data(), nall, multisphere_.n_body(), place_start_, place_atom_);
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
          {domain->xprd, domain->yprd, domain->zprd}};
}

void FixMultispherePgs::initial_integrate(int vflag) {
  if (integrator_ == Integrator::stock) {
    FixMultisphere::initial_integrate(vflag);
    return;
  }
  StockBodies stock(multisphere_.prop());
  load_bodies(stock);
  clump::first_half_step(bodies_, step_constants(), threads_);
  store_bodies(stock, true);
  // stock's virial of the placement (v_tally) is never read: FixMultisphere has no virial_flag
  if (vflag)
    v_setup(vflag);
  else
    evflag = 0;
  if (bodies_.n > 0)
    clump::place_spheres(bodies_, placement(), true, atom->x[0], atom->v[0], atom->omega[0],
                         threads_);
  rev_comm_flag_ = LAMMPS_NS::MS_COMM_REV_X_V_OMEGA;
  reverse_comm();
}

void FixMultispherePgs::final_integrate() {
  if (integrator_ == Integrator::stock) {
    FixMultisphere::final_integrate();
    return;
  }
  calc_force(false);
  StockBodies stock(multisphere_.prop());
  load_bodies(stock);
  clump::second_half_step(bodies_, step_constants(), threads_);
  store_bodies(stock, false);
  if (bodies_.n > 0)
    clump::place_spheres(bodies_, placement(), false, atom->x[0], atom->v[0], atom->omega[0],
                         threads_);
  rev_comm_flag_ = LAMMPS_NS::MS_COMM_REV_V_OMEGA;
  reverse_comm();
  fw_comm_flag_ = LAMMPS_NS::MS_COMM_FW_V_OMEGA;
  forward_comm();
}

}  // namespace movbed::styles
