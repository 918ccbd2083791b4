// fix multisphere/pgs: LIGGGHTS' primitive granular walls (fix wall/gran ... primitive) on this
// fix's threads. Modify::post_force calls the walls one after another on the master thread,
// each a pass over the atoms near its plane or cylinder: with the fix's contacts threaded,
// that pass was most of what stayed serial in a step (docs/theory/clump_contacts.md, "Walls on
// the threads"). For the walls that allow it, this fix takes their place in Modify's
// post_force list during a run and runs the same contact loop on its threads, each thread a
// range of atoms through all those walls (wall_contacts); every contact is LIGGGHTS' own model
// call (the wall's IGranularWall::compute_force), and each atom gets its walls' contributions
// in the walls' order, so the bits are those of LIGGGHTS' pass at any thread count. The walls'
// neighbour lists, which their pre_force builds at each reneighbouring (a pass over all atoms
// per wall), are built here on the threads too: the same test and the same lists. And a fix
// gravity in that run of post_force fixes is done here as well: LIGGGHTS' gravity leaves the
// atoms of clumps to the clump fix (their weight is added per clump), yet tests every atom at
// every step; here its pass goes over the atoms of its group in no clump only, listed at each
// reneighbouring, with its own arithmetic, in index order (the same forces and energy).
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
#include "fix_gravity.h"
#include "fix_multisphere_pgs.h"
#include "fix_property_atom.h"
#include "fix_wall_gran.h"
#include "granular_wall.h"
#include "liggghts_access.h"
#include "modify.h"
#include "movbed/clump/contact_law.h"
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

// Whether a post_force fix is a fix gravity whose post_force is the pass replaced here
// (free_atom_gravity): no variable (which its post_force would evaluate at each step), and
// leaving this fix's clump atoms out.
bool FixMultispherePgs::may_take_gravity(LAMMPS_NS::Fix& fix) const {
  if (std::strcmp(fix.style, "gravity") != 0) return false;
  const GravityView view = gravity_view(static_cast<LAMMPS_NS::FixGravity&>(fix));
  return view.constant && view.multisphere == this;
}

