// fix multisphere/pgs: LIGGGHTS' primitive granular walls (fix wall/gran ... primitive) on this
// fix's threads. Modify::post_force calls the walls one after another on the master thread,
// each a pass over the atoms near its plane or cylinder: with the fix's contacts threaded,
// that pass was most of what stayed serial in a step (docs/theory/clump_contacts.md, "Walls on
// the threads"). For the walls that allow it, this fix takes their place in Modify's
// post_force list during a run and runs the same contact loop on its threads, each thread a
// range of atoms through all those walls (wall_contacts); every contact is LIGGGHTS' own model
// call (the wall's IGranularWall::compute_force), and each atom gets its walls' contributions
// in the walls' order, so the bits are those of LIGGGHTS' pass at any thread count.
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_multisphere_pgs.h"
#include "fix_property_atom.h"
#include "fix_wall_gran.h"
#include "granular_wall.h"
#include "liggghts_access.h"
#include "modify.h"
#include "movbed/clump/thread_range.h"
#include "neighbor.h"
#include "primitive_wall.h"
#include "update.h"

namespace movbed::styles {

// Whether a post_force fix is a wall whose post_force is exactly the primitive contact loop
// (FixWallGran::post_force_primitive, LIGGGHTS 3.8.0) with a contact model that keeps no state
// between calls but the atom's own history: a primitive wall/gran, not moving, with a
// Hertz or Hooke model, tangential history or none, no cohesion, rolling friction, heat,
// energy or stored wall force, and no compute wall/gran/local. Otherwise LIGGGHTS runs it.
bool FixMultispherePgs::may_thread_wall(LAMMPS_NS::Fix& fix) const {
  if (std::strcmp(fix.style, "wall/gran") != 0) return false;
  auto& wall = static_cast<LAMMPS_NS::FixWallGran&>(fix);
  if (wall.is_mesh_wall() || wall.primitiveWall() == nullptr) return false;
  const WallGranView view = wall_gran_view(wall);
  if (view.primitive != wall.primitiveWall() || view.model == nullptr) return false;
  if (view.moving || view.multicontact || view.sum_normal_force) return false;
  if (wall.store_force() || wall.compute_wall_gran_local() != nullptr || wall.heattransfer_flag() ||
      wall.store_force_contact() || wall.store_force_contact_stress() ||
      wall.fix_rigid() != nullptr)
    return false;
  if (wall.dnum() > 0 && view.history == nullptr) return false;
  auto model_is = [&](const char* kind, std::initializer_list<const char*> names) {
    for (const char* name : names)
      if (wall.contact_match(kind, name)) return true;
    return false;
  };
  return model_is("normal", {"hertz", "hooke"}) &&
         model_is("tangential", {"history", "no_history"}) && model_is("cohesion", {"off"}) &&
         model_is("rolling_friction", {"off"}) && model_is("surface", {"default"});
}

// Taken in setup (Modify::init has just rebuilt the post_force list), given back in post_run:
// the first run of consecutive walls that may be threaded leaves the list, and this fix's own
// entry moves to where that run began, so that every other fix keeps its place and order.
void FixMultispherePgs::take_walls(bool take) {
  int*& list = post_force_list(*modify);
  if (!user_post_force_.empty()) {
    std::copy(user_post_force_.begin(), user_post_force_.end(), list);
    modify->n_post_force = static_cast<int>(user_post_force_.size());
    user_post_force_.clear();
  }
  walls_.clear();
  wall_views_.clear();
  if (!take || update->whichflag != 1 || std::strcmp(update->integrate_style, "verlet") != 0 ||
      atom->radius == nullptr || atom->superquadric_flag || atom->shapetype_flag ||
      modify->find_fix_style("calculate/wall_dissipated_energy", 0) != nullptr)
    return;
  const int n = modify->n_post_force;
  int first = -1, end = -1;
  for (int k = 0; k < n; ++k) {
    const bool wall = may_thread_wall(*modify->fix[list[k]]);
    if (wall && first < 0) first = k;
    if (first >= 0 && !wall) {
      end = k;
      break;
    }
  }
  if (first < 0) return;
  if (end < 0) end = n;
  user_post_force_.assign(list, list + n);
  int mine = -1;
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k] == this) mine = k;
  std::vector<int> order;
  for (int k = 0; k < n; ++k) {
    if (k == first) order.push_back(mine);
    if (k >= first && k < end) {
      walls_.push_back(static_cast<LAMMPS_NS::FixWallGran*>(modify->fix[list[k]]));
      wall_views_.push_back(wall_gran_view(*walls_.back()));
    } else if (list[k] != mine) {
      order.push_back(list[k]);
    }
  }
  std::copy(order.begin(), order.end(), list);
  modify->n_post_force = static_cast<int>(order.size());
  std::string names;
  for (auto* wall : walls_) names += std::string(names.empty() ? "" : " ") + wall->id;
  if (names != walls_reported_ && comm->me == 0) {
    const std::string line = "fix multisphere/pgs: fix wall/gran " + names + ": contacts on " +
                             std::to_string(threads_) + " thread" + (threads_ > 1 ? "s" : "") +
                             " in this fix's post_force\n";
    if (screen) std::fputs(line.c_str(), screen);
    if (logfile) std::fputs(line.c_str(), logfile);
  }
  walls_reported_ = names;
}

