// fix movbed/fluid, coupling (fix_movbed_fluid.h; method in docs/theory/coupling.md): every
// interval the spheres of the coupled integrator fix, owned and ghost, are mapped onto the fluid
// block (solid fraction, covered faces with their rigid velocity); after the fluid has advanced
// the interval, the momentum the covered faces exchanged becomes a force and a torque per sphere
// (ghost contributions summed onto their owners by reverse communication), held in per-atom
// arrays and added to the atoms at every DEM step of the next interval (post_force).
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_movbed_fluid.h"
#include "fix_multisphere.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

namespace movbed::styles {

using namespace LAMMPS_NS;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Per-atom columns: the fluid force (0-2, N) and torque (3-5, N m) of the interval, and the
// momentum of the virtual fluid inside the sphere's covered faces (6-8, N s; remapping term).
constexpr int kColumns = 9, kMomentum = 6;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void FixMovbedFluid::init_coupling() {
  const int index = modify->find_fix(settings_.couple.c_str());
  if (index < 0)
    fail("keyword 'couple': fix '" + settings_.couple +
         "' does not exist (couple the ID of the particles' fix multisphere, multisphere/pgs or "
         "nve/sphere)");
  particles_ = modify->fix[index];
  const std::string kind = particles_->style;
  if (kind.rfind("multisphere", 0) == 0)
    integrator_ = Integrator::multisphere;
  else if (kind == "nve/sphere")
    integrator_ = Integrator::spheres;
  else
    fail("keyword 'couple': fix '" + settings_.couple + "' has style '" + kind +
         "', not a particle integrator (allowed: multisphere, multisphere/pgs, nve/sphere)");
  particle_groupbit_ = particles_->groupbit;
  if (!atom->sphere_flag)
    fail("keyword 'couple' needs 'atom_style sphere' (radius, omega, torque)");
  if (!comm->ghost_velocity)
    fail("keyword 'couple' needs 'communicate single vel yes' (rigid velocity of ghost spheres)");
}

// The coupled spheres this rank sees, owned and ghost, with their body keys.
void FixMovbedFluid::gather_spheres() {
  spheres_.clear();
  slot_atom_.clear();
  // NOTE: every fix whose style starts with "multisphere" is a FixMultisphere (LIGGGHTS itself
  // casts them so); belongs_to(i) is the body tag of atom i, ghosts included.
  auto* clumps =
      integrator_ == Integrator::multisphere ? static_cast<FixMultisphere*>(particles_) : nullptr;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; ++i) {
    if (!(atom->mask[i] & particle_groupbit_)) continue;
    const std::int64_t key = clumps ? clumps->belongs_to(i) : atom->tag[i];
    if (key < 0) continue;  // not (or no longer) part of a clump
    const double* x = atom->x[i];
    const double* v = atom->v[i];
    const double* w = atom->omega[i];
    spheres_.add({x[0], x[1], x[2]}, atom->radius[i], {v[0], v[1], v[2]}, {w[0], w[1], w[2]}, key);
    slot_atom_.push_back(i);
  }
}

void FixMovbedFluid::map_particles(bool remap) {
  auto start = std::chrono::steady_clock::now();
  gather_spheres();
  const fluid::BlockGeometry& g = solver_->geometry();
  coupler::map_solid_fraction(g, spheres_, solid_);
  fluid::Field& alpha_s = solver_->state().alpha_s;  // for the field output
  fluid::for_each(alpha_s, {0, 0, 0}, g.n,
                  [&](int, int, int, std::ptrdiff_t c) { alpha_s[c] = solid_.alpha[c]; });
  coupling_wall_[0] += seconds_since(start);
  start = std::chrono::steady_clock::now();
  coupler::build_covered_faces(g, solid_, spheres_, covered_);
  solver_->set_solids(&covered_.faces);
  coupling_wall_[1] += seconds_since(start);
  ++intervals_;
  warn_fast_particles();
  if (!remap) return;
  // remapping: the virtual fluid of the new faces less that of the old ones (column kMomentum)
  start = std::chrono::steady_clock::now();
  std::vector<double>& before = owner_scratch_;
  before.resize(3 * static_cast<std::size_t>(atom->nlocal));
  for (int i = 0; i < atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) before[3 * i + a] = fluid_force_[i][kMomentum + a];
  virtual_momentum(slot_momentum_);
  sum_onto_owners(slot_momentum_, kMomentum);
  for (int i = 0; i < atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) fluid_force_[i][kMomentum + a] -= before[3 * i + a];
  coupling_wall_[1] += seconds_since(start);
}

