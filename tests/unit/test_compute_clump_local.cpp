// compute clump/local (liggghts_plugins/styles/compute_clump_local.cpp) on stock fix multisphere.
// Oracle: free flight under gravity. Clumps inserted with one common velocity never touch, so
// each body obeys x(t) = x0 + v0 t + g t^2/2, v(t) = v0 + g t (velocity Verlet is exact for a
// constant force up to round-off) and keeps its angular momentum (no torque). The rows are
// gathered from all ranks, so np1 and np2 check the same bodies.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <map>
#include <vector>

#include "compute.h"
#include "fix_multisphere.h"
#include "lammps.h"
#include "liggghts_instance.h"
#include "modify.h"
#include "styles/compute_clump_local.h"

namespace movbed::testing {
namespace {

constexpr double kDt = 1e-4;
constexpr double kG = 9.81;
constexpr int kClumps = 12;

// The rows of every rank, keyed by clump id.
std::map<int, std::vector<double>> gather_rows(LAMMPS_NS::Compute& compute) {
  compute.compute_local();
  const int ncols = compute.size_local_cols;
  std::vector<double> mine;
  for (int i = 0; i < compute.size_local_rows; ++i)
    mine.insert(mine.end(), compute.array_local[i], compute.array_local[i] + ncols);
  int nranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(nranks), offsets(nranks, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < nranks; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(offsets.back() + counts.back());
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  std::map<int, std::vector<double>> rows;
  for (std::size_t k = 0; k < all.size(); k += ncols)
    rows[static_cast<int>(all[k])] = std::vector<double>(all.begin() + k, all.begin() + k + ncols);
  return rows;
}

// One instance for the suite: LIGGGHTS 3.8 keeps its granular model registry in globals and
// crashes when a third instance in one process sets up `pair_style gran`.
class ClumpLocal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    li_ = new LiggghtsInstance;
    li_->commands(
        flying_clumps({"pair_style gran model hertz tangential history", "pair_coeff * *"},
                      "fix integr all multisphere"));
    li_->commands({
        "compute cl all clump/local id type nspheres mass xcm vcm omega angmom quat",
        "run 1",
    });
  }
  static void TearDownTestSuite() {
    delete li_;
    li_ = nullptr;
  }
  static LiggghtsInstance* li_;
};

LiggghtsInstance* ClumpLocal::li_ = nullptr;

TEST_F(ClumpLocal, ColumnsFollowKeywords) {
  auto& compute = dynamic_cast<styles::ComputeClumpLocal&>(li_->compute("cl"));
  const std::vector<std::string> names = compute.column_names();
  ASSERT_EQ(names.size(), 20u);
  EXPECT_EQ(names[0], "id");
  EXPECT_EQ(names[4], "xcm[1]");
  EXPECT_EQ(names[19], "quat[4]");
  EXPECT_EQ(compute.size_local_cols, 20);
}

TEST_F(ClumpLocal, ListsEveryBodyOnce) {
  const auto rows = gather_rows(li_->compute("cl"));
  auto* fix =
      static_cast<LAMMPS_NS::FixMultisphere*>(li_->lmp().modify->find_fix_style("multisphere", 0));
  ASSERT_NE(fix, nullptr);
  EXPECT_EQ(static_cast<int>(rows.size()), fix->n_body_all());
  EXPECT_EQ(static_cast<int>(rows.size()), kClumps);
  for (const auto& [id, row] : rows) {
    EXPECT_EQ(row[1], 1.0) << "clump type of body " << id;
    EXPECT_EQ(row[2], 3.0) << "spheres of body " << id;
    EXPECT_GT(row[3], 0.0) << "mass of body " << id;
    const double qnorm = std::hypot(std::hypot(row[16], row[17]), std::hypot(row[18], row[19]));
    EXPECT_NEAR(qnorm, 1.0, 1e-12) << "quaternion norm of body " << id;
  }
}

TEST_F(ClumpLocal, FollowsFreeFlight) {
  const auto before = gather_rows(li_->compute("cl"));
  const int nsteps = 400;
  li_->command("run 400");
  const auto after = gather_rows(li_->compute("cl"));
  ASSERT_EQ(after.size(), before.size());
  const double t = nsteps * kDt;
  const double g[3] = {0.0, 0.0, -kG};
  for (const auto& [id, b] : before) {
    const std::vector<double>& a = after.at(id);
    for (int k = 0; k < 3; ++k) {
      const double x_exact = b[4 + k] + b[7 + k] * t + 0.5 * g[k] * t * t;
      const double v_exact = b[7 + k] + g[k] * t;
      EXPECT_NEAR(a[4 + k], x_exact, 1e-12) << "xcm[" << k << "] of body " << id;
      EXPECT_NEAR(a[7 + k], v_exact, 1e-12) << "vcm[" << k << "] of body " << id;
      EXPECT_NEAR(a[13 + k], b[13 + k], 1e-12 * std::abs(b[13 + k]) + 1e-15)
          << "angmom[" << k << "] of body " << id;
    }
    EXPECT_NE(a[16], b[16]) << "the body with omega != 0 must have turned";
  }
}

}  // namespace
}  // namespace movbed::testing
