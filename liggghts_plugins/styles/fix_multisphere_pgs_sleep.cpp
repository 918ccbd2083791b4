// fix multisphere/pgs: sleeping clumps (keyword sleep yes; docs/theory/clump_contacts.md,
// "Sleeping clumps"). A clump that has been calm for sleep_time (centre speed and rim speed of
// its spin below sleep_speed, net force and torque below half of wake_force times its weight,
// and its weight times its bounding radius) is put to sleep: its velocity, angular momentum and
// spin are set to zero and it is held where it is (clump::Rest: the half steps skip it, its
// spheres are placed once more at rest and then left). The pair table then evaluates a contact
// between two of its owned spheres at rest once and reuses that force (PairTable: nothing
// between them moves). A sleeping clump still gets every force and torque (its reused contacts,
// contacts with moving spheres, walls, gravity, the fluid): it wakes as soon as the net force
// exceeds wake_force times its weight, or the net torque wake_force times weight times bounding
// radius, or something gave it a velocity (a command between runs). The states are per rank and
// not written to restart files: a clump that moves to another rank, and every clump after
// read_restart, starts awake.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "error.h"
#include "fix_gravity.h"
#include "fix_multisphere_pgs.h"
#include "multisphere.h"
#include "update.h"

namespace movbed::styles {

double FixMultispherePgs::gravity_magnitude() const {
  if (fix_gravity_ == nullptr) return 0.0;
  double g[3];
  fix_gravity_->get_gravity(g);
  return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

// The per-body arrays follow the body table: unchanged when every local body has the tag it
// had (checked at each use; the table changes only at reneighbouring and insertion), else
// looked up by tag, a body not found (new, or arrived from another rank) starting awake.
void FixMultispherePgs::index_rest() {
  const int nbody = multisphere_.n_body();
  bool same = static_cast<int>(rest_tag_.size()) == nbody;
  for (int b = 0; same && b < nbody; ++b) same = rest_tag_[b] == multisphere_.tag(b);
  if (same) return;
  std::unordered_map<int, int> before;
  before.reserve(rest_tag_.size());
  for (std::size_t k = 0; k < rest_tag_.size(); ++k) before[rest_tag_[k]] = static_cast<int>(k);
  std::vector<unsigned char> rest(nbody, clump::kAwake);
  std::vector<int> calm(nbody, 0), tags(nbody);
  for (int b = 0; b < nbody; ++b) {
    tags[b] = multisphere_.tag(b);
    const auto it = before.find(tags[b]);
    if (it == before.end()) continue;
    rest[b] = rest_[it->second];
    calm[b] = calm_steps_[it->second];
  }
  rest_.swap(rest);
  calm_steps_.swap(calm);
  rest_tag_.swap(tags);
  sphere_rest_stale_ = true;
}

// After the clump sums, before the second half step (so that a woken clump gets its full kick):
// a sleeping clump whose net force or torque exceeds the wake threshold, or that was given a
// velocity, wakes.
void FixMultispherePgs::wake_bodies(const clump::BodySet& bodies) {
  const double g = gravity_magnitude();
  for (int b = 0; b < bodies.n; ++b) {
    if (rest_[b] == clump::kAwake) continue;
    const double *f = bodies.f + 3 * b, *t = bodies.torque + 3 * b;
    const double *v = bodies.v + 3 * b, *m = bodies.angmom + 3 * b;
    const double limit = wake_force_ * bodies.mass[b] * g;
    const double r = multisphere_.r_bound(b);
    const double force2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    const double torque2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    const bool moved = v[0] != 0 || v[1] != 0 || v[2] != 0 || m[0] != 0 || m[1] != 0 || m[2] != 0;
    if (!(force2 > limit * limit || torque2 > limit * limit * r * r || moved)) continue;
    rest_[b] = clump::kAwake;
    calm_steps_[b] = 0;
    sphere_rest_stale_ = true;
    ++woken_;
  }
}

// After the second half step: an awake clump calm for sleep_time in a row is put to sleep, at
// rest. Clumps still streaming in (fix insert/stream) stay awake.
void FixMultispherePgs::put_to_sleep(const clump::BodySet& bodies) {
  const double g = gravity_magnitude();
  const long steps = std::max(1L, std::lround(sleep_time_ / update->dt));
  const clump::StepConstants c = step_constants();
  const double v2_limit = sleep_speed_ * sleep_speed_;
  for (int b = 0; b < bodies.n; ++b) {
    if (rest_[b] != clump::kAwake) continue;
    if (c.stream && c.step < bodies.start_step[b]) {
      calm_steps_[b] = 0;
      continue;
    }
    const double *f = bodies.f + 3 * b, *t = bodies.torque + 3 * b;
    double *v = bodies.v + 3 * b, *m = bodies.angmom + 3 * b, *w = bodies.omega + 3 * b;
    const double limit = 0.5 * wake_force_ * bodies.mass[b] * g;
    const double r = multisphere_.r_bound(b);
    const double speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const double spin2 = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * r * r;
    const double force2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    const double torque2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    const bool calm = speed2 < v2_limit && spin2 < v2_limit && force2 < limit * limit &&
                      torque2 < limit * limit * r * r;
    calm_steps_[b] = calm ? calm_steps_[b] + 1 : 0;
    if (calm_steps_[b] < steps) continue;
    rest_[b] = clump::kAsleep;
    for (int k = 0; k < 3; ++k) v[k] = m[k] = w[k] = 0.0;
    sphere_rest_stale_ = true;
    ++slept_;
  }
}

// After the placement of initial_integrate: the clumps put to sleep have their spheres at rest.
void FixMultispherePgs::mark_placed_at_rest() {
  for (unsigned char& r : rest_)
    if (r == clump::kAsleep) {
      r = clump::kAsleepPlaced;
      sphere_rest_stale_ = true;
    }
}

// At each pair-table rebuild: the owned local body of each sphere in sorted order.
void FixMultispherePgs::index_sphere_bodies() {
  if (!sleep_) return;
  const clump::SphereData s = sorted_.view();
  sphere_body_.assign(s.n, -1);
  for (int k = 0; k < s.n; ++k) {
    if (!s.is_owned(k)) continue;
    const int tag = body_[s.atom_index(k)];
    if (tag >= 0) sphere_body_[k] = multisphere_.map(tag);
  }
  sphere_rest_stale_ = true;
}

// Per sorted sphere: held at rest (owned, of a local clump asleep and placed at rest).
const unsigned char* FixMultispherePgs::sphere_rest() {
  if (!sphere_rest_stale_) return sphere_rest_.data();
  const std::size_t n = sphere_body_.size();
  sphere_rest_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const int b = sphere_body_[k];
    sphere_rest_[k] =
        b >= 0 && b < static_cast<int>(rest_.size()) && rest_[b] == clump::kAsleepPlaced;
  }
  sphere_rest_stale_ = false;
  ++sphere_rest_version_;
  return sphere_rest_.data();
}

}  // namespace movbed::styles