// Sums per-slot values (3 per slot) into columns [first, first + 3) of the owners' rows, ghost
// contributions by reverse communication; the ghost rows of those columns end up zero.
void FixMovbedFluid::sum_onto_owners(const std::vector<double>& per_slot, int first) {
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; ++i)
    std::fill(fluid_force_[i] + first, fluid_force_[i] + first + 3, 0.0);
  for (std::size_t k = 0; k < slot_atom_.size(); ++k)
    for (int a = 0; a < 3; ++a) fluid_force_[slot_atom_[k]][first + a] += per_slot[3 * k + a];
  comm_first_ = first;
  comm->reverse_comm_fix(this);
}

// Momentum of the virtual fluid inside each sphere's covered faces, per slot (N s).
void FixMovbedFluid::virtual_momentum(std::vector<double>& per_slot) {
  solver_->solid_momentum(covered_.faces, face_values_);
  per_slot.assign(3 * spheres_.size(), 0.0);
  for (std::size_t q = 0; q < covered_.size(); ++q)
    per_slot[3 * covered_.owner[q] + covered_.faces.axis[q]] += face_values_[q];
}

// The faces' exchanged momentum over `duration` s -> force and torque per atom (owners). The
// force also carries what remapping moved between the fluid and the spheres' virtual fluid at
// the start of the interval (column kMomentum, set by map_particles), so that fluid + particle
// momentum is conserved exactly; then the virtual momentum of the current faces is kept for
// the next remapping.
void FixMovbedFluid::store_forces(double duration, bool remap_term) {
  const auto start = std::chrono::steady_clock::now();
  coupler::sphere_forces(covered_, spheres_, duration, slot_force_, slot_torque_);
  const int nlocal = atom->nlocal;
  std::vector<double>& remap = owner_scratch_;
  remap.assign(3 * static_cast<std::size_t>(nlocal), 0.0);
  if (remap_term)
    for (int i = 0; i < nlocal; ++i)
      for (int a = 0; a < 3; ++a) remap[3 * i + a] = fluid_force_[i][kMomentum + a];
  sum_onto_owners(slot_force_, 0);
  sum_onto_owners(slot_torque_, 3);
  for (int i = 0; i < nlocal; ++i)
    for (int a = 0; a < 3; ++a) fluid_force_[i][a] += remap[3 * i + a] / duration;
  virtual_momentum(slot_momentum_);
  sum_onto_owners(slot_momentum_, kMomentum);
  add_buoyancy_below_grid();
  coupling_wall_[2] += seconds_since(start);
}

// keyword zrange: below the grid's floor the water is taken at rest, so the part of a sphere
// there gets its hydrostatic buoyancy, -rho_w g V_below, at the sphere's centre. V_below is the
// sphere's cap under the floor times its own share of it (coupler::own_fraction_below: where
// spheres of one clump overlap, each point counts once for the clump), so a clump's spheres
// together get rho_w g times the union's volume below the floor.
void FixMovbedFluid::add_buoyancy_below_grid() {
  const double floor = solver_->geometry().grid.lower[2];
  if (!settings_.zrange || floor <= domain->boxlo[2]) return;
  // the seen spheres (owned and ghost) that reach below the floor, by clump
  std::unordered_map<std::int64_t, std::vector<int>> below;
  for (std::size_t k = 0; k < spheres_.size(); ++k)
    if (spheres_.z[k] - spheres_.r[k] < floor)
      below[spheres_.body[k]].push_back(static_cast<int>(k));
  constexpr int kPoints = 8;  // quadrature points per axis for the overlaps
  const fluid::Params& p = settings_.params;
  for (const auto& [key, members] : below)
    for (int k : members) {
      const int i = slot_atom_[k];
      if (i >= atom->nlocal) continue;  // a ghost: its owner adds it
      const double volume = coupler::volume_below(spheres_.z[k], spheres_.r[k], floor) *
                            coupler::own_fraction_below(spheres_, members, k, floor, kPoints);
      for (int a = 0; a < 3; ++a) fluid_force_[i][a] -= p.water.rho * p.gravity[a] * volume;
    }
}

