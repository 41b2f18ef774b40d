// Eq. 3 and eq. 2 (src/tensor_distance.cpp).
#include <gtest/gtest.h>

#include "pairs.hpp"
#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>
#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/components.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/tensor_distance.hpp"

using namespace tpdm;

using namespace tpdm::test;

TEST(TensorDistance, TensorDistanceOfEquationThree) {
  Principal r{1.0, 2.0, Vec3::UnitX(), Vec3::UnitY()};
  EXPECT_EQ(local_tensor_distance(r, r, 0.1), 0.0);
  // Directions kept, amplitudes changed: the product with theta = 0 vanishes.
  Principal d{1.5, 3.0, Vec3::UnitX(), Vec3::UnitY()};
  EXPECT_EQ(local_tensor_distance(r, d, 0.1), 0.0);
  // Swapped directions: gamma_min pairs with gamma'_max (angle 0), so the
  // correspondence is by angle and the distance stays 0 for swapped amplitudes too.
  Principal s{2.0, 1.0, Vec3::UnitY(), Vec3::UnitX()};
  EXPECT_EQ(local_tensor_distance(r, s, 0.1), 0.0);
  // Rotated by 30 degrees in the tangent plane, amplitudes doubled.
  const double a = std::numbers::pi / 6;
  Principal t{2.0, 4.0, Vec3(std::cos(a), std::sin(a), 0), Vec3(-std::sin(a), std::cos(a), 0)};
  const double expected = (a / (std::numbers::pi / 2)) * (1.0 / (3.0 + 0.1)) + (a / (std::numbers::pi / 2)) * (2.0 / (6.0 + 0.1));
  EXPECT_NEAR(local_tensor_distance(r, t, 0.1), expected, 1e-15);
  EXPECT_NEAR(line_angle(Vec3::UnitX(), -Vec3::UnitX()), 0.0, 1e-15);
  EXPECT_NEAR(line_angle(Vec3::UnitX(), Vec3(1, 1, 0)), std::numbers::pi / 4, 1e-15);
}

TEST(TensorDistance, LocalDistancesInBlocksAreEquationTwoVertexByVertex) {
  // Random tensors on a mesh, random matches (corners with zero weight,
  // inactive and unmatched vertices among them): eq. 2 computed in blocks of
  // pairs must be eq. 3 weighted vertex by vertex, bit for bit.
  const Mesh m = test::torus(1.0, 0.3, 30, 20);
  const std::size_t nv = m.points.size();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  auto field = [&] {
    CurvatureField f;
    f.kmin.resize(nv), f.kmax.resize(nv), f.dmin.resize(nv), f.dmax.resize(nv), f.ball_size.assign(nv, 1);
    for (std::size_t v = 0; v < nv; ++v) {
      f.kmin[v] = u(rng), f.kmax[v] = f.kmin[v] + u(rng);
      const Vec3 a = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      f.dmin[v] = a, f.dmax[v] = a.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
    }
    return f;
  };
  const CurvatureField ref = field(), dist = field();
  std::vector<SurfacePoint> matches(nv);
  std::vector<double> weight(nv);
  std::vector<std::uint8_t> active(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    double b[3] = {u(rng), u(rng) < 0.3 ? 0.0 : u(rng), u(rng) < 0.3 ? 0.0 : u(rng)};
    const double sum = b[0] + b[1] + b[2];
    matches[i] = {static_cast<Index>(rng() % m.triangles.size()), {b[0] / sum, b[1] / sum, b[2] / sum},
                  u(rng) < 0.05 ? std::numeric_limits<double>::infinity() : u(rng)};
    weight[i] = 0.1 + u(rng);
    active[i] = u(rng) < 0.9;
  }
  const std::vector<double> got = local_perceptual_distances(m, ref, dist, matches, weight, 0.05, active);
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < nv; ++i) {
    double want = 0;
    if (active[i] && std::isfinite(matches[i].distance)) {
      const Triangle& t = m.triangles[matches[i].face];
      for (int k = 0; k < 3; ++k)
        if (matches[i].bary[k] != 0)
          want += matches[i].bary[k] *
                  local_tensor_distance(principal_at(ref, static_cast<Index>(i)), principal_at(dist, t[k]), 0.05);
      want *= weight[i];
    }
    ASSERT_EQ(got[i], want) << "vertex " << i;
    nonzero += want != 0;
  }
  EXPECT_GT(nonzero, nv / 2);
}
