// fix multisphere/pgs: the clump exchanges of every step between ranks, per-atom contact history
// across rebuilds, migration and restart, and the lost-clump check. Stock fix multisphere's own
// per-atom payload (body id, displacement) comes first in every buffer; the history record
// [n, (partner tag, shear[3]) x n] is appended.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix_multisphere_pgs.h"
#include "fix_property_atom.h"
#include "force.h"
#include "liggghts_access.h"
#include "modify.h"
#include "movbed/coupler/paired_comm.h"
#include "multisphere.h"
#include "update.h"

namespace movbed::styles {

// ---- The clump exchanges of every step ----
// Stock fix multisphere moves sphere values between ranks at every step through Comm's ghost
// swaps (fix_multisphere_comm.cpp), packing every ghost:
//  - after the placement, a reverse exchange of [flag, x, v, omega]: a ghost image placed here,
//    because its clump is local (or relaying a value from a corner neighbour: a corner mark),
//    gives its values to the atom it images (flag 1); the receiver marks each ghost it sets;
//  - before the clump sums, a forward exchange of [flag, f, torque]: an atom whose clump lives
//    on another rank (flag 1) gives its force and torque to its ghost images.
// Few ghosts carry a flag (bench bed at 2 ranks: 110 of 3141), and the flags change only when
// the ghosts do. So on each reneighbouring step the flags are evaluated once, swap by swap in
// stock's order and with its corner marks, each rank tells the other end of every swap which
// of its entries follow, and each step then sends only those values: the same values into the
// same atoms in the same order as stock's exchanges (test: integrator stock agrees to the bit
// at 2 and 4 ranks).
namespace {
constexpr int kPlanTag = 4410, kMotionTag = 4420, kForceTag = 4430;  // + 0 or 1 per swap of a pair

// One direction of exchange over Comm's swaps. Forward (owners -> ghost images): swaps first to
// last, this side packs sendlist[s] and sends to sendproc[s], and receives from recvproc[s]
// into the ghosts from firstrecv[s] on. Reverse (ghost images -> owners): swaps last to first
// with the roles swapped. A swap with this rank at both ends is a periodic self swap.
struct Direction {
  const GhostSwaps& sw;
  bool reverse;
  int me;
  int swap(int n) const { return reverse ? sw.nswap - 1 - n : n; }  // the n-th swap in order
  int pack_count(int s) const { return reverse ? sw.recvnum[s] : sw.sendnum[s]; }
  int unpack_count(int s) const { return reverse ? sw.sendnum[s] : sw.recvnum[s]; }
  int pack_atom(int s, int k) const { return reverse ? sw.firstrecv[s] + k : sw.sendlist[s][k]; }
  int unpack_atom(int s, int k) const { return reverse ? sw.sendlist[s][k] : sw.firstrecv[s] + k; }
  int dest(int s) const { return reverse ? sw.recvproc[s] : sw.sendproc[s]; }
  int source(int s) const { return reverse ? sw.sendproc[s] : sw.recvproc[s]; }
  bool self(int s) const { return sw.sendproc[s] == me; }
};

// Plans one direction: in every swap, in order, the packed atoms are those for which
// keep(atom) holds; the other end learns their positions in the swap and lists the atoms they
// go to (received(atom) is called for each, in order, before the next swap's keep). Messages
// only where stock's exchange has one (a side with atoms in the swap), so both ends agree.
// False if a received position lies outside its swap.
template <class Keep, class Received>
bool plan_direction(MPI_Comm world, const Direction& d, std::vector<std::vector<int>>& pack,
                    std::vector<std::vector<int>>& unpack, Keep keep, Received received) {
  std::vector<int> out, in;
  for (int n = 0; n < d.sw.nswap; ++n) {
    const int s = d.swap(n);
    out.clear();
    pack[s].clear();
    for (int k = 0; k < d.pack_count(s); ++k)
      if (keep(d.pack_atom(s, k))) {
        out.push_back(k);
        pack[s].push_back(d.pack_atom(s, k));
      }
    const int most = d.unpack_count(s);
    if (d.self(s)) {
      in = out;
    } else {
      in.resize(most);
      MPI_Request request;
      if (most > 0) MPI_Irecv(in.data(), most, MPI_INT, d.source(s), kPlanTag, world, &request);
      if (d.pack_count(s) > 0)
        MPI_Send(out.data(), static_cast<int>(out.size()), MPI_INT, d.dest(s), kPlanTag, world);
      int count = 0;
      if (most > 0) {
        MPI_Status status;
        MPI_Wait(&request, &status);
        MPI_Get_count(&status, MPI_INT, &count);
      }
      in.resize(count);
    }
    unpack[s].clear();
    for (const int k : in) {
      if (k < 0 || k >= most) return false;
      unpack[s].push_back(d.unpack_atom(s, k));
      received(unpack[s].back());
    }
  }
  return true;
}

// Sends the planned entries of one direction: per entry the 3-vectors of `arrays` (per atom),
// copied from the packed atoms into the unpacked ones, in LIGGGHTS' swap order. The two swaps
// of a dimension are in flight together (as movbed::coupler::PairedComm does for LIGGGHTS' own
// ghost update): Comm::borders draws both from the atoms present before them, so neither packs
// what the other unpacks, and the unpacks keep the swap order.
void send_planned(MPI_Comm world, const Direction& d, int tag,
                  const std::vector<std::vector<int>>& pack,
                  const std::vector<std::vector<int>>& unpack,
                  std::initializer_list<double**> arrays, std::vector<double> (&out)[2],
                  std::vector<double> (&in)[2]) {
  const std::size_t width = 3 * arrays.size();
  for (int n = 0; n < d.sw.nswap; n += 2) {
    const int count = std::min(2, d.sw.nswap - n);
    MPI_Request requests[4];
    int pending = 0;
    for (int k = 0; k < count; ++k) {
      const int s = d.swap(n + k);
      in[k].resize(d.self(s) ? 0 : width * unpack[s].size());
      if (!in[k].empty())
        MPI_Irecv(in[k].data(), static_cast<int>(in[k].size()), MPI_DOUBLE, d.source(s), tag + k,
                  world, &requests[pending++]);
    }
    for (int k = 0; k < count; ++k) {
      const int s = d.swap(n + k);
      out[k].resize(width * pack[s].size());
      double* b = out[k].data();
      for (const int i : pack[s])
        for (double** a : arrays)
          for (int c = 0; c < 3; ++c) *b++ = a[i][c];
      if (!d.self(s) && !out[k].empty())
        MPI_Isend(out[k].data(), static_cast<int>(out[k].size()), MPI_DOUBLE, d.dest(s), tag + k,
                  world, &requests[pending++]);
    }
    MPI_Waitall(pending, requests, MPI_STATUSES_IGNORE);
    for (int k = 0; k < count; ++k) {
      const int s = d.swap(n + k);
      const double* r = d.self(s) ? out[k].data() : in[k].data();
      for (const int j : unpack[s])
        for (double** a : arrays)
          for (int c = 0; c < 3; ++c) a[j][c] = *r++;
    }
  }
}
}  // namespace

void FixMultispherePgs::plan_clump_exchanges() {
  const GhostSwaps sw = ghost_swaps(*comm);
  const int nlocal = atom->nlocal;
  double* corner = fix_corner_ghost_->vector_atom;
  for (std::vector<std::vector<int>>* lists :
       {&motion_pack_, &motion_unpack_, &force_pack_, &force_unpack_})
    lists->assign(sw.nswap, {});
  // a position outside its swap: stop at once (this rank's later messages would not match)
  const auto check = [&](bool ok) {
    if (!ok)
      error->one(FLERR,
                 "fix multisphere/pgs: internal error: a clump exchange plan names an atom "
                 "outside its ghost swap (use integrator stock)");
  };
  // reverse x/v/omega: ghost images placed here (their clump is local) or relaying a value
  // (corner mark); a ghost that receives one is marked, as stock's unpack marks it
  check(plan_direction(
      world, {sw, true, comm->me}, motion_pack_, motion_unpack_,
      [&](int i) { return body_[i] >= 0 && (multisphere_.map(body_[i]) >= 0 || corner[i] == 1.0); },
      [&](int j) {
        if (j >= nlocal) corner[j] = 1.0;
      }));
  // forward f/torque: atoms whose clump lives on another rank
  check(plan_direction(
      world, {sw, false, comm->me}, force_pack_, force_unpack_,
      [&](int j) { return body_[j] >= 0 && multisphere_.map(body_[j]) < 0; }, [](int) {}));
  plan_nall_ = atom->nlocal + atom->nghost;
}

void FixMultispherePgs::check_plan() {
  if (plan_nall_ != atom->nlocal + atom->nghost)
    error->one(FLERR,
               "fix multisphere/pgs: internal error: atoms changed outside a reneighbouring "
               "step, the clump exchange plan is out of date (use integrator stock)");
}

// The ghost images placed here give x, v and omega to the atoms they image (stock's
// MS_COMM_REV_X_V_OMEGA, planned entries only).
void FixMultispherePgs::reverse_sphere_motion() {
  check_plan();
  const GhostSwaps sw = ghost_swaps(*comm);
  send_planned(world, {sw, true, comm->me}, kMotionTag, motion_pack_, motion_unpack_,
               {atom->x, atom->v, atom->omega}, send_buf_, recv_buf_);
}

// Atoms whose clump lives on another rank give f and torque to their ghost images there
// (stock's MS_COMM_FW_F_TORQUE, planned entries only).
void FixMultispherePgs::forward_sphere_forces() {
  check_plan();
  const GhostSwaps sw = ghost_swaps(*comm);
  send_planned(world, {sw, false, comm->me}, kForceTag, force_pack_, force_unpack_,
               {atom->f, atom->torque}, send_buf_, recv_buf_);
}

// ---- LIGGGHTS' ghost update of every step (keyword ghost_update) ----
// Comm::forward_comm sends x, v and omega of every ghost at every step. The ghost cutoff must
// hold whole clumps (each rank places and sums all spheres of its own clumps), so most ghosts
// lie beyond the reach of any contact with this rank's spheres. Between two rebuilds this fix
// reads only the ghosts of its candidate pairs (the pair table) and the ghost images of its own
// clumps (the placement and the clump sums); with movbed's PairedComm the update is restricted
// to those (PairedComm::restrict_forward, planned at every rebuild as the clump exchanges are,
// by plan_direction over the swaps from the last: a ghost that a later swap sends on, a corner
// ghost, is needed too; the others keep what the rebuild's borders() gave them). The same
// values reach every ghost that is read, so nothing changes (styles.multisphere_pgs.bed and
// .bed_periodic compare with LIGGGHTS' own Comm to the bit). Only where nothing else reads ghosts
// between rebuilds: integrator movbed, pair_style none, a run (not a minimization), and every other
// fix and compute of a style known to read owned atoms only (walls, meshes and their neighbour
// lists loop over the owned atoms; insertion checks overlaps with ghosts, the fluid coupling maps
// them: every ghost then).
namespace {
bool known_owned_only(const char* style, std::initializer_list<const char*> styles) {
  for (const char* known : styles)
    if (std::strcmp(style, known) == 0) return true;
  return false;
}
}  // namespace

std::string FixMultispherePgs::ghost_update_blocker() const {
  if (!ghost_update_needed_) return "keyword ghost_update all";
  if (integrator_ == Integrator::stock) return "integrator stock";
  if (dynamic_cast<coupler::PairedComm*>(comm) == nullptr)
    return "LIGGGHTS' own Comm (movbed -comm liggghts, or after a clear command)";
  if (update->whichflag != 1) return "a minimization";
  if (force->pair != nullptr && std::strcmp(force->pair_style, "none") != 0)
    return std::string("pair_style ") + force->pair_style + " reads ghost atoms";
  for (int k = 0; k < modify->nfix; ++k) {
    const LAMMPS_NS::Fix& fix = *modify->fix[k];
    if (&fix == this ||
        known_owned_only(fix.style,
                         {"gravity", "wall/gran", "mesh/surface", "mesh/surface/stress",
                          "neighlist/mesh", "contacthistory/mesh", "move/mesh", "property/atom",
                          "property/global", "ave/time", "print", "check/timestep/pgs",
                          "particletemplate/multisphere", "particledistribution/discrete"}))
      continue;
    return std::string("fix ") + fix.id + " (" + fix.style + ") may read ghost atoms";
  }
  for (int k = 0; k < modify->ncompute; ++k) {
    const LAMMPS_NS::Compute& compute = *modify->compute[k];
    if (known_owned_only(compute.style,
                         {"temp", "pressure", "pe", "ke", "ke/multisphere", "erotate/sphere",
                          "erotate/multisphere", "reduce", "property/atom", "com", "clump/local"}))
      continue;
    return std::string("compute ") + compute.id + " (" + compute.style + ") may read ghost atoms";
  }
  return "";
}

// At a run's set-up (take: before the set-up's own rebuild, which then plans it) and end:
// whether the run restricts the ghost update; a line in the log when that changes (only where there
// are ghosts to update: several ranks or a periodic axis).
void FixMultispherePgs::take_ghost_update(bool take) {
  if (restricts_ghosts_ != nullptr) restricts_ghosts_->unrestrict_forward();
  restricts_ghosts_ = nullptr;
  if (!take) return;
  const std::string blocker = ghost_update_blocker();
  if (blocker.empty()) restricts_ghosts_ = dynamic_cast<coupler::PairedComm*>(comm);
  const bool ghosts =
      comm->nprocs > 1 || domain->xperiodic || domain->yperiodic || domain->zperiodic;
  std::string line = "fix multisphere/pgs: ghost update of every step: ";
  if (blocker.empty())
    line +=
        "only the ghosts of contact candidates and the ghost images of this rank's clumps "
        "(keyword ghost_update)\n";
  else if (!ghost_update_needed_)
    line += "every ghost, as LIGGGHTS does (keyword ghost_update all)\n";
  else
    line += "every ghost, as LIGGGHTS does (" + blocker + "; keyword ghost_update)\n";
  if (ghosts && line != ghost_update_reported_ && comm->me == 0) {
    if (screen) std::fputs(line.c_str(), screen);
    if (logfile) std::fputs(line.c_str(), logfile);
  }
  ghost_update_reported_ = line;
}

// After each rebuild of the pair table: the ghosts read until the next one. Returns the ghosts
// the update keeps current.
int FixMultispherePgs::plan_ghost_update() {
  if (restricts_ghosts_ == nullptr) return atom->nghost;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  std::vector<unsigned char>& wanted = ghost_wanted_;
  wanted.assign(nall, 0);
  // only ghosts are asked (the swaps' received atoms); none at all on one rank without a
  // periodic axis
  if (nall > nlocal) {
    const clump::SphereData sorted = sorted_.view();
    const int nends = static_cast<int>(candidates_.size());
    unsigned char* mark = wanted.data();
#pragma omp parallel num_threads(threads_)
    {
#pragma omp for schedule(static) nowait
      for (int k = 0; k < nends; ++k) {
        const std::size_t i = sorted.atom_index(candidates_[k]);
        if (i >= static_cast<std::size_t>(nlocal)) {
#pragma omp atomic write
          mark[i] = 1;
        }
      }
#pragma omp for schedule(static)
      for (int i = nlocal; i < nall; ++i)
        if (body_[i] >= 0 && multisphere_.map(body_[i]) >= 0) {
#pragma omp atomic write
          mark[i] = 1;
        }
    }
  }
  // reverse: the ghosts wanted tell their senders, which mark what they relay as wanted
  const GhostSwaps sw = ghost_swaps(*comm);
  std::vector<std::vector<int>> ghosts(sw.nswap), senders(sw.nswap);
  if (!plan_direction(
          world, {sw, true, comm->me}, ghosts, senders, [&](int i) { return wanted[i] != 0; },
          [&](int j) { wanted[j] = 1; }))
    error->one(FLERR,
               "fix multisphere/pgs: internal error: the ghost update's plan names an atom "
               "outside its ghost swap (use ghost_update all)");
  const int planned = restricts_ghosts_->restrict_forward(std::move(senders), std::move(ghosts));
  return planned >= 0 ? planned : atom->nghost;  // (a wedge: every ghost)
}

// The counts for the line at the end of the run, per rebuild: the ghosts, those within reach of
// a pair and those kept current.
void FixMultispherePgs::count_ghosts(int reachable, int kept) {
  ghost_counts_[0] += atom->nghost;
  ghost_counts_[1] += reachable;
  ghost_counts_[2] += kept;
  ghost_counts_[3] += 1;
}

// One line per run where there are ghosts: how many per rank, how many of them the search and
// the gather held (within reach of a pair), and how many the ghost update kept current.
void FixMultispherePgs::print_ghost_update() {
  double all[4];
  MPI_Allreduce(ghost_counts_, all, 4, MPI_DOUBLE, MPI_SUM, world);
  for (double& c : ghost_counts_) c = 0;
  if (comm->me != 0 || all[0] == 0) return;  // no ghosts (one rank, no periodic axis)
  char line[320];
  std::snprintf(line, sizeof line,
                "fix multisphere/pgs: ghosts per rank (mean over the rebuilds and ranks): %.0f, "
                "of them %.0f within reach of a contact (searched and gathered) and %.0f kept "
                "current between rebuilds (keyword ghost_update)\n",
                all[0] / all[3], all[1] / all[3], all[2] / all[3]);
  if (screen) std::fputs(line, screen);
  if (logfile) std::fputs(line, logfile);
}

// Before atoms move (and before write_restart, which exchanges too): the pair table's touching
// pairs become per-sphere records, which then travel with their spheres.
void FixMultispherePgs::pre_exchange() {
  store_history();
  FixMultisphere::pre_exchange();
  if (sort_every_ > 0 && (update->setupflag || update->ntimestep >= next_sort_)) sort_clumps();
}

// Keyword sort: the local clumps in one spatial order (clump::order_clumps: close together,
// and mostly of equal sphere count one after the other) and the owned atoms in the order of
// their clumps (those without a local clump last), each group in its present order. The clump
// table, the atom arrays and the sorted spheres of the pair loop then follow one spatial order:
// the stages read them nearly in sequence, and threads that split them in equal ranges work in
// the same part of space in every stage (docs/theory/clump_contacts.md, "Clump order"). Done
// on a reneighbouring step before the exchange (LIGGGHTS sorts its own atoms just after it;
// the ghosts are built again after it); the atom map is renewed for the fixes that follow. Nothing
// physical changes: each clump's sums add its spheres in the same order, and the pair table
// follows the positions (sort_pairs), so the atom order matters only where two spheres share a
// Morton code (with history liggghts and its full search, also in the search's order: at
// round-off).
void FixMultispherePgs::sort_clumps() {
  StageTimer stage(stage_seconds_[kSort]);
  next_sort_ = update->ntimestep + sort_every_;
  const int nbody = multisphere_.n_body(), nlocal = atom->nlocal;
  if (nbody == 0) return;
  std::vector<int>& local_body = place_scratch_;
  local_body.resize(nlocal);
  for (int i = 0; i < nlocal; ++i) local_body[i] = body_[i] >= 0 ? multisphere_.map(body_[i]) : -1;
  std::vector<int>& count = pair_scratch_;
  count.resize(nbody);
  for (int b = 0; b < nbody; ++b) count[b] = multisphere_.nrigid(b);
  // the centres as one block (stock_bodies checks the layout); the sorted spheres' Morton
  // curve takes the same axes until the next sort
  clump::order_clumps(stock_bodies().x, count.data(), nbody, local_body.data(), nlocal,
                      clump_morton_, clump_order_);
  grid_.set_axis_shifts(&clump_order_.shift);
  // the clump table, with one element added as scratch (copy_body keeps the tag map right)
  LAMMPS_NS::CustomValueTracker& p = multisphere_.prop();
  p.addUninitializedElement();
  clump::apply_order(clump_order_.bodies, nbody,
                     [&](int from, int to) { multisphere_.copy_body(from, to); });
  p.deleteElement(nbody);
  // the owned atoms (AtomVec::copy also copies every fix's per-atom values), the scratch
  // after the ghosts
  const int spare = nlocal + atom->nghost;
  if (spare >= atom->nmax) atom->avec->grow(0);
  clump::apply_order(clump_order_.atoms, spare,
                     [&](int from, int to) { atom->avec->copy(from, to, 0); });
  if (atom->map_style) atom->map_set();
  table_valid_ = false;  // the atom indices changed
}

void FixMultispherePgs::store_history() {
  if (!table_valid_) return;  // the records are already current (e.g. just read from restart)
  StageTimer stage(stage_seconds_[kRebuild]);
  pairs_.store_history(sorted_.view(), history_mode_, history_, threads_);
  table_valid_ = false;  // atom indices change in the exchange that follows
  int most = 0;
  for (int i = 0; i < atom->nlocal; ++i) most = std::max(most, history_.count(i));
  // Stock payload (< 16 values) plus ours, per atom.
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, 16 + 1 + 4 * most);
}