// Taken in setup (Modify::init has just rebuilt the post_force list), given back in post_run:
// the first run of consecutive walls that may be threaded (with a fix gravity among or next to
// them; a gravity alone where no wall is taken) leaves the list, and this fix's own entry moves
// to where that run began, so that every other fix keeps its place and order.
void FixMultispherePgs::take_walls(bool take) {
  int*& list = post_force_list(*modify);
  if (!user_post_force_.empty()) {
    std::copy(user_post_force_.begin(), user_post_force_.end(), list);
    modify->n_post_force = static_cast<int>(user_post_force_.size());
    user_post_force_.clear();
  }
  walls_.clear();
  wall_views_.clear();
  wall_kernel_.clear();
  wall_coefficients_.clear();
  gravities_.clear();
  wall_marked_.clear();
  wall_lists_checked_ = false;
  if (!take || update->whichflag != 1 || std::strcmp(update->integrate_style, "verlet") != 0 ||
      atom->radius == nullptr || atom->superquadric_flag || atom->shapetype_flag ||
      modify->find_fix_style("calculate/wall_dissipated_energy", 0) != nullptr)
    return;
  const int n = modify->n_post_force;
  // the first run of consecutive fixes taken that holds a wall, else the first run (gravity)
  int first = -1, end = -1;
  for (int k = 0; k < n;) {
    int stop = k;
    bool wall = false;
    for (; stop < n; ++stop) {
      LAMMPS_NS::Fix& fix = *modify->fix[list[stop]];
      const bool threaded_wall = may_thread_wall(fix);
      if (!threaded_wall && !may_take_gravity(fix)) break;
      wall = wall || threaded_wall;
    }
    if (stop > k && (first < 0 || wall)) {
      first = k;
      end = stop;
    }
    if (wall) break;
    k = stop + 1;
  }
  if (first < 0) return;
  user_post_force_.assign(list, list + n);
  int mine = -1;
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k] == this) mine = k;
  std::vector<int> order;
  for (int k = 0; k < n; ++k) {
    if (k == first) order.push_back(mine);
    if (k >= first && k < end) {
      LAMMPS_NS::Fix* fix = modify->fix[list[k]];
      if (std::strcmp(fix->style, "gravity") == 0) {
        gravities_.push_back({static_cast<LAMMPS_NS::FixGravity*>(fix), walls_.size(), {}});
        continue;
      }
      walls_.push_back(static_cast<LAMMPS_NS::FixWallGran*>(fix));
      wall_views_.push_back(wall_gran_view(*walls_.back()));
      LAMMPS_NS::FixWallGran& wall = *walls_.back();
      const bool hertz_history = wall.contact_match("normal", "hertz") &&
                                 wall.contact_match("tangential", "history") && wall.dnum() == 3;
      wall_kernel_.push_back(hertz_history ? kWallUnchecked : kWallModel);
      wall_coefficients_.emplace_back();
      for (int t = 0; t <= atom->ntypes; ++t)  // (type 0: none)
        wall_coefficients_.back().push_back(
            coefficients_.at(std::max(t, 1), wall.atom_type_wall()));
    } else if (list[k] != mine) {
      order.push_back(list[k]);
    }
  }
  std::copy(order.begin(), order.end(), list);
  modify->n_post_force = static_cast<int>(order.size());
  index_free_atoms();
  std::string names, line;
  for (auto* wall : walls_) names += std::string(names.empty() ? "" : " ") + wall->id;
  if (!walls_.empty())
    line = "fix multisphere/pgs: fix wall/gran " + names + ": contacts and neighbour lists on " +
           std::to_string(threads_) + " thread" + (threads_ > 1 ? "s" : "") +
           " in this fix's post_force and pre_neighbor\n";
  for (const TakenGravity& g : gravities_) {
    names += std::string(" gravity ") + g.fix->id;
    line += std::string("fix multisphere/pgs: fix gravity ") + g.fix->id +
            ": on the atoms in no clump only, in this fix's post_force\n";
  }
  if (names != walls_reported_ && comm->me == 0) {
    if (screen) std::fputs(line.c_str(), screen);
    if (logfile) std::fputs(line.c_str(), logfile);
  }
  walls_reported_ = names;
}

// NOTE: hand runs 2026-12-24 on a busy host (the serial bed's first 1000 steps took 3.4-4.5 s,
// about 1.3-1.5 s when quiet), bench rain, 1000 steps, history liggghts, 2 threads, 4 runs
// alternating with the binary before: the loop outside the fix's stages took 0.124-0.29 s
// (median 0.19) against 0.285-0.30 s (median 0.29), with the walls' stage (now their lists
// too) 0.37 against 0.41 s (medians); the loops themselves spread too much to compare. The
// rain's dumps after 600 steps are the same bits as before on 1 and 2 threads.
// The atoms of each taken gravity's group that are in no clump, in index order: at the start
// of a run and at each reneighbouring (pre_neighbor), the only steps at which atoms change
// index, arrive, leave or join a clump (insertion and deletion come with a reneighbouring).
void FixMultispherePgs::index_free_atoms() {
  const int nlocal = atom->nlocal;
  const int* mask = atom->mask;
  for (TakenGravity& g : gravities_) {
    g.free_atoms.clear();
    const int bit = g.fix->groupbit;
    for (int i = 0; i < nlocal; ++i)
      if ((mask[i] & bit) && belongs_to(i) < 0) g.free_atoms.push_back(i);
  }
}

