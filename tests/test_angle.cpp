// polynomial_atan2 (angle.hpp) against the C library's atan2, and the
// dihedral angles computed in blocks against the one-edge form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>

#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "angle.hpp"
#include "ball_walk.hpp"
#include "tpdm/curvature_tensor.hpp"

namespace tpdm {
namespace {

// Distance in units in the last place (doubles of the same sign order as integers).
std::int64_t ulps(double a, double b) {
  auto key = [](double v) {
    std::int64_t i;
    std::memcpy(&i, &v, sizeof i);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = key(a) - key(b);
  return d < 0 ? -d : d;
}

TEST(Angle, PolynomialAtan2IsWithinTwoUlpOfTheLibrary) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), decade(-40, 40);
  std::int64_t worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    double y, x;
    switch (i % 5) {
      case 0:  // every quadrant
        y = u(rng), x = u(rng);
        break;
      case 1:  // magnitudes far apart
        y = u(rng) * std::pow(10.0, decade(rng)), x = u(rng) * std::pow(10.0, decade(rng));
        break;
      case 2:  // near the switch at tan(pi/8)
        x = u(rng), y = x * (0.41421356237309503 + 1e-9 * u(rng));
        break;
      case 3:  // near the diagonal, where the octants meet
        x = u(rng), y = x * (1 + 1e-12 * u(rng));
        break;
      default:  // small angles, as on smooth meshes
        x = u(rng), y = x * 1e-6 * u(rng);
    }
    const std::int64_t d = ulps(polynomial_atan2(y, x), std::atan2(y, x));
    worst = std::max(worst, d);
    ASSERT_LE(d, 2) << "y " << y << " x " << x;
  }
  EXPECT_GE(worst, 1);  // not the library itself
}

TEST(Angle, PolynomialAtan2HasTheAxesZerosAndNaNOfAtan2) {
  const double pi = std::numbers::pi;
  EXPECT_EQ(polynomial_atan2(1, 0), pi / 2);
  EXPECT_EQ(polynomial_atan2(-1, 0), -pi / 2);
  EXPECT_EQ(polynomial_atan2(0, -1), pi);
  EXPECT_EQ(polynomial_atan2(-0.0, -1), -pi);
  EXPECT_EQ(polynomial_atan2(1, 1), pi / 4);
  EXPECT_EQ(polynomial_atan2(-2, -2), -3 * pi / 4);
  for (double y : {0.0, -0.0})
    for (double x : {0.0, -0.0, 1.0, -1.0}) {
      const double got = polynomial_atan2(y, x), want = std::atan2(y, x);
      EXPECT_EQ(got, want) << y << " " << x;
      EXPECT_EQ(std::signbit(got), std::signbit(want)) << y << " " << x;
    }
  EXPECT_TRUE(std::isnan(polynomial_atan2(std::nan(""), 1)));
  EXPECT_TRUE(std::isnan(polynomial_atan2(1, std::nan(""))));
}

TEST(Angle, DihedralAnglesInBlocksAreTheOneEdgeForm) {
  // More edges than one block, a border, and some noise.
  Mesh m = test::torus(1.0, 0.3, 40, 30, 0.0, [](double u, double v) { return 1 + 0.1 * std::sin(5 * u) * std::cos(3 * v); });
  m.triangles.resize(m.triangles.size() - 7);
  const Adjacency adj = build_adjacency(m);
  const std::vector<double> beta = dihedral_angles(m, adj);
  std::size_t interior = 0;
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    if (adj.edge_kind[e] != EdgeKind::interior) {
      EXPECT_EQ(beta[e], 0.0);
      continue;
    }
    ++interior;
    const Index a = adj.edge_vertices[e][0], b = adj.edge_vertices[e][1];
    auto opposite = [&](Index f) {
      const Triangle& t = m.triangles[f];
      return t[0] + t[1] + t[2] - a - b;
    };
    const Vec3 &pa = m.points[a], &pb = m.points[b], &c1 = m.points[opposite(adj.edge_faces[e][0])],
               &c2 = m.points[opposite(adj.edge_faces[e][1])];
    ASSERT_EQ(beta[e], dihedral_angle(pa, pb, c1, c2)) << "edge " << e;
    // And the angle itself: between the normals, signed by the edge.
    const Vec3 n1 = (pb - pa).cross(c1 - pa), n2 = (pa - pb).cross(c2 - pb);
    const double want = std::atan2((pb - pa).normalized().dot(n1.cross(n2)), n1.dot(n2));
    EXPECT_NEAR(beta[e], want, 1e-14) << "edge " << e;
  }
  EXPECT_GT(interior, 3000u);
}

}  // namespace
}  // namespace tpdm