void FixMultispherePgs::post_create() {
  FixMultisphere::post_create();
  import_stock_history();
}

// A restart file of stock fix multisphere + pair gran holds the pair contact history in the
// per-atom records of fix `contacthistory`: [length, n, (partner tag, shear[3], ...) x n] (n and
// the tags stored as integer bits, LIGGGHTS' ubuf), the shear in the orientation (this atom,
// partner). Take it over (lower tag first), so that a
// stock run continues with multisphere/pgs without losing its tangential history.
void FixMultispherePgs::import_stock_history() {
  const int index = restart_peratom_index(*modify, "contacthistory");
  if (index < 0 || atom->extra == nullptr) return;
  long imported = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    const double* rec = atom->extra[i];
    int m = 0;
    for (int k = 0; k < index; ++k) m += static_cast<int>(rec[m]);
    const int length = static_cast<int>(rec[m]);
    const int n = static_cast<int>(ubuf(rec[m + 1]).i);  // counts, tags: ubuf bits
    if (n <= 0) continue;
    const int per_partner = (length - 2) / n;  // partner tag + dnum history values
    if (per_partner < 4) continue;             // no shear in this contact model
    history_.clear(i);
    for (int k = 0; k < n; ++k) {
      const double* r = &rec[m + 2 + k * per_partner];
      const int partner = static_cast<int>(ubuf(r[0]).i);
      const double sign = atom->tag[i] < partner ? 1.0 : -1.0;
      const double shear[3] = {sign * r[1], sign * r[2], sign * r[3]};
      history_.add(i, partner, shear);
      ++imported;
    }
  }
  long total = 0;
  MPI_Allreduce(&imported, &total, 1, MPI_LONG, MPI_SUM, world);
  if (comm->me == 0 && total > 0) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "fix multisphere/pgs: continuing %ld contact-history records of stock pair "
                  "gran from the restart file",
                  total);
    error->message(FLERR, msg);
  }
}