void FixMovbedFluid::post_force(int /*vflag*/) {
  double** f = atom->f;
  double** torque = atom->torque;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & particle_groupbit_)) continue;
    for (int a = 0; a < 3; ++a)
      f[i][a] += fluid_force_[i][a], torque[i][a] += fluid_force_[i][3 + a];
  }
}

namespace {

// What the set-up checks need of the coupled particles (global).
struct ParticleScales {
  double r_max = 0, r_min = INFINITY;                // m
  double stokes = INFINITY, lubrication = INFINITY;  // s, of the smallest particle
};

// Stokes relaxation time with added mass, (rho_p + rho/2) D^2 / (18 mu); and the same mass
// against the lubrication resistance 6 pi mu r^2 / h of a gap of h = dx/16 (the narrowest the
// grid resolves near a contact, measured: docs/theory/coupling.md).
ParticleScales particle_scales(Atom* atom, int groupbit, const fluid::Phase& water, double dx,
                               MPI_Comm world) {
  double local[4] = {0, INFINITY, INFINITY, INFINITY};
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double r = atom->radius[i];
    local[0] = std::max(local[0], r);
    local[1] = std::min(local[1], r);
    if (water.mu <= 0) continue;
    const double rho_p =
        atom->density_flag ? atom->density[i] : atom->rmass[i] / (4.0 / 3.0 * kPi * r * r * r);
    const double m = (rho_p + 0.5 * water.rho) * 4.0 / 3.0 * kPi * r * r * r;
    local[2] = std::min(local[2], (rho_p + 0.5 * water.rho) * 4 * r * r / (18 * water.mu));
    local[3] = std::min(local[3], m * (dx / 16) / (6 * kPi * water.mu * r * r));
  }
  double global[4];
  MPI_Allreduce(&local[0], &global[0], 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&local[1], &global[1], 3, MPI_DOUBLE, MPI_MIN, world);
  return {global[0], global[1], global[2], global[3]};
}

}  // namespace

// At set-up of the first run: the ghost cut-off the mapping needs, the resolution, and the
// stability of the coupling interval.
void FixMovbedFluid::check_coupling() {
  const fluid::Grid& grid = solver_->geometry().grid;
  double h_max = 0;
  for (int a = 0; a < 3; ++a)
    if (solver_->geometry().active[a]) h_max = std::max(h_max, grid.spacing[a]);
  const ParticleScales scales =
      particle_scales(atom, particle_groupbit_, settings_.params.water, h_max, world);
  if (scales.r_max == 0) return;  // no particles yet (inserted later)
  char text[512];
  const double needed = scales.r_max + 2 * h_max;
  const double cut = std::min({comm->cutghost[0], comm->cutghost[1], comm->cutghost[2]});
  const bool ghosts_matter =
      comm->nprocs > 1 || domain->xperiodic || domain->yperiodic || domain->zperiodic;
  if (ghosts_matter && cut < needed) {
    std::snprintf(text, sizeof text,
                  "keyword 'couple': the ghost cut-off %g m is shorter than the coupling needs, "
                  "%g m (largest sphere radius %g m + 2 fluid cells of %g m): set it with "
                  "'communicate single vel yes cutoff %g' (or more)",
                  cut, needed, scales.r_max, h_max, needed);
    fail(text);
  }
  const double interval = every_max_ * update->dt;
  if (interval > scales.stokes) {
    std::snprintf(text, sizeof text,
                  "keyword 'couple': the coupling interval every x timestep = %g s exceeds the "
                  "Stokes relaxation time of the smallest particle, %g s; the explicit coupling "
                  "is unstable beyond about twice that: lower 'every' or the timestep",
                  interval, scales.stokes);
    fail(text);
  }
  if (comm->me != 0) return;
  const double d_over_dx = 2 * scales.r_min / h_max;
  if (d_over_dx < 4) {
    std::snprintf(text, sizeof text,
                  "fix movbed/fluid: the smallest coupled sphere spans D/dx = %.3g cells (D = %g "
                  "m, dx = %g m)%s; the drag error grows below about 8 cells per diameter "
                  "(docs/theory/coupling.md)",
                  d_over_dx, 2 * scales.r_min, h_max,
                  d_over_dx < 1 ? ": fluid cells are larger than the sphere" : "");
    error->warning(FLERR, text);
  }
  if (interval > scales.lubrication) {
    std::snprintf(text, sizeof text,
                  "fix movbed/fluid: the coupling interval %g s is longer than the lubrication "
                  "time of the smallest particle near a contact, %g s: particles touching a wall "
                  "or each other in this viscous fluid may oscillate; lower 'every' if they do",
                  interval, scales.lubrication);
    error->warning(FLERR, text);
  }
  if (interval > 0.1 * scales.stokes) {
    std::snprintf(text, sizeof text,
                  "fix movbed/fluid: the coupling interval %g s is more than a tenth of the "
                  "smallest particle's Stokes relaxation time %g s: the force lags by one "
                  "interval, an error of order interval/time",
                  interval, scales.stokes);
    error->warning(FLERR, text);
  }
}