// FixGravity::post_force (LIGGGHTS 3.8.0, rmass or per-type mass, no variable) over the free
// atoms: the same forces and the same potential energy, summed in the same order.
void FixMultispherePgs::free_atom_gravity(const TakenGravity& g) {
  const GravityView view = gravity_view(*g.fix);
  view.eflag = 0;
  view.egrav = 0.0;
  double** x = atom->x;
  double** f = atom->f;
  const double* rmass = atom->rmass;
  const double* mass = atom->mass;
  const int* type = atom->type;
  const double ax = view.xacc, ay = view.yacc, az = view.zacc;
  for (const int i : g.free_atoms) {
    const double m = rmass ? rmass[i] : mass[type[i]];
    f[i][0] += m * ax;
    f[i][1] += m * ay;
    f[i][2] += m * az;
    view.egrav -= m * (ax * x[i][0] + ay * x[i][1] + az * x[i][2]);
  }
}

// FixWallGran::pre_force's list of each taken wall that its pre_neighbor marked for a rebuild
// (LIGGGHTS 3.8.0: the atoms within the skin of the surface, PrimitiveWall::buildNeighList,
// with atoms that have a radius), each thread testing a range of atoms against every wall; the
// lists in index order as there. The wall's pre_force, which still runs, then finds its list
// built. Until a check was made on a list that held an atom, the walls' pre_force builds the
// lists, and post_force checks that they are the lists this fix finds (check_wall_lists).
void FixMultispherePgs::build_wall_lists() {
  wall_marked_.clear();
  for (const WallGranView& view : wall_views_) wall_marked_.push_back(view.rebuild_list);
  if (std::find(wall_marked_.begin(), wall_marked_.end(), 1) == wall_marked_.end()) {
    wall_marked_.clear();
    return;
  }
  if (!wall_lists_checked_) return;  // the walls build them; post_force checks them
  StageTimer stage(stage_seconds_[kWalls]);
  const int team = find_wall_neighbours(wall_marked_);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (!wall_marked_[w]) continue;
    LAMMPS_NS::ScalarContainer<int>& list = primitive_neighbours(*walls_[w]->primitiveWall());
    list.clearContainer();
    for (int t = 0; t < team; ++t)
      for (const int i : wall_found_[w * threads_ + t]) list.add(i);
    wall_views_[w].rebuild_list = false;
  }
  wall_marked_.clear();
}

// The atoms within the skin of each wall with `which` set, per thread (wall_found_: each
// thread a contiguous range of atoms, in index order); returns the threads.
int FixMultispherePgs::find_wall_neighbours(const std::vector<char>& which) {
  const std::size_t nwalls = walls_.size();
  const int nlocal = atom->nlocal;
  double** x = atom->x;
  const double* radius = atom->radius;
  const double threshold = neighbor->skin;
  if (wall_found_.size() < nwalls * threads_) wall_found_.resize(nwalls * threads_);
  int team = 1;
#pragma omp parallel num_threads(threads_)
  {
    const int me = clump::thread_index();
#pragma omp single
    team = clump::team_size();
    const auto [first, last] = clump::thread_range(nlocal);
    for (std::size_t w = 0; w < nwalls; ++w) {
      std::vector<int>& found = wall_found_[w * threads_ + me];
      found.clear();
      if (!which[w]) continue;
      LAMMPS_NS::PrimitiveWall& primitive = *walls_[w]->primitiveWall();
      for (int i = first; i < last; ++i)
        if (primitive.resolveNeighlist(x[i], radius[i], threshold)) found.push_back(i);
    }
  }
  return team;
}