void FixMultispherePgs::write_restart(FILE* fp) {
  store_history();
  FixMultisphere::write_restart(fp);
}

void FixMultispherePgs::restart(char* buf) {
  FixMultisphere::restart(buf);
  from_restart_ = true;  // clumps that lose spheres at the next set-up: a damaged file
}

void FixMultispherePgs::grow_arrays(int nmax) {
  FixMultisphere::grow_arrays(nmax);
  history_.resize(nmax);
}

void FixMultispherePgs::copy_arrays(int i, int j, int delflag) {
  FixMultisphere::copy_arrays(i, j, delflag);
  history_.copy(i, j);
}

void FixMultispherePgs::set_arrays(int i) {
  FixMultisphere::set_arrays(i);
  history_.clear(i);
}

int FixMultispherePgs::pack_exchange(int i, double* buf) {
  const int m = FixMultisphere::pack_exchange(i, buf);
  return m + history_.pack(i, buf + m);
}

int FixMultispherePgs::unpack_exchange(int nlocal, double* buf) {
  const int m = FixMultisphere::unpack_exchange(nlocal, buf);
  return m + history_.unpack(nlocal, buf + m);
}

// Restart record: [length, stock values ..., history]; the length covers both.
int FixMultispherePgs::pack_restart(int i, double* buf) {
  const int m = FixMultisphere::pack_restart(i, buf);
  if (static_cast<int>(buf[0]) != m)
    error->one(FLERR, "fix multisphere/pgs: unexpected layout of the stock restart record");
  const int n = m + history_.pack(i, buf + m);
  buf[0] = n;
  return n;
}