// Once per run: particles that move more than half a cell per interval.
void FixMovbedFluid::warn_fast_particles() {
  if (warned_fast_) return;
  double local = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & particle_groupbit_)) continue;
    const double* v = atom->v[i];
    local = std::max(local, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
  }
  double speed = 0;
  MPI_Allreduce(&local, &speed, 1, MPI_DOUBLE, MPI_MAX, world);
  const fluid::Grid& grid = solver_->geometry().grid;
  const double h = std::min({grid.spacing[0], grid.spacing[1], grid.spacing[2]});
  const double cells = speed * interval_steps_ * update->dt / h;
  if (cells <= 0.5) return;
  warned_fast_ = true;
  if (comm->me != 0) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "fix movbed/fluid: a coupled particle moves %.3g cells per coupling interval "
                "(%g m/s): the fluid sees it frozen for the interval; lower 'every'",
                cells, speed);
  error->warning(FLERR, text);
}

// For a fluid error that names a cell: if a coupled sphere covers that cell, a sentence that
// names it (the same on every rank), else "".
std::string FixMovbedFluid::covering_particle(const std::string& message) {
  int cell[3] = {0, 0, 0};
  const std::size_t at = message.find("in cell (");
  long tag = -1;
  if (at != std::string::npos && std::sscanf(message.c_str() + at, "in cell (%d, %d, %d)", &cell[0],
                                             &cell[1], &cell[2]) == 3) {
    const fluid::BlockGeometry& g = solver_->geometry();
    int local[3];
    bool mine = true;
    for (int a = 0; a < 3; ++a) {
      local[a] = cell[a] - g.block.lo[a];
      mine = mine && local[a] >= 0 && local[a] < g.n[a];
    }
    if (mine && !solid_.owner.empty()) {
      const int slot =
          solid_.owner[static_cast<std::size_t>(solid_.alpha.index(local[0], local[1], local[2]))];
      if (slot >= 0) tag = atom->tag[slot_atom_[static_cast<std::size_t>(slot)]];
    }
  }
  long any = -1;
  MPI_Allreduce(&tag, &any, 1, MPI_LONG, MPI_MAX, world);
  if (any < 0) return "";
  return "; the cell is covered by coupled particle atom " + std::to_string(any) +
         ": the coupling interval (every x timestep) may be too long for the fluid's resistance "
         "to it (a particle at a contact in a viscous fluid), lower 'every'";
}

fluid::Real3 FixMovbedFluid::fluid_force_total() const {
  double local[3] = {0, 0, 0}, global[3];
  if (coupled())
    for (int i = 0; i < atom->nlocal; ++i)
      if (atom->mask[i] & particle_groupbit_)
        for (int a = 0; a < 3; ++a) local[a] += fluid_force_[i][a];
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, world);
  return {global[0], global[1], global[2]};
}