void FixMultispherePgs::post_force(int) {
  if (walls_.empty()) return;
  StageTimer stage(stage_seconds_[kWalls]);
  wall_contacts();
}

namespace {

// FixWallGran::post_force_primitive's loop over one wall's neighbour list, for the atoms in
// [first, last) only (the list holds owned atoms in index order; the others are another
// thread's).
void primitive_wall_contacts(LAMMPS_NS::FixWallGran& wall, const WallGranView& view,
                             LAMMPS_NS::Atom& atom, double distance_multiplier, int first,
                             int last) {
  LIGGGHTS::ContactModels::SurfacesIntersectData sidata;
  sidata.is_wall = true;
  double delta[3] = {};
  double v_wall[3] = {0., 0., 0.};
  double** history = wall.dnum() > 0 ? view.history->array_atom : nullptr;
  const int dnum = wall.dnum();
  const int* mask = atom.mask;
  double** x = atom.x;
  const double* radius = atom.radius;
  const double cut = view.cutneighmax;
  int* neighbours = nullptr;
  const int count = wall.primitiveWall()->getNeighbors(neighbours);
  const int* begin = std::lower_bound(neighbours, neighbours + count, first);
  for (const int* it = begin; it != neighbours + count && *it < last; ++it) {
    const int i = *it;
    if (!(mask[i] & wall.groupbit)) continue;
    sidata.radi = radius[i];
    const double deltan = wall.primitiveWall()->resolveContact(x[i], sidata.radi, delta);
    if (deltan > cut) continue;
    if (deltan <= 0 || deltan < distance_multiplier * radius[i]) {
      const bool intersect = deltan <= 0;
      sidata.i = i;
      sidata.contact_history = history ? history[i] : nullptr;
      sidata.deltan = -deltan;
      sidata.delta[0] = -delta[0];
      sidata.delta[1] = -delta[1];
      sidata.delta[2] = -delta[2];
      view.model->compute_force(&wall, sidata, intersect, v_wall);
    } else if (history) {
      std::fill(history[i], history[i] + dnum, 0.0);
    }
  }
}

// The walls' entries below atom index b (each list in index order).
long entries_below(const std::vector<std::pair<const int*, int>>& lists, int b) {
  long below = 0;
  for (const auto& [list, count] : lists) below += std::lower_bound(list, list + count, b) - list;
  return below;
}

// The first atom index b in [0, nlocal] with at least `entries` entries below it.
int wall_split(const std::vector<std::pair<const int*, int>>& lists, long entries, int nlocal) {
  int lo = 0, hi = nlocal;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (entries_below(lists, mid) >= entries)
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
}

}  // namespace