void FixMultispherePgs::unpack_restart(int nlocal, int nth) {
  FixMultisphere::unpack_restart(nlocal, nth);
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  const int length = static_cast<int>(extra[nlocal][m]);
  const int stock = FixMultisphere::size_restart(nlocal);
  history_.clear(nlocal);
  if (length > stock) history_.unpack(nlocal, &extra[nlocal][m + stock]);  // none from stock
  table_valid_ = false;
}

int FixMultispherePgs::size_restart(int nlocal) {
  return FixMultisphere::size_restart(nlocal) + history_.packed_size(nlocal);
}

int FixMultispherePgs::maxsize_restart() {
  int most = 0;
  for (int i = 0; i < atom->nlocal; ++i) most = std::max(most, history_.count(i));
  int most_all = 0;
  MPI_Allreduce(&most, &most_all, 1, MPI_INT, MPI_MAX, world);
  return FixMultisphere::maxsize_restart() + 1 + 4 * most_all;
}

// Stock fix multisphere deletes, without a word, a clump that lost track of a sphere (a sphere
// left the domain or a subdomain's ghost range). movbed stops with the clump's id and last
// position (lost error), or deletes it and counts it (lost delete; f_ID[1]).
void FixMultispherePgs::pre_neighbor() {
  const int before = multisphere_.n_body_all();
  const int nbody = multisphere_.n_body();
  before_tags_.resize(nbody);
  before_xcm_.resize(3 * static_cast<std::size_t>(nbody));
  before_speed_.resize(nbody);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int b = 0; b < nbody; ++b) {
    double v[3];
    multisphere_.xcm(&before_xcm_[3 * static_cast<std::size_t>(b)], b);
    multisphere_.vcm(v, b);
    before_tags_[b] = multisphere_.tag(b);
    before_speed_[b] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  FixMultisphere::pre_neighbor();
  if (multisphere_.n_body_all() < before && fix_remove_.empty())
    check_lost_bodies(before, before_tags_, before_xcm_, before_speed_);
  if (!update->setupflag) from_restart_ = false;
  if (integrator_ == Integrator::movbed) plan_clump_exchanges();  // the ghosts are new
  build_wall_lists();  // the walls and gravity taken for the run (fix_multisphere_pgs_walls.cpp)
  index_free_atoms();
}

