// Exact pieces of a mesh inside a ball (src/ball_geometry.cpp).
#include <gtest/gtest.h>
#include <cmath>
#include <numbers>
#include <random>
#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "ball_walk.hpp"
#include "tpdm/curvature_tensor.hpp"

using namespace tpdm;
using tpdm::test::cylinder;
using tpdm::test::hemisphere;
using tpdm::test::icosphere;
using tpdm::test::torus;

TEST(BallGeometry, TriangleBallAreaIsExact) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  // Ball inside the triangle's corner: a quarter disk.
  EXPECT_NEAR(triangle_ball_area(a, b, c, a, 0.5), std::numbers::pi * 0.25 / 4, 1e-14);
  // Ball holding the whole triangle.
  EXPECT_NEAR(triangle_ball_area(a, b, c, Vec3(0.5, 0.5, 0), 10), 2.0, 1e-14);
  // Ball cut by the plane: disk of radius sqrt(1 - 0.36) = 0.8 around an interior point.
  const double inner = triangle_ball_area(a, b, c, Vec3(0.7, 0.7, 0.3), 0.5);
  EXPECT_NEAR(inner, std::numbers::pi * 0.16, 1e-13);  // disk radius 0.4 fully inside
  // Ball far from the plane.
  EXPECT_EQ(triangle_ball_area(a, b, c, Vec3(0.5, 0.5, 2), 1), 0.0);
  // Centre on an edge midpoint: half disk.
  EXPECT_NEAR(triangle_ball_area(a, b, c, Vec3(1, 0, 0), 0.3), std::numbers::pi * 0.09 / 2, 1e-13);
}

TEST(BallGeometry, TriangleBallAreaAgreesWithSampling) {
  // Random triangles and balls, against a dense sampling of the triangle.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 90; ++trial) {
    const Vec3 a(u(rng), u(rng), 0.2 * u(rng)), b(u(rng), u(rng), 0.2 * u(rng)), c(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 center(0.5 * u(rng), 0.5 * u(rng), 0.3 * u(rng));
    // Every third ball passes exactly through a vertex: the rounding-prone case.
    const double radius = trial % 3 == 0 ? (b - center).norm() : 0.2 + 0.8 * (u(rng) + 1) / 2;
    const int n = 400;
    double inside = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const double s = (i + 1.0 / 3) / n, t = (j + 1.0 / 3) / n;  // centroids of a regular subdivision
        inside += (a + s * (b - a) + t * (c - a) - center).norm() <= radius;
      }
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double sampled = area * inside / (n * (n + 1) / 2.0);
    EXPECT_NEAR(triangle_ball_area(a, b, c, center, radius), sampled, 0.01 * area + 1e-3) << "trial " << trial;
  }
}

TEST(BallGeometry, CutTriangleAreaAgreesWithGeneralClipping) {
  // The walk's area of a triangle with one or two vertices inside (polygon
  // plus circular segment) against the general clipping, over small and
  // large arcs, minor and major segments, and far edges that cut the disk.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int counts[2][2] = {{0, 0}, {0, 0}};  // [vertices inside - 1][centre inside the triangle]
  for (int trial = 0; trial < 20000; ++trial) {
    const double spread = trial % 2 ? 0.15 : 1.0;  // small triangles: short arcs (the series)
    const Vec3 a(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 b = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 c = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 center = a + spread * Vec3(u(rng), u(rng), 0.3 * u(rng));
    const double radius = spread * (0.05 + 1.2 * (u(rng) + 1) / 2);
    int inside = 0;
    for (const Vec3* p : {&a, &b, &c}) inside += (*p - center).squaredNorm() <= radius * radius;
    if (inside == 0 || inside == 3) continue;
    const Vec3 n = (b - a).cross(c - a);
    const Vec3 q = center - n.dot(center - a) / n.squaredNorm() * n;  // projection on the plane
    const bool contains = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
                          n.dot((a - c).cross(q - c)) >= 0;
    ++counts[inside - 1][contains];
    const double area = 0.5 * n.norm();
    EXPECT_NEAR(cut_triangle_ball_area(a, b, c, center, radius), triangle_ball_area(a, b, c, center, radius),
                1e-12 * area)
        << "trial " << trial;
  }
  for (auto& row : counts)
    for (int n : row) EXPECT_GT(n, 50);
}

TEST(BallGeometry, CutTriangleBatchGivesTheSameBitsAsOneByOne) {
  // Lanes of the vectorised kernel and its scalar remainder, long arcs and
  // far edges (done one by one after) mixed in.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3 center(0.1, -0.2, 0.05);
  const double radius = 0.6;
  CutTriangleBatch batch;
  batch.reserve(37);
  std::vector<double> expected;
  for (int trial = 0; expected.size() < 37 && trial < 100000; ++trial) {
    const double spread = trial % 3 ? 0.2 : 1.0;
    const Vec3 a = center + Vec3(u(rng), u(rng), 0.2 * u(rng)) * radius;
    const Vec3 b = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng)), c = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng));
    const Vec3* p[3] = {&a, &b, &c};
    int mask = 0;
    for (int k = 0; k < 3; ++k) mask |= ((*p[k] - center).squaredNorm() <= radius * radius) << k;
    if (mask == 0 || mask == 7) continue;
    const bool one = mask == 1 || mask == 2 || mask == 4;
    const int k = one ? (mask == 1 ? 0 : mask == 2 ? 1 : 2) : (mask == 6 ? 0 : mask == 5 ? 1 : 2);
    const Vec3 &pk = *p[k], &pi = *p[(k + 1) % 3], &pj = *p[(k + 2) % 3];
    auto exit = [&](const Vec3& from, const Vec3& to) {
      const Vec3 d = to - from;
      return exit_parameter((from - center).dot(d), d.squaredNorm(), (from - center).squaredNorm() - radius * radius);
    };
    const double ti = one ? exit(pk, pi) : exit(pi, pk), tj = one ? exit(pk, pj) : exit(pj, pk);
    batch.set(expected.size(), pk, pi, pj, one, ti, tj);
    expected.push_back(cut_triangle_ball_area(pk, pi, pj, one, ti, tj, center, radius));
  }
  ASSERT_EQ(expected.size(), 37u);
  std::vector<double> got(expected.size());
  std::vector<double> whole(expected.size());
  batch.areas(got.size(), center, radius, got.data(), whole.data());
  for (std::size_t m = 0; m < got.size(); ++m) EXPECT_EQ(got[m], expected[m]) << "triangle " << m;
  for (std::size_t m = 0; m < got.size(); ++m) EXPECT_LE(got[m], whole[m]) << "triangle " << m;
}

TEST(BallGeometry, SegmentClippedToTheBall) {
  EXPECT_NEAR(segment_ball_length(Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 0, 0), 1), 1.0, 1e-15);
  EXPECT_NEAR(segment_ball_length(Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0, 0), 1), 0.5, 1e-15);
  EXPECT_NEAR(segment_ball_length(Vec3(0.5, 0, 0), Vec3(0.5, 5, 0), Vec3(0, 0, 0), 1), std::sqrt(0.75), 1e-15);
}
