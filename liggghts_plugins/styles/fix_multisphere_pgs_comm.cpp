// fix multisphere/pgs: the clump exchanges of every step between ranks, per-atom contact history
// across rebuilds, migration and restart, and the lost-clump check. Stock fix multisphere's own
// per-atom payload (body id, displacement) comes first in every buffer; the history record
// [n, (partner tag, shear[3]) x n] is appended.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_multisphere_pgs.h"
#include "fix_property_atom.h"
#include "liggghts_access.h"
#include "modify.h"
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
constexpr int kPlanTag = 4410, kMotionTag = 4411, kForceTag = 4412;
constexpr int kMotionValues = 9, kForceValues = 6;  // x v omega; f torque

// One swap of the plan: send this side's entries `out` (positions in the swap) to `dest` if
// this side has any atoms in the swap (`send`), and receive the other end's into `in`, at most
// `most` (the atoms on this side of the swap; none: no message, as in stock's exchanges).
void swap_positions(MPI_Comm world, int dest, bool send, int source, int most,
                    const std::vector<int>& out, std::vector<int>& in) {
  in.resize(most);
  MPI_Request request;
  if (most > 0) MPI_Irecv(in.data(), most, MPI_INT, source, kPlanTag, world, &request);
  if (send) MPI_Send(out.data(), static_cast<int>(out.size()), MPI_INT, dest, kPlanTag, world);
  int count = 0;
  if (most > 0) {
    MPI_Status status;
    MPI_Wait(&request, &status);
    MPI_Get_count(&status, MPI_INT, &count);
  }
  in.resize(count);
}

// Sends `out` to `dest` and receives `in_count` values from `source` into `in`; an empty side
// sends or receives nothing (both ends know the counts from the plan).
void swap_values(MPI_Comm world, int tag, int dest, const std::vector<double>& out, int source,
                 std::vector<double>& in, std::size_t in_count) {
  in.resize(in_count);
  MPI_Request request;
  if (in_count > 0)
    MPI_Irecv(in.data(), static_cast<int>(in_count), MPI_DOUBLE, source, tag, world, &request);
  if (!out.empty())
    MPI_Send(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, dest, tag, world);
  if (in_count > 0) MPI_Wait(&request, MPI_STATUS_IGNORE);
}
}  // namespace

void FixMultispherePgs::plan_clump_exchanges() {
  const GhostSwaps sw = ghost_swaps(*comm);
  const int nlocal = atom->nlocal;
  double* corner = fix_corner_ghost_->vector_atom;
  swap_plan_.assign(sw.nswap, SwapPlan{});
  std::vector<int> out, in;
  const auto bad_position = [&]() {
    error->one(FLERR,
               "fix multisphere/pgs: internal error: a clump exchange plan names an atom "
               "outside its ghost swap (use integrator stock)");
  };
  // reverse x/v/omega: swaps last to first, stock's flag and corner marks
  for (int s = sw.nswap - 1; s >= 0; --s) {
    SwapPlan& p = swap_plan_[s];
    out.clear();
    for (int k = 0; k < sw.recvnum[s]; ++k) {
      const int i = sw.firstrecv[s] + k;
      if (body_[i] >= 0 && (multisphere_.map(body_[i]) >= 0 || corner[i] == 1.0)) {
        out.push_back(k);
        p.motion_pack.push_back(i);
      }
    }
    if (sw.sendproc[s] == comm->me)
      in = out;
    else
      swap_positions(world, sw.recvproc[s], sw.recvnum[s] > 0, sw.sendproc[s], sw.sendnum[s], out,
                     in);
    for (const int k : in) {
      if (k < 0 || k >= sw.sendnum[s]) bad_position();
      const int j = sw.sendlist[s][k];
      p.motion_unpack.push_back(j);
      if (j >= nlocal) corner[j] = 1.0;  // as stock's unpack marks it
    }
  }
  // forward f/torque: swaps first to last, atoms whose clump is on another rank
  for (int s = 0; s < sw.nswap; ++s) {
    SwapPlan& p = swap_plan_[s];
    out.clear();
    for (int k = 0; k < sw.sendnum[s]; ++k) {
      const int j = sw.sendlist[s][k];
      if (body_[j] >= 0 && multisphere_.map(body_[j]) < 0) {
        out.push_back(k);
        p.force_pack.push_back(j);
      }
    }
    if (sw.sendproc[s] == comm->me)
      in = out;
    else
      swap_positions(world, sw.sendproc[s], sw.sendnum[s] > 0, sw.recvproc[s], sw.recvnum[s], out,
                     in);
    for (const int k : in) {
      if (k < 0 || k >= sw.recvnum[s]) bad_position();
      p.force_unpack.push_back(sw.firstrecv[s] + k);
    }
  }
  plan_nall_ = atom->nlocal + atom->nghost;
}