// Clumps lost within the last kLostWindow steps, this loss included (lost delete: more than
// lost_limit of the clumps in that window is a blow-up).
constexpr long kLostWindow = 100;
int FixMultispherePgs::lost_in_window(int lost) {
  const long step = static_cast<long>(update->ntimestep);
  recent_losses_.emplace_back(step, lost);
  std::vector<std::pair<long, int>> kept;
  int total = 0;
  for (const auto& loss : recent_losses_)
    if (loss.first > step - kLostWindow) {
      kept.push_back(loss);
      total += loss.second;
    }
  recent_losses_.swap(kept);
  return total;
}

void FixMultispherePgs::check_lost_bodies(int nbody_all_before, const std::vector<int>& tags,
                                          const std::vector<double>& xcm,
                                          const std::vector<double>& speed) {
  const int lost = nbody_all_before - multisphere_.n_body_all();
  const long step = static_cast<long>(update->ntimestep);
  if (from_restart_ && update->setupflag) {
    const std::string msg =
        "fix multisphere/pgs: " + std::to_string(lost) +
        " clump(s) have lost spheres right after read_restart (set-up of step " +
        std::to_string(step) +
        "): the restart file is damaged, probably cut short (a crash or a full disk while it "
        "was written; or the box no longer holds them); continue from an earlier restart file";
    error->all(FLERR, msg.c_str());
  }
  if (lost_policy_ == LostPolicy::remove) {
    const int recent = lost_in_window(lost);
    const int present = nbody_all_before + recent - lost;  // clumps at the window's start
    if (recent > 1 && recent > lost_limit_ * present) {    // one clump alone never stops it
      char msg[512];
      std::snprintf(msg, sizeof msg,
                    "fix multisphere/pgs: %d of %d clumps lost within %ld steps (step %ld), more "
                    "than lost_limit %g of them: so many at once is usually a blow-up (the time "
                    "step is %.0f %% of the Rayleigh time, f_ID[6]); raise lost_limit (at most "
                    "1) if clumps are meant to leave in such numbers",
                    recent, present, kLostWindow, step, lost_limit_, 100.0 * compute_vector(5));
      error->all(FLERR, msg);
    }
    bodies_removed_ += lost;
    if (comm->me == 0) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "fix multisphere/pgs: %d clump(s) lost a sphere or left the domain at step "
                    "%ld and were deleted (%g so far)",
                    lost, step, bodies_removed_);
      error->warning(FLERR, msg);
    }
    return;
  }
  // Error path only: gather the surviving ids to name the lost clump.
  std::vector<int> mine;
  for (int b = 0; b < multisphere_.n_body(); ++b) mine.push_back(multisphere_.tag(b));
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), offsets(comm->nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int r = 1; r < comm->nprocs; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<int> all(offsets.back() + counts.back());
  MPI_Allgatherv(mine.data(), count, MPI_INT, all.data(), counts.data(), offsets.data(), MPI_INT,
                 world);
  const std::set<int> alive(all.begin(), all.end());
  for (std::size_t k = 0; k < tags.size(); ++k) {
    if (alive.count(tags[k])) continue;
    char msg[768];
    const double per_step = speed[k] * update->dt;
    if (r_min_ > 0 && per_step > 0.5 * r_min_) {  // no physical clump moves like that
      std::snprintf(msg, sizeof msg,
                    "fix multisphere/pgs: the run blew up: clump %d flew out of the domain at "
                    "step %ld (last centre of mass %g %g %g, speed %g m/s: %g m per step, more "
                    "than half the smallest sphere radius %g m); the time step %g s is %.0f %% "
                    "of the Rayleigh time (f_ID[6]): lower it (fix check/timestep/pgs) or check "
                    "the materials and initial overlaps",
                    tags[k], step, xcm[3 * k], xcm[3 * k + 1], xcm[3 * k + 2], speed[k], per_step,
                    r_min_, update->dt, 100.0 * compute_vector(5));
    } else {
      std::snprintf(msg, sizeof msg,
                    "fix multisphere/pgs: clump %d lost a sphere or left the domain at step %ld "
                    "(last centre of mass %g %g %g, speed %g m/s); stock fix multisphere would "
                    "delete it silently. Enlarge the domain or use 'lost delete' to delete and "
                    "count such clumps",
                    tags[k], step, xcm[3 * k], xcm[3 * k + 1], xcm[3 * k + 2], speed[k]);
    }
    error->one(FLERR, msg);
  }
  MPI_Barrier(world);
  error->all(FLERR, ("fix multisphere/pgs: " + std::to_string(lost) + " clump(s) lost at step " +
                     std::to_string(step))
                        .c_str());
}

}  // namespace movbed::styles