// On the lists the walls' pre_force built, at each reneighbouring of a run until one of them
// held an atom: the same atoms as build_wall_lists would give, else an error (a LIGGGHTS whose
// wall/gran builds its lists otherwise, for example with half the skin as some versions do).
void FixMultispherePgs::check_wall_lists() {
  if (wall_lists_checked_ || wall_marked_.empty()) return;
  const int team = find_wall_neighbours(wall_marked_);
  bool compared = false;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (!wall_marked_[w]) continue;
    std::vector<int> mine;
    for (int t = 0; t < team; ++t) {
      const std::vector<int>& part = wall_found_[w * threads_ + t];
      mine.insert(mine.end(), part.begin(), part.end());
    }
    int* list = nullptr;
    const int count = walls_[w]->primitiveWall()->getNeighbors(list);
    if (!std::equal(mine.begin(), mine.end(), list, list + count))
      error->one(FLERR,
                 (std::string("fix multisphere/pgs: the neighbour list of fix ") + walls_[w]->id +
                  " (" + std::to_string(count) + " atoms) is not the one this fix builds for it (" +
                  std::to_string(mine.size()) +
                  " atoms within the skin of the wall): this LIGGGHTS builds its walls' "
                  "lists otherwise")
                     .c_str());
    compared = compared || count > 0;
  }
  wall_marked_.clear();
  wall_lists_checked_ = compared;
}

// The taken fixes in their order: the walls between two gravities in one threaded pass.
void FixMultispherePgs::post_force(int) {
  if (walls_.empty() && gravities_.empty()) return;
  StageTimer stage(stage_seconds_[kWalls]);
  check_wall_lists();
  std::size_t wall = 0;
  for (std::size_t g = 0; g <= gravities_.size(); ++g) {
    const std::size_t until = g < gravities_.size() ? gravities_[g].before_wall : walls_.size();
    if (until > wall) wall_contacts(wall, until);
    wall = until;
    if (g < gravities_.size()) free_atom_gravity(gravities_[g]);
  }
}

