// Particles -> fluid kernels of the coupler (coupler/include/movbed/coupler): solid fraction of
// spheres and clumps on a block, covered faces, per-sphere forces and torques.
// Oracles: the exact volume of a sphere (4/3 pi r^3) and of a clump (movbed::clump union mass
// properties, round-off accurate) — the summed fraction within 0.5 % of it for the smallest
// sphere at D/dx >= 4 (issue 8), at random positions against the grid (3 % at one cell per
// diameter); the face fractions sum
// to the cell fractions per axis; a uniform body force without torque about the exact union
// centroid; torques by the cross product written out; periodic images
// of one body mapped as separate clumps; the owner of a cell inside a sphere is that sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "movbed/clump/mass_properties.h"
#include "movbed/coupler/covered_faces.h"
#include "movbed/coupler/solid_fraction.h"

namespace movbed::coupler {
namespace {

constexpr double kPi = 3.14159265358979323846;

fluid::BlockGeometry cube(int n, double side) {
  const fluid::Grid grid = fluid::Grid::on_box({0, 0, 0}, {side, side, side}, {n, n, n});
  return fluid::BlockGeometry(grid, fluid::Decomposition::even(grid, {1, 1, 1}).block({0, 0, 0}),
                              fluid::Params{});
}

double mapped_volume(const fluid::BlockGeometry& g, const SolidFraction& sf) {
  double sum = 0;
  fluid::for_each(sf.alpha, {0, 0, 0}, g.n,
                  [&](int, int, int, std::ptrdiff_t c) { sum += sf.alpha[c]; });
  return sum * g.cell_volume();
}

// Largest relative volume error of `shape` (sphere offsets and radii in units of dx) at 12
// random positions in a 1 m cube of n cells.
double worst_volume_error(const std::vector<clump::Sphere>& shape, int n, std::mt19937& rng) {
  const fluid::BlockGeometry g = cube(n, 1.0);
  const double dx = 1.0 / n;
  std::vector<clump::Sphere> spheres;
  for (const clump::Sphere& s : shape)
    spheres.push_back({{s.centre[0] * dx, s.centre[1] * dx, s.centre[2] * dx}, s.radius * dx});
  const double exact = clump::union_mass_properties(spheres).volume;
  std::uniform_real_distribution<double> shift(0.4, 0.6);
  double worst = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Spheres s;
    const Vec3 o{shift(rng), shift(rng), shift(rng)};
    for (const clump::Sphere& sp : spheres)
      s.add({o[0] + sp.centre[0], o[1] + sp.centre[1], o[2] + sp.centre[2]}, sp.radius, {}, {}, 7);
    SolidFraction sf;
    map_solid_fraction(g, s, sf);
    worst = std::max(worst, std::fabs(mapped_volume(g, sf) / exact - 1.0));
  }
  return worst;
}

TEST(SolidFraction, SphereVolumeWithinHalfPercentFromFourCellsPerDiameter) {
  std::mt19937 rng(11);
  for (double d_over_dx : {4.0, 6.0, 8.0, 12.0}) {
    const double worst = worst_volume_error({{{0, 0, 0}, 0.5 * d_over_dx}}, 48, rng);
    std::printf("sphere D/dx = %4.1f: %d columns per axis, worst volume error %.3f %%\n", d_over_dx,
                columns_per_axis(0.5 * d_over_dx, 1.0), 100 * worst);
    EXPECT_LT(worst, 0.005) << "D/dx = " << d_over_dx;
  }
}

// Below 4 cells per diameter the fluid does not resolve a sphere, but its volume (its buoyancy)
// still counts: within 3 % at one cell per diameter, 0.5 % from two.
TEST(SolidFraction, UnresolvedSpheresKeepTheirVolume) {
  std::mt19937 rng(3);
  for (double d_over_dx : {1.0, 2.0, 3.0}) {
    const double worst = worst_volume_error({{{0, 0, 0}, 0.5 * d_over_dx}}, 32, rng);
    std::printf("sphere D/dx = %3.1f: %d columns per axis, worst volume error %.2f %%\n", d_over_dx,
                columns_per_axis(0.5 * d_over_dx, 1.0), 100 * worst);
    EXPECT_LT(worst, d_over_dx < 2 ? 0.03 : 0.005) << "D/dx = " << d_over_dx;
  }
}

TEST(SolidFraction, ClumpVolumeIsTheUnionWithinHalfPercent) {
  // a five-sphere gravel clump (lengths in units of the smallest sphere's radius) and a rod
  const std::vector<clump::Sphere> gravel = {{{0, 0, 0}, 1.6},
                                             {{1.5, 0.3, 0}, 1.3},
                                             {{-1.4, -0.2, 0.3}, 1.2},
                                             {{0.4, 1.1, 0.5}, 1.0},
                                             {{0.2, -0.9, -0.6}, 1.1}};
  const std::vector<clump::Sphere> rod = {{{-1.5, 0, 0}, 1}, {{0, 0, 0}, 1}, {{1.5, 0, 0}, 1}};
  std::mt19937 rng(5);
  for (double d_over_dx : {4.0, 8.0}) {  // D/dx of the smallest sphere
    for (const auto* shape : {&gravel, &rod}) {
      std::vector<clump::Sphere> scaled;
      for (const clump::Sphere& s : *shape)
        scaled.push_back({{s.centre[0] * 0.5 * d_over_dx, s.centre[1] * 0.5 * d_over_dx,
                           s.centre[2] * 0.5 * d_over_dx},
                          s.radius * 0.5 * d_over_dx});
      const double worst = worst_volume_error(scaled, 64, rng);
      std::printf("%s, smallest D/dx = %3.1f: worst volume error %.3f %%\n",
                  shape == &gravel ? "gravel" : "rod", d_over_dx, 100 * worst);
      EXPECT_LT(worst, 0.005);
    }
  }
}

TEST(SolidFraction, PeriodicImagesAreSeparateClumpsAndOwnersAreDeepest) {
  const fluid::BlockGeometry g = cube(16, 1.0);
  Spheres s;  // one body (key 3) seen twice, 0.9 m apart, and a second body overlapping it
  s.add({0.2, 0.5, 0.5}, 0.1, {}, {}, 3);
  s.add({0.2 + 0.9, 0.5, 0.5}, 0.1, {}, {}, 3);
  s.add({0.33, 0.5, 0.5}, 0.08, {}, {}, 4);
  SolidFraction sf;
  const MappingStats stats = map_solid_fraction(g, s, sf);
  EXPECT_EQ(stats.clumps, 3);
  // the cell of x = 0.2 (index 3) is inside sphere 0; of x = 0.34 (index 5) inside sphere 2
  EXPECT_EQ(sf.owner[static_cast<std::size_t>(sf.alpha.index(3, 8, 8))], 0);
  EXPECT_EQ(sf.owner[static_cast<std::size_t>(sf.alpha.index(5, 8, 8))], 2);
  EXPECT_DOUBLE_EQ(sf.alpha(3, 8, 8), 1.0);
  EXPECT_EQ(sf.owner[static_cast<std::size_t>(sf.alpha.index(12, 8, 8))], -1);
}

TEST(SolidFraction, VolumeBelowAPlaneIsTheSphericalCap) {
  const double r = 0.01, ball = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_EQ(volume_below(0.5, r, 0.2), 0.0);                         // wholly above
  EXPECT_DOUBLE_EQ(volume_below(0.1, r, 0.2), ball);                 // wholly below
  EXPECT_NEAR(volume_below(0.2, r, 0.2), 0.5 * ball, 1e-15 * ball);  // halved
  // a cap of height r/2 below; moved down by r, the part above is that cap: the two make a ball
  const double cap = volume_below(0.2 + 0.5 * r, r, 0.2);
  EXPECT_NEAR(cap, M_PI * 0.25 * r * r * (3 * r - 0.5 * r) / 3, 1e-15 * ball);
  EXPECT_NEAR(cap + volume_below(0.2 - 0.5 * r, r, 0.2), ball, 1e-15 * ball);
}

TEST(SolidFraction, OwnSharesBelowAPlaneAddUpToTheUnion) {
  const double r = 0.01, d = 0.012;  // two spheres of one clump, centres d apart along x
  Spheres s;
  s.add({0, 0, 0}, r, {0, 0, 0}, {0, 0, 0}, 7);
  s.add({d, 0, 0}, r, {0, 0, 0}, {0, 0, 0}, 7);
  s.add({0.5, 0, 0}, r, {0, 0, 0}, {0, 0, 0}, 7);  // far away: no overlap, its own share is 1
  const std::vector<int> clump{0, 1, 2};
  EXPECT_EQ(own_fraction_below(s, clump, 2, 1.0, 8), 1.0);
  // wholly below: the two shares add up to the union, 2 V - lens (exact)
  const double ball = 4.0 / 3.0 * M_PI * r * r * r;
  const double lens = M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  double sum = 0;
  for (int k : {0, 1})
    sum += volume_below(s.z[k], r, 1.0) * own_fraction_below(s, clump, k, 1.0, 8);
  EXPECT_NEAR(sum / (2 * ball - lens), 1.0, 0.01);
  // cut through the centres: half of that, by symmetry
  sum = 0;
  for (int k : {0, 1})
    sum += volume_below(s.z[k], r, 0.0) * own_fraction_below(s, clump, k, 0.0, 8);
  EXPECT_NEAR(sum / (0.5 * (2 * ball - lens)), 1.0, 0.01);
  // a sphere wholly covered by an equal one at the same place: half each
  Spheres twin;
  twin.add({0, 0, 0}, r, {0, 0, 0}, {0, 0, 0}, 1);
  twin.add({0, 0, 0}, r, {0, 0, 0}, {0, 0, 0}, 1);
  EXPECT_DOUBLE_EQ(own_fraction_below(twin, {0, 1}, 0, 0.0, 8), 0.5);
}

TEST(CoveredFaces, FaceFractionsSumToCellFractionsAndTargetsAreRigid) {
  const fluid::BlockGeometry g = cube(24, 1.2);
  Spheres s;
  s.add({0.61, 0.57, 0.63}, 0.2, {0.1, -0.2, 0.3}, {1.0, 2.0, -0.5}, 1);
  SolidFraction sf;
  map_solid_fraction(g, s, sf);
  CoveredFaces cf;
  build_covered_faces(g, sf, s, cf);
  const double cells = mapped_volume(g, sf);
  double faces[3] = {0, 0, 0};
  for (std::size_t q = 0; q < cf.size(); ++q) {
    const int a = cf.faces.axis[q];
    faces[a] += cf.faces.alpha[q] * g.cell_volume();
    const Vec3 x{cf.position[3 * q], cf.position[3 * q + 1], cf.position[3 * q + 2]};
    EXPECT_DOUBLE_EQ(cf.faces.target[q], s.rigid_velocity(0, x)[a]);
    if (cf.faces.alpha[q] == 1.0) {  // between two cells inside the sphere: centroid = centre
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(cf.centroid[3 * q + b], x[b], 1e-15);
    }
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(faces[a] / cells, 1.0, 1e-12) << "axis " << a;
}

// A sphere resting on the floor in a corner, three cells across: the cells along the walls are
// nearly full and so are those inside them, so the face holding a wall cell's solid carries more
// than one face volume of it. Its faces must still hold all of the mapped solid (the clump's
// buoyancy in still water is the sum of the faces' solid, docs/theory/coupling.md), and the
// forcing must not overshoot (the weight driving a face to the rigid velocity stays at most 1).
TEST(CoveredFaces, FacesHoldAllTheSolidOfASphereOnTheFloorInACorner) {
  const fluid::BlockGeometry g = cube(16, 1.0);  // cells of 1/16 m
  const double r = 1.5 / 16;
  Spheres s;
  s.add({r, r, r}, r, {}, {}, 1);  // touching the floor and the walls x = 0, y = 0
  SolidFraction sf;
  map_solid_fraction(g, s, sf);
  CoveredFaces cf;
  build_covered_faces(g, sf, s, cf);
  const double cells = mapped_volume(g, sf);
  double faces[3] = {0, 0, 0}, largest = 0;
  for (std::size_t q = 0; q < cf.size(); ++q) {
    faces[cf.faces.axis[q]] += cf.faces.alpha[q] * g.cell_volume();
    largest = std::max(largest, cf.faces.alpha[q]);
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(faces[a] / cells, 1.0, 1e-12) << "axis " << a;
  EXPECT_GT(largest, 1.0);  // the case this test is for: a face holding more than its volume
  EXPECT_LE(largest, 1.5);
}

// A uniform body force on the solid (M_q = B_q = alpha_q dV e_a: the buoyancy in still water,
// along any axis a) has no torque about the mapped solid's centroid when each face applies its
// weight at its solid's centroid. Oracle: the exact union centroid (movbed::clump). The
// lever |tau| / |F| left is the quadrature's error in the first moment; at the face centres it
// was 0.015-0.04 cells for these shapes (and a 40 mm rod lying in 10 mm cells rolled on the
// floor of still water, coupler.rod_on_floor). Measured (worst lever / dx, printed): 3.1e-3
// (rod), 8.5e-4 and 5.2e-3 (spheres); at the face centres 3.4e-2, 1.5e-2 and 3.9e-2.
TEST(CoveredFaces, UniformBodyForceHasNoTorqueAboutTheCentroid) {
  const fluid::BlockGeometry g = cube(32, 1.0);
  const double dx = 1.0 / 32;
  struct Shape {
    const char* name;
    std::vector<clump::Sphere> spheres;  // in units of dx
    double limit;                        // worst lever / dx
  };
  // the rod of the resting-bed scene (tests/regression/inputs/rod.multisphere, 40 mm in cells
  // of 10 mm), a resolved sphere, and an unresolved one
  const double d = 4.0;  // rod length scale D / dx
  const std::vector<Shape> shapes = {{"rod at D/dx = 4",
                                      {{{-0.30 * d, 0, 0}, 0.190 * d},
                                       {{-0.15 * d, 0, 0}, 0.220 * d},
                                       {{0, 0, 0}, 0.225 * d},
                                       {{0.15 * d, 0, 0}, 0.220 * d},
                                       {{0.30 * d, 0, 0}, 0.190 * d}},
                                      0.005},
                                     {"sphere D/dx = 3", {{{0, 0, 0}, 1.5}}, 0.002},
                                     {"sphere D/dx = 1.8", {{{0, 0, 0}, 0.9}}, 0.008}};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> shift(0.4, 0.6), turn(-1.0, 1.0);
  for (const Shape& shape : shapes) {
    double worst = 0;
    for (int trial = 0; trial < 12; ++trial) {
      // a random orientation (the rod's axis along a random unit vector) and position
      Vec3 axis{turn(rng), turn(rng), turn(rng)};
      const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      for (double& c : axis) c /= norm;
      const Vec3 o{shift(rng), shift(rng), shift(rng)};
      Spheres s;
      std::vector<clump::Sphere> placed;
      for (const clump::Sphere& sp : shape.spheres) {
        const double along = sp.centre[0] * dx;  // the shapes lie along their x axis
        const clump::Vec3 x{o[0] + along * axis[0], o[1] + along * axis[1], o[2] + along * axis[2]};
        s.add({x[0], x[1], x[2]}, sp.radius * dx, {}, {}, 1);
        placed.push_back({x, sp.radius * dx});
      }
      const clump::Vec3 c = clump::union_mass_properties(placed).centroid;
      SolidFraction sf;
      map_solid_fraction(g, s, sf);
      CoveredFaces cf;
      build_covered_faces(g, sf, s, cf);
      for (int a = 0; a < 3; ++a) {
        cf.faces.momentum.assign(cf.size(), 0.0);
        for (std::size_t q = 0; q < cf.size(); ++q)
          if (cf.faces.axis[q] == a) cf.faces.momentum[q] = cf.faces.alpha[q] * g.cell_volume();
        cf.faces.body = cf.faces.momentum;  // all of it the virtual fluid's weight
        std::vector<double> force, torque;
        sphere_forces(cf, s, 1.0, force, torque);
        Vec3 f{0, 0, 0}, tau{0, 0, 0};
        for (std::size_t i = 0; i < s.size(); ++i) {
          const Vec3 arm{s.x[i] - c[0], s.y[i] - c[1], s.z[i] - c[2]};
          const double* fi = &force[3 * i];
          tau[0] += arm[1] * fi[2] - arm[2] * fi[1] + torque[3 * i];
          tau[1] += arm[2] * fi[0] - arm[0] * fi[2] + torque[3 * i + 1];
          tau[2] += arm[0] * fi[1] - arm[1] * fi[0] + torque[3 * i + 2];
          for (int b = 0; b < 3; ++b) f[b] += fi[b];
        }
        const double lever =
            std::sqrt(tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]) / std::fabs(f[a]);
        worst = std::max(worst, lever / dx);
      }
    }
    std::printf("%s: worst lever of a uniform body force %.2e dx\n", shape.name, worst);
    EXPECT_LT(worst, shape.limit) << shape.name;
  }
}

TEST(CoveredFaces, ForceAndTorqueAboutEachSphereCentreWithTheWeightAtTheCentroid) {
  Spheres s;
  s.add({1, 2, 3}, 0.5, {}, {}, 1);
  CoveredFaces cf;
  // an x-face 1 m above the centre and a z-face 1 m along +y, momentum 2 N s over 0.5 s; the
  // z-face's momentum is its solid's weight (body), whose centroid lies 0.5 m along +y
  cf.faces.add(0, 0, 1.0, 0.0);
  cf.faces.add(2, 1, 1.0, 0.0);
  cf.faces.momentum = {2.0, 2.0};
  cf.faces.body = {0.0, 2.0};
  cf.owner = {0, 0};
  cf.position = {1, 2, 4, 1, 3, 3};
  cf.centroid = {1, 2, 3.5, 1, 2.5, 3};
  std::vector<double> force, torque;
  sphere_forces(cf, s, 0.5, force, torque);
  EXPECT_DOUBLE_EQ(force[0], 4.0);
  EXPECT_DOUBLE_EQ(force[1], 0.0);
  EXPECT_DOUBLE_EQ(force[2], 4.0);
  // at the face centre (0, 0, 1) x (4, 0, 0) = (0, 4, 0); at the centroid (0, 0.5, 0) x (0, 0, 4)
  // = (2, 0, 0)
  EXPECT_DOUBLE_EQ(torque[0], 2.0);
  EXPECT_DOUBLE_EQ(torque[1], 4.0);
  EXPECT_DOUBLE_EQ(torque[2], 0.0);
}

}  // namespace
}  // namespace movbed::coupler