fluid::Real3 FixMovbedFluid::fluid_momentum() {
  return solver_->momentum(coupled() ? &covered_.faces : nullptr);
}

// ---- per-atom arrays: migration, restart, reverse communication ----

void FixMovbedFluid::grow_arrays(int nmax) {
  memory->grow(fluid_force_, nmax, kColumns, "movbed/fluid:fluid_force");
  for (int i = rows_; i < nmax; ++i) std::fill(fluid_force_[i], fluid_force_[i] + kColumns, 0.0);
  rows_ = std::max(rows_, nmax);
  array_atom = fluid_force_;
}

void FixMovbedFluid::copy_arrays(int i, int j, int /*delflag*/) {
  std::copy(fluid_force_[i], fluid_force_[i] + kColumns, fluid_force_[j]);
}

void FixMovbedFluid::set_arrays(int i) {
  std::fill(fluid_force_[i], fluid_force_[i] + kColumns, 0.0);
}

int FixMovbedFluid::pack_exchange(int i, double* buf) {
  std::copy(fluid_force_[i], fluid_force_[i] + kColumns, buf);
  return kColumns;
}

int FixMovbedFluid::unpack_exchange(int nlocal, double* buf) {
  std::copy(buf, buf + kColumns, fluid_force_[nlocal]);
  return kColumns;
}

int FixMovbedFluid::pack_restart(int i, double* buf) {
  buf[0] = kColumns + 1;  // record length, itself included
  std::copy(fluid_force_[i], fluid_force_[i] + kColumns, buf + 1);
  return kColumns + 1;
}

void FixMovbedFluid::unpack_restart(int nlocal, int nth) {
  const double* record = atom->extra[nlocal];
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(record[m]);
  std::copy(record + m + 1, record + m + 1 + kColumns, fluid_force_[nlocal]);
}

int FixMovbedFluid::size_restart(int /*nlocal*/) {
  return kColumns + 1;
}

int FixMovbedFluid::maxsize_restart() {
  return kColumns + 1;
}

// Global record: the per-atom forces are those of the interval that follows, whose end (the
// DEM step of the next fluid advance) comes third, and the DEM step of the last fluid advance
// fourth (the fluid's own restart file is written there; LIGGGHTS' may come later). Version 2
// (list[0]); version 1, without them, still reads.
void FixMovbedFluid::write_restart(FILE* fp) {
  if (!coupled() || comm->me != 0) return;
  const double list[4] = {2.0, static_cast<double>(update->ntimestep),
                          static_cast<double>(next_advance_step_),
                          static_cast<double>(last_advance_step_)};
  const int size = sizeof list;
  std::fwrite(&size, sizeof(int), 1, fp);
  std::fwrite(list, sizeof(double), 4, fp);
}

void FixMovbedFluid::restart(char* buf) {
  const double* list = reinterpret_cast<const double*>(buf);
  forces_from_restart_ = list[0] > 0.5;
  if (list[0] > 1.5) {
    next_advance_step_ = static_cast<long long>(list[2]);
    last_advance_step_ = static_cast<long long>(list[3]);
    // a new 'every' starts a new schedule
    if (next_advance_step_ - last_advance_step_ > every_max_) next_advance_step_ = -1;
  }
}

// Three columns from comm_first_. NOTE: LIGGGHTS 3.8 expects the number of values per atom
// back (LAMMPS: the total).
int FixMovbedFluid::pack_reverse_comm(int n, int first, double* buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int k = 0; k < 3; ++k) buf[m++] = fluid_force_[i][comm_first_ + k];
  return 3;
}

void FixMovbedFluid::unpack_reverse_comm(int n, int* list, double* buf) {
  int m = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) fluid_force_[list[i]][comm_first_ + k] += buf[m++];
}

double FixMovbedFluid::memory_usage() {
  return coupled() ? kColumns * sizeof(double) * static_cast<double>(atom->nmax) : 0.0;
}

}  // namespace movbed::styles