// The ghost images placed here give x, v and omega to the atoms they image (stock's
// MS_COMM_REV_X_V_OMEGA, planned entries only).
void FixMultispherePgs::reverse_sphere_motion() {
  if (plan_nall_ != atom->nlocal + atom->nghost)
    error->one(FLERR,
               "fix multisphere/pgs: internal error: atoms changed outside a "
               "reneighbouring step, the clump exchange plan is out of date (use "
               "integrator stock)");
  const GhostSwaps sw = ghost_swaps(*comm);
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  for (int s = sw.nswap - 1; s >= 0; --s) {
    const SwapPlan& p = swap_plan_[s];
    send_buf_.resize(kMotionValues * p.motion_pack.size());
    double* b = send_buf_.data();
    for (const int i : p.motion_pack)
      for (const double* from : {x[i], v[i], omega[i]})
        for (int a = 0; a < 3; ++a) *b++ = from[a];
    const std::vector<double>* in = &send_buf_;
    if (sw.sendproc[s] != comm->me) {
      swap_values(world, kMotionTag, sw.recvproc[s], send_buf_, sw.sendproc[s], recv_buf_,
                  kMotionValues * p.motion_unpack.size());
      in = &recv_buf_;
    }
    const double* r = in->data();
    for (const int j : p.motion_unpack)
      for (double* to : {x[j], v[j], omega[j]})
        for (int a = 0; a < 3; ++a) to[a] = *r++;
  }
}

// Atoms whose clump lives on another rank give f and torque to their ghost images there
// (stock's MS_COMM_FW_F_TORQUE, planned entries only).
void FixMultispherePgs::forward_sphere_forces() {
  if (plan_nall_ != atom->nlocal + atom->nghost)
    error->one(FLERR,
               "fix multisphere/pgs: internal error: atoms changed outside a "
               "reneighbouring step, the clump exchange plan is out of date (use "
               "integrator stock)");
  const GhostSwaps sw = ghost_swaps(*comm);
  double **f = atom->f, **torque = atom->torque;
  for (int s = 0; s < sw.nswap; ++s) {
    const SwapPlan& p = swap_plan_[s];
    send_buf_.resize(kForceValues * p.force_pack.size());
    double* b = send_buf_.data();
    for (const int j : p.force_pack)
      for (const double* from : {f[j], torque[j]})
        for (int a = 0; a < 3; ++a) *b++ = from[a];
    const std::vector<double>* in = &send_buf_;
    if (sw.sendproc[s] != comm->me) {
      swap_values(world, kForceTag, sw.sendproc[s], send_buf_, sw.recvproc[s], recv_buf_,
                  kForceValues * p.force_unpack.size());
      in = &recv_buf_;
    }
    const double* r = in->data();
    for (const int i : p.force_unpack)
      for (double* to : {f[i], torque[i]})
        for (int a = 0; a < 3; ++a) to[a] = *r++;
  }
}

// Before atoms move (and before write_restart, which exchanges too): the pair table's touching
// pairs become per-sphere records, which then travel with their spheres.
void FixMultispherePgs::pre_exchange() {
  store_history();
  FixMultisphere::pre_exchange();
}

void FixMultispherePgs::store_history() {
  if (!table_valid_) return;  // the records are already current (e.g. just read from restart)
  pairs_.store_history(sorted_.view(), history_mode_, history_);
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
  std::vector<int> tags;
  std::vector<double> xcm, speed;
  for (int b = 0; b < multisphere_.n_body(); ++b) {
    double x[3], v[3];
    multisphere_.xcm(x, b);
    multisphere_.vcm(v, b);
    tags.push_back(multisphere_.tag(b));
    xcm.insert(xcm.end(), x, x + 3);
    speed.push_back(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
  }
  FixMultisphere::pre_neighbor();
  if (multisphere_.n_body_all() < before && fix_remove_.empty())
    check_lost_bodies(before, tags, xcm, speed);
  if (!update->setupflag) from_restart_ = false;
  if (integrator_ == Integrator::movbed) plan_clump_exchanges();  // the ghosts are new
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