namespace {

// The wall contact of atom i through movbed's kernel: what Granular::compute_force computes
// and adds for a Hertz model with tangential history at its default settings (the wall's
// kernel choice checks that on probe contacts), with the coefficients of the atom's type and
// the wall's. delta and deltan as PrimitiveWall::resolveContact gives them.
inline void kernel_wall_contact(const LAMMPS_NS::Atom& atom, int i, const double delta[3],
                                double deltan, const clump::ContactCoefficients* wall_types,
                                double dt, bool update_history, double* shear) {
  clump::WallContact c;
  for (int a = 0; a < 3; ++a) c.delta[a] = -delta[a];
  c.overlap = -deltan;
  c.r_i = atom.radius[i];
  c.m_i = atom.rmass[i];
  c.v_i = atom.v[i];
  c.w_i = atom.omega[i];
  clump::WallForce out;
  clump::hertz_mindlin_wall_force(c, wall_types[atom.type[i]], dt, update_history, shear, out);
  for (int a = 0; a < 3; ++a) {
    atom.f[i][a] += out.F[a];
    atom.torque[i][a] += out.torque[a];
  }
}

// FixWallGran::post_force_primitive's loop over one wall's neighbour list, for the atoms in
// [first, last) only (the list holds owned atoms in index order; the others are another
// thread's). wall_types: the coefficients of each atom type with the wall's (indexed by atom
// type) where movbed's kernel computes the touching contacts, else null (the wall's model).
// The rows an entry reads are prefetched a few entries ahead: the list is sparse in the atoms,
// and the loop waits mostly on memory, not on the contact arithmetic.
// NOTE: hand runs, bench bed, 1000 steps, 1 thread, 2026-12-25, host busy (alternating): the
// walls stage took 0.154-0.171 of the loop with the wall's model for every contact (perf: the
// model's call about 15 % of the stage, the rest the loads of each entry's rows), 0.147-0.162
// with the kernel, 0.136-0.141 with the kernel and the vector rows prefetched, 0.098-0.118
// with the radius, mask, mass and type prefetched too; the dumps of the bed (1000 steps) and of
// the rain (600 steps, 1 and 2 threads) the same files as with the model.
void primitive_wall_contacts(LAMMPS_NS::FixWallGran& wall, const WallGranView& view,
                             LAMMPS_NS::Atom& atom, double distance_multiplier, int first, int last,
                             const clump::ContactCoefficients* wall_types, double dt) {
  const bool update_history = view.computeflag && view.shearupdate;
  constexpr int kAhead = 8;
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
  const int* const end = neighbours + count;
  for (const int* it = begin; it != end && *it < last; ++it) {
    const int i = *it;
    if (end - it > kAhead) {  // the per-atom rows an entry reads, kAhead entries ahead
      const int ahead = it[kAhead];
      __builtin_prefetch(x[ahead]);
      __builtin_prefetch(atom.f[ahead], 1);
      __builtin_prefetch(atom.torque[ahead], 1);
      __builtin_prefetch(atom.v[ahead]);
      __builtin_prefetch(atom.omega[ahead]);
      if (history) __builtin_prefetch(history[ahead], 1);
      __builtin_prefetch(radius + ahead);
      __builtin_prefetch(mask + ahead);
      __builtin_prefetch(atom.rmass + ahead);
      __builtin_prefetch(atom.type + ahead);
    }
    if (!(mask[i] & wall.groupbit)) continue;
    sidata.radi = radius[i];
    const double deltan = wall.primitiveWall()->resolveContact(x[i], sidata.radi, delta);
    if (deltan > cut) continue;
    if (deltan <= 0 && wall_types != nullptr) {
      kernel_wall_contact(atom, i, delta, deltan, wall_types, dt, update_history, history[i]);
    } else if (deltan <= 0 || deltan < distance_multiplier * radius[i]) {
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

// Which of the walls [first, last) not yet checked movbed's kernel may take (wall_kernel_agrees),
// once this rank holds an atom to probe with; says so in the log (rank 0's choice) once every
// taken wall chose, where that differs from the last line.
void FixMultispherePgs::choose_wall_kernels(std::size_t first, std::size_t last) {
  if (atom->nlocal == 0) return;
  bool chose = false;
  for (std::size_t w = first; w < last; ++w)
    if (wall_kernel_[w] == kWallUnchecked) {
      wall_kernel_[w] = wall_kernel_agrees(w) ? kWallKernel : kWallModel;
      chose = true;
    }
  if (!chose) return;
  for (std::size_t w = 0; w < walls_.size(); ++w)  // one line once the walls of every group chose
    if (wall_kernel_[w] == kWallUnchecked) return;
  std::string kernel, model, names;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    std::string& to = wall_kernel_[w] == kWallKernel ? kernel : model;
    to += std::string(to.empty() ? "" : " ") + walls_[w]->id;
    names += std::string(walls_[w]->id) + (wall_kernel_[w] == kWallKernel ? "+ " : "- ");
  }
  if (names == wall_kernels_reported_ || comm->me != 0) return;
  wall_kernels_reported_ = names;
  std::string line;
  if (!kernel.empty())
    line += "fix multisphere/pgs: fix wall/gran " + kernel +
            ": touching contacts by movbed's Hertz wall kernel (the wall's own model's results "
            "to the bit on probe contacts)\n";
  if (!model.empty())
    line += "fix multisphere/pgs: fix wall/gran " + model +
            ": contacts by the wall's own model (not Hertz with tangential history at its "
            "default settings, or a probe contact gave other bits than movbed's kernel)\n";
  if (screen) std::fputs(line.c_str(), screen);
  if (logfile) std::fputs(line.c_str(), logfile);
}

// Whether movbed's wall kernel (clump::hertz_mindlin_wall_force with the coefficients this fix
// read) gives the results of the wall's own model, to the bit, on probe contacts with every atom
// type: approaching and sticking (the tangential damping), separating fast from a small overlap
// (a negative normal force, which the model's limitForce would clamp), sliding (the Coulomb
// cap), and with the history not updated (LIGGGHTS' setup). The model's settings are out of
// reach of this fix; the probes catch those that change a force. The probes run the model's
// compute_force on owned atom 0 (its force, torque, velocities, type and wall history set for
// the probe and put back after), then the kernel through kernel_wall_contact, the call the wall
// loop makes, from the same state.
bool FixMultispherePgs::wall_kernel_agrees(std::size_t w) {
  LAMMPS_NS::FixWallGran& wall = *walls_[w];
  WallGranView& view = wall_views_[w];
  const int i = 0;
  double** history = view.history->array_atom;
  double* const rows[5] = {atom->f[i], atom->torque[i], atom->v[i], atom->omega[i], history[i]};
  double saved[5][3];
  for (int r = 0; r < 5; ++r) std::copy(rows[r], rows[r] + 3, saved[r]);
  const int saved_type = atom->type[i];
  const int saved_compute = view.computeflag, saved_shear = view.shearupdate;
  const double radius = atom->radius[i];
  // the wall normal n, a tangent t and t x n (unit vectors, in sevenths)
  const double n[3] = {2.0 / 7, 3.0 / 7, 6.0 / 7}, t[3] = {3.0 / 7, -6.0 / 7, 2.0 / 7};
  const double axis[3] = {-6.0 / 7, -2.0 / 7, 3.0 / 7};
  struct Probe {
    double overlap, v_normal, v_tangent, spin, shear;  // overlap and shear / radius
    bool update;
  };
  const Probe probes[] = {{1e-2, -0.5, 0.05, 3.0, 0.0, true},
                          {1e-6, 5.0, 0.0, 0.0, 0.0, true},
                          {3e-2, -0.1, 0.5, 20.0, 5e-2, true},
                          {1e-2, -0.5, 0.05, 3.0, 1e-3, false}};
  bool agree = true;
  for (int type = 1; type <= atom->ntypes && agree; ++type)
    for (const Probe& p : probes) {
      atom->type[i] = type;
      double v[3], spin[3], shear[3];
      for (int a = 0; a < 3; ++a) {
        v[a] = p.v_normal * n[a] + p.v_tangent * t[a];
        spin[a] = p.spin * axis[a];
        shear[a] = p.shear * radius * t[a];
        atom->f[i][a] = atom->torque[i][a] = 0.0;
        atom->v[i][a] = v[a];
        atom->omega[i][a] = spin[a];
        history[i][a] = shear[a];
      }
      view.computeflag = 1;
      view.shearupdate = p.update ? 1 : 0;
      // as primitive_wall_contacts calls the model: delta and the overlap from resolveContact
      double delta[3];
      const double deltan = -p.overlap * radius;
      for (int a = 0; a < 3; ++a) delta[a] = -(radius + deltan) * n[a];
      LIGGGHTS::ContactModels::SurfacesIntersectData sidata;
      sidata.is_wall = true;
      sidata.radi = radius;
      sidata.i = i;
      sidata.contact_history = history[i];
      sidata.deltan = -deltan;
      for (int a = 0; a < 3; ++a) sidata.delta[a] = -delta[a];
      double v_wall[3] = {0., 0., 0.};
      view.model->compute_force(&wall, sidata, true, v_wall);
      // the same contact from the same state through the call primitive_wall_contacts makes
      double model[3][3];
      for (int a = 0; a < 3; ++a) {
        model[0][a] = atom->f[i][a], model[1][a] = atom->torque[i][a];
        model[2][a] = history[i][a];
        atom->f[i][a] = atom->torque[i][a] = 0.0;
        history[i][a] = shear[a];
      }
      kernel_wall_contact(*atom, i, delta, deltan, wall_coefficients_[w].data(), update->dt,
                          p.update, history[i]);
      for (int a = 0; a < 3; ++a)
        agree = agree && std::memcmp(&model[0][a], &atom->f[i][a], sizeof(double)) == 0 &&
                std::memcmp(&model[1][a], &atom->torque[i][a], sizeof(double)) == 0 &&
                std::memcmp(&model[2][a], &history[i][a], sizeof(double)) == 0;
    }
  for (int r = 0; r < 5; ++r) std::copy(saved[r], saved[r] + 3, rows[r]);
  atom->type[i] = saved_type;
  view.computeflag = saved_compute;
  view.shearupdate = saved_shear;
  return agree;
}

// What each wall's post_force and post_force_wall set before the loop (the same values), then
// the loops: each thread takes a range of atoms through every wall in order. Where the ranges
// fall changes no result (each atom's walls stay in order on one thread), only the time: the
// atoms near the walls do not lie evenly in index order (the bench bed's three to one in the
// first half), and an entry costs more on the core that did not write the atom's force in
// the contact pass. So the ranges share out the walls' entries by each thread's measured
// seconds per entry (smoothed over the steps): equal times, not equal counts; and in blocks of
// entries (the atoms that hold them), so that a thread late at one step has its last blocks
// taken by the other (clump::StealingRanges).
// NOTE: hand runs, bench bed, 2000 steps, history liggghts, 2026-12-24, the cores about 400 ns
// apart: the walls took 0.30 s on one thread. On two, with the contact pass's atom ranges
// 0.234 s (3,119 against 1,006 entries; 0.217 against 0.088 s per thread), with equal entries
// 0.25 s (0.237 against 0.132 s: the second thread's entries cost more), with the measured
// rates 0.178-0.18 s. The loop 2.06-2.09 s against 2.31-2.40 s with the walls left to
// LIGGGHTS (the code before, alternating), the same kinetic energy.
void FixMultispherePgs::wall_contacts(std::size_t first_wall, std::size_t last_wall) {
  for (std::size_t w = first_wall; w < last_wall; ++w) {
    WallGranView& view = wall_views_[w];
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
  choose_wall_kernels(first_wall, last_wall);
  const double dt = update->dt;
  const int nlocal = atom->nlocal;
  wall_lists_.clear();
  long total = 0;
  for (std::size_t w = first_wall; w < last_wall; ++w) {
    LAMMPS_NS::FixWallGran* wall = walls_[w];
    int* list = nullptr;
    const int count = wall->primitiveWall()->getNeighbors(list);
    wall_lists_.emplace_back(list, count);
    total += count;
    // each list is in index order (build_wall_lists, or PrimitiveWall::buildNeighList in the
    // wall's pre_force, at a rebuild step), which the threads' ranges rely on: checked then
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
  // the threads' ranges of entries in blocks, a late thread's last blocks taken by another
  // (clump::StealingRanges); a block's entries are those of a range of atoms, every wall
  wall_bounds_.resize(static_cast<std::size_t>(parts) + 1);
  for (int t = 0; t <= parts; ++t) wall_bounds_[t] = static_cast<int>(wall_target_[t]);
  wall_share_.reset(wall_bounds_.data(), parts, kWallBlock);
  const int total_entries = static_cast<int>(total);
  const auto atom_at = [&](int entry) {
    return entry == 0 ? 0 : entry == total_entries ? nlocal : wall_split(lists, entry, nlocal);
  };
#pragma omp parallel num_threads(parts) if (parts > 1)
  {
    const int team = clump::team_size(), me = clump::thread_index();
    const double start = omp_get_wtime();
    long entries = 0;
    clump::StealingRanges::Block block;
    while (wall_share_.next(me, block)) {
      const int first = atom_at(block.first), last = atom_at(block.last);
      for (std::size_t w = first_wall; w < last_wall; ++w)
        primitive_wall_contacts(
            *walls_[w], wall_views_[w], *atom, multiplier, first, last,
            wall_kernel_[w] == kWallKernel ? wall_coefficients_[w].data() : nullptr, dt);
      entries += block.last - block.first;
    }
    if (team == parts) {
      wall_seconds_[me] = omp_get_wtime() - start;
      wall_entries_[me] = entries;
    }
  }
  for (int t = 0; t < parts && parts > 1; ++t) {
    if (wall_entries_[t] < 16) continue;  // too few to time
    const double rate = wall_seconds_[t] / static_cast<double>(wall_entries_[t]);
    wall_rate_[t] = wall_rate_[t] > 0.0 ? 0.9 * wall_rate_[t] + 0.1 * rate : rate;
  }
}

}  // namespace movbed::styles
