// fix multisphere/pgs does four of LIGGGHTS' passes over the atoms itself during a run: the
// clearing of the atoms' forces (Verlet::force_clear), the neighbour skin check
// (Neighbor::decide) and the contacts and neighbour lists of primitive walls (fix wall/gran's
// post_force and pre_force), threaded, and fix gravity's pass (on the atoms in no clump only).
// It takes them at a run's set-up and gives them back at its end, so that between runs
// LIGGGHTS clears, checks and calls the walls and gravity again. A Hertz wall with tangential
// history has its touching contacts computed by movbed's kernel once probe contacts gave the
// wall's own model's bits; a wall whose settings change them keeps its model.
// Oracles: the user's neigh_modify settings and Verlet's own clearing after each run, and
// LIGGGHTS' rule for the steps at which the check may rebuild (the fix cannot be unfixed: stock
// fix multisphere holds the clump data). That the forces and the rebuild steps are those of
// LIGGGHTS is checked per clump against stock (styles.multisphere_pgs.* in tests/regression).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <string>

#include "lammps.h"
#include "liggghts_instance.h"
#include "modify.h"
#include "neighbor.h"
#include "styles/liggghts_access.h"
#include "update.h"

namespace movbed::testing {
namespace {

class PgsPasses : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    li_ = new LiggghtsInstance;
    li_->commands(flying_clumps(
        {"pair_style none", "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0",
         "fix floor all wall/gran model hertz tangential history primitive type 1 zplane -0.5"},
        "fix clumps all multisphere/pgs"));
    li_->commands({"run 50"});
  }
  static void TearDownTestSuite() {
    delete li_;
    li_ = nullptr;
  }
  static LiggghtsInstance* li_;
};

LiggghtsInstance* PgsPasses::li_ = nullptr;

// The last line of the log (rank 0's, shared with every rank) that starts with `prefix`.
std::string last_log_line(const std::string& prefix) {
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  std::string found;
  if (me == 0) {
    std::ifstream log("log.test");
    for (std::string line; std::getline(log, line);)
      if (line.rfind(prefix, 0) == 0) found = line;
  }
  int size = static_cast<int>(found.size());
  MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
  found.resize(size);
  MPI_Bcast(found.data(), size, MPI_CHAR, 0, MPI_COMM_WORLD);
  return found;
}

TEST_F(PgsPasses, TakenDuringTheRunGivenBackAfter) {
  LAMMPS_NS::LAMMPS& lmp = li_->lmp();
  const std::string stages = last_log_line("fix multisphere/pgs: seconds per stage");
  EXPECT_NE(stages.find("skin check"), std::string::npos)
      << "the fix did not check the skin during the run: " << stages;
  EXPECT_EQ(lmp.neighbor->every, 1) << "neigh_modify every not given back";
  EXPECT_EQ(lmp.neighbor->delay, 0);
  EXPECT_EQ(lmp.neighbor->dist_check, 1);
  EXPECT_EQ(styles::external_force_clear(*lmp.update->integrate), 0)
      << "Verlet's force clearing not given back";
  EXPECT_NE(stages.find("walls"), std::string::npos) << stages;
  EXPECT_EQ(last_log_line("fix multisphere/pgs: fix wall/gran floor: contacts and"),
            "fix multisphere/pgs: fix wall/gran floor: contacts and neighbour lists on 1 thread "
            "in this fix's post_force and pre_neighbor");
  EXPECT_EQ(last_log_line("fix multisphere/pgs: fix wall/gran floor: touching"),
            "fix multisphere/pgs: fix wall/gran floor: touching contacts by movbed's Hertz wall "
            "kernel (the wall's own model's results to the bit on probe contacts)");
  EXPECT_EQ(last_log_line("fix multisphere/pgs: fix gravity"),
            "fix multisphere/pgs: fix gravity gravi: on the atoms in no clump only, in this "
            "fix's post_force");
  const int* list = styles::post_force_list(*lmp.modify);
  const int* end = list + lmp.modify->n_post_force;
  for (const char* id : {"gravi", "floor"})
    EXPECT_NE(std::find(list, end, lmp.modify->find_fix(id)), end)
        << "the post_force of fix " << id << " not given back";
}

// A later run with other neigh_modify settings: the fix checks with those (rebuilds only at
// multiples of every since the last build) and gives them back.
TEST_F(PgsPasses, EachRunChecksWithItsOwnSettings) {
  LAMMPS_NS::LAMMPS& lmp = li_->lmp();
  li_->command("neigh_modify delay 0 every 5 check yes");
  const long start = static_cast<long>(lmp.update->ntimestep);
  li_->command("run 60");
  // builds of this run (Neighbor counts per run): the set-up's, and at >= 1 m/s over 6 ms
  // more than half the 5 mm skin at least once
  EXPECT_GE(static_cast<long>(lmp.neighbor->ncalls), 2) << "no rebuild in the run";
  EXPECT_EQ((static_cast<long>(lmp.neighbor->lastcall) - start) % 5, 0)
      << "a rebuild between the steps neigh_modify every allows: " << lmp.neighbor->lastcall;
  EXPECT_EQ(lmp.neighbor->every, 5) << "neigh_modify every not given back";
  EXPECT_EQ(styles::external_force_clear(*lmp.update->integrate), 0);
}

// A wall whose model's settings change the forces (limitForce clamps the negative normal force
// of a fast separation): the probes find other bits than movbed's kernel, and the wall's own
// model computes its contacts.
TEST(PgsWallKernel, NotTakenWhereTheModelDiffers) {
  LiggghtsInstance li;
  li.commands(flying_clumps({"pair_style none",
                             "fix floor all wall/gran model hertz tangential history primitive "
                             "type 1 zplane -0.5 limitForce on"},
                            "fix clumps all multisphere/pgs"));
  li.commands({"run 20"});
  EXPECT_EQ(last_log_line("fix multisphere/pgs: fix wall/gran floor: contacts by"),
            "fix multisphere/pgs: fix wall/gran floor: contacts by the wall's own model (not "
            "Hertz with tangential history at its default settings, or a probe contact gave "
            "other bits than movbed's kernel)");
  EXPECT_EQ(last_log_line("fix multisphere/pgs: fix wall/gran floor: touching"), "");
}

}  // namespace
}  // namespace movbed::testing
