// FMPD (src/fmpd_roughness.cpp, src/fmpd.cpp): the authors' value on the
// Bimba pair, the angle deficit's closed forms (Gauss-Bonnet), zero for
// identical meshes, monotone in noise, invariant to rigid motion and scale,
// the same bits for any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pairs.hpp"
#include "surfaces.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/fmpd.hpp"
#include "tpdm/io.hpp"
#include "tpdm/parallel.hpp"

using namespace tpdm;
using namespace tpdm::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

double total(const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0); }

Mesh moved(Mesh m, double scale) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (Vec3& p : m.points) p = scale * (r * p) + Vec3(5, -2, 1);
  return m;
}

// test::fan with triangle 0 reversed (`flip`) or left out (`drop`).
Mesh fan_without(int n, double h, bool flip, bool drop) {
  Mesh m = test::fan(n, h);
  if (flip) std::swap(m.triangles[0][1], m.triangles[0][2]);
  if (drop) m.triangles.erase(m.triangles.begin());
  return m;
}

}  // namespace

TEST(Fmpd, BimbaPairGivesTheAuthorsValue) {
  const Mesh original = read_mesh(TPDM_REPO_DATA "/bimba.off");
  const Mesh deformed = read_mesh(TPDM_TEST_DATA "/bimba_deformed.obj");
  const FmpdResult r = fmpd(original, deformed);
  // The authors' MATLAB code under GNU Octave: 0.324829 (the issue asks for 1%).
  EXPECT_NEAR(r.fmpd, 0.324829, 0.01 * 0.324829);
  EXPECT_NEAR(r.fmpd, 0.324829, 1e-6);  // what it gives today
  EXPECT_EQ(r.unclamped, r.fmpd);
  EXPECT_EQ(r.local_reference.size(), original.points.size());
}

TEST(Fmpd, AngleDeficitHasGaussBonnetsTotals) {
  // Closed surfaces: 2 pi chi (sphere 4 pi, torus 0); a disk with its border at pi: 2 pi.
  const FmpdRoughness sphere = fmpd_roughness(icosphere(2.0, 4));
  EXPECT_NEAR(total(sphere.gaussian), 4 * kPi, 1e-9);
  EXPECT_NEAR(total(fmpd_roughness(torus(1.0, 0.3, 40, 20)).gaussian), 0.0, 1e-9);
  EXPECT_NEAR(total(fmpd_roughness(hemisphere(1.0, 12, 24)).gaussian), 2 * kPi, 1e-9);
  // On the sphere each vertex's deficit is about its share of the area over R^2, and the roughness of |K| is small.
  for (std::size_t v = 0; v < sphere.gaussian.size(); v += 97)
    EXPECT_NEAR(sphere.gaussian[v] / sphere.mass[v], 1 / 4.0, 0.06) << v;
  EXPECT_NEAR(sphere.area, 4 * kPi * 4, 0.01 * 4 * kPi * 4);
  EXPECT_LT(sphere.mean, 0.01);
}

TEST(Fmpd, BorderOfAVertexOfAnyValenceAsTheMatlabCodeDecidesIt) {
  // The hub's angle deficit, 2 pi (interior) or pi (border: an edge of its
  // triangles without its reverse) minus its angles, with few triangles
  // around it (each against each) and with many (its sorted ring).
  // (acos of nearly 1 for the hub's thin corners: 20,000 of them add ~1e-8.)
  constexpr double kTol = 1e-6;
  for (const int n : {8, 20000}) {
    const double step = 2 * kPi / n;
    EXPECT_NEAR(fmpd_roughness(fan(n, 0.0)).gaussian[0], 0.0, kTol) << n;  // a flat disk: interior
    const FmpdRoughness cone = fmpd_roughness(fan(n, 0.5));
    const double apex = 2 * std::asin(std::sin(step / 2) / std::sqrt(1.25));  // each triangle's angle at the hub
    EXPECT_NEAR(cone.gaussian[0], 2 * kPi - n * apex, kTol) << n;
    EXPECT_GT(cone.gaussian[0], 0.0) << n;
    // One triangle left out: the hub is on the border.
    EXPECT_NEAR(fmpd_roughness(fan_without(n, 0.0, false, true)).gaussian[0], kPi - (n - 1) * step, kTol) << n;
    // One triangle reversed: its two edges at the hub have no reverse, a border too.
    EXPECT_NEAR(fmpd_roughness(fan_without(n, 0.0, true, false)).gaussian[0], kPi - n * step, kTol) << n;
    // The rim is a border everywhere: pi minus its two corners.
    const FmpdRoughness disk = fmpd_roughness(fan(n, 0.0));
    EXPECT_NEAR(disk.gaussian[1], kPi - (kPi - step), kTol) << n;
  }
}

TEST(Fmpd, IdenticalMeshesGiveZeroAndNoiseRaisesIt) {
  const Mesh ref = icosphere(1.0, 4);
  EXPECT_EQ(fmpd(ref, ref).fmpd, 0.0);
  double last = 0;
  for (double a : {0.0005, 0.001, 0.002, 0.004}) {
    const double x = fmpd(ref, noisy(ref, a, Region::all, 1)).unclamped;
    EXPECT_GT(x, last) << a;
    last = x;
  }
}

TEST(Fmpd, InvariantToRigidMotionAndScale) {
  const Mesh ref = torus(1.0, 0.4, 60, 30), dist = noisy(ref, 0.002, Region::all, 1);
  const double base = fmpd(ref, dist).unclamped;
  EXPECT_NEAR(fmpd(moved(ref, 1), moved(dist, 1)).unclamped, base, 1e-9 * base);
  EXPECT_NEAR(fmpd(moved(ref, 1000), moved(dist, 1000)).unclamped, base, 1e-9 * base);
  // No common connectivity needed: the distorted mesh another sampling.
  EXPECT_GT(fmpd(ref, torus(1.0, 0.4, 50, 25, 0.3)).unclamped, 0.0);
}

TEST(Fmpd, SameBitsForAnyThreadCount) {
  const Mesh ref = torus(1.0, 0.4, 120, 60), dist = noisy(ref, 0.003, Region::all, 1);
  set_thread_count(1);
  const FmpdResult one = fmpd(ref, dist);
  set_thread_count(2);
  const FmpdResult two = fmpd(ref, dist);
  set_thread_count(0);
  EXPECT_EQ(one.fmpd, two.fmpd);
  EXPECT_EQ(one.local_distorted, two.local_distorted);
}

TEST(Fmpd, MeshWithoutAreaAndBadOptionsAreErrors) {
  Mesh flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(fmpd(flat, flat), Error);
  FmpdOptions o;
  o.exponent = 0;
  EXPECT_THROW(validate(o), Error);
  o = {};
  o.ceiling = o.floor / 2;
  EXPECT_THROW(validate(o), Error);
}