// What each wall's post_force and post_force_wall set before the loop (the same values), then
// the loops: each thread takes a range of atoms through every wall in order. Where the ranges
// fall changes no result (each atom's walls stay in order on one thread), only the time: the
// atoms near the walls do not lie evenly in index order (the bench bed's three to one in the
// first half), and an entry costs more on the core that did not write the atom's force in
// the contact pass. So the ranges share out the walls' entries by each thread's measured
// seconds per entry (smoothed over the steps): equal times, not equal counts.
// NOTE: hand runs, bench bed, 2000 steps, history liggghts, 2026-12-24, the cores about 400 ns
// apart: the walls took 0.30 s on one thread. On two, with the contact pass's atom ranges
// 0.234 s (3,119 against 1,006 entries; 0.217 against 0.088 s per thread), with equal entries
// 0.25 s (0.237 against 0.132 s: the second thread's entries cost more), with the measured
// rates 0.178-0.18 s. The loop 2.06-2.09 s against 2.31-2.40 s with the walls left to
// LIGGGHTS (the code before, alternating), the same kinetic energy.
void FixMultispherePgs::wall_contacts() {
  for (WallGranView& view : wall_views_) {
    view.computeflag = 1;
    view.shearupdate = update->setupflag ? 0 : 1;
    view.addflag = 0;
    view.nlocal = atom->nlocal;
    view.x = atom->x;
    view.f = atom->f;
    view.radius = atom->radius;
    view.rmass = atom->rmass;
    view.cutneighmax = neighbor->cutneighmax;
  }
  const int nlocal = atom->nlocal;
  const int nwalls = static_cast<int>(walls_.size());
  wall_lists_.clear();
  long total = 0;
  for (auto* wall : walls_) {
    int* list = nullptr;
    const int count = wall->primitiveWall()->getNeighbors(list);
    wall_lists_.emplace_back(list, count);
    total += count;
    // each list is in index order (PrimitiveWall::buildNeighList, in the walls' pre_force of a
    // rebuild step), which the threads' ranges rely on: checked where it was built
    if (neighbor->ago == 0 && !std::is_sorted(list, list + count))
      error->one(FLERR, (std::string("fix multisphere/pgs: the neighbour list of fix ") + wall->id +
                         " is not in atom order")
                            .c_str());
  }
  const double multiplier = neighbor->contactDistanceFactor - 1.0;
  const int parts = threads_;
  wall_rate_.resize(parts, 0.0);
  wall_seconds_.assign(parts, 0.0);
  wall_entries_.assign(parts, 0);
  clump::split_by_rate(wall_rate_, total, wall_target_);
  const auto& lists = wall_lists_;
#pragma omp parallel num_threads(parts) if (parts > 1)
  {
    const int team = clump::team_size(), me = clump::thread_index();
    const long begin = team == parts ? wall_target_[me] : total * me / team;
    const long end = team == parts ? wall_target_[me + 1] : total * (me + 1) / team;
    const int first = me == 0 ? 0 : wall_split(lists, begin, nlocal);
    const int last = me + 1 == team ? nlocal : wall_split(lists, end, nlocal);
    const double start = omp_get_wtime();
    for (int w = 0; w < nwalls; ++w)
      primitive_wall_contacts(*walls_[w], wall_views_[w], *atom, multiplier, first, last);
    if (team == parts) {
      wall_seconds_[me] = omp_get_wtime() - start;
      wall_entries_[me] = entries_below(lists, last) - entries_below(lists, first);
    }
  }
  for (int t = 0; t < parts && parts > 1; ++t) {
    if (wall_entries_[t] < 16) continue;  // too few to time
    const double rate = wall_seconds_[t] / static_cast<double>(wall_entries_[t]);
    wall_rate_[t] = wall_rate_[t] > 0.0 ? 0.9 * wall_rate_[t] + 0.1 * rate : rate;
  }
}

}  // namespace movbed::styles
