// Roughness weights of Section 3.3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <numbers>

#include "surfaces.hpp"
#include "tpdm/io.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/roughness.hpp"
#include "tpdm/statistics.hpp"

using namespace tpdm;

TEST(Roughness, AxialCircularStdTreatsDirectionsAsLines) {
  // Opposite vectors are the same line: no spread.
  const double a = 0.3;
  const double c = std::cos(2 * a) + std::cos(2 * (a + std::numbers::pi));
  const double s = std::sin(2 * a) + std::sin(2 * (a + std::numbers::pi));
  EXPECT_NEAR(axial_circular_std(c, s, 2), 0.0, 1e-7);
  // Two lines at +-alpha: R = cos(2 alpha), std = sqrt(-2 ln R) / 2.
  const double alpha = 0.2;
  EXPECT_NEAR(axial_circular_std(2 * std::cos(2 * alpha), 0, 2), 0.5 * std::sqrt(-2 * std::log(std::cos(2 * alpha))),
              1e-14);
  EXPECT_EQ(axial_circular_std(0, 0, 0), 0.0);
  // Lines spread uniformly: R = 0 is clamped, the spread is large but finite.
  EXPECT_GT(axial_circular_std(0, 0, 4), 2.0);
  EXPECT_TRUE(std::isfinite(axial_circular_std(0, 0, 4)));
}

TEST(Roughness, LinearMapFromPercentiles) {
  std::vector<double> r(101);
  for (int i = 0; i <= 100; ++i) r[i] = i;
  RoughnessOptions o;
  const std::vector<double> w = roughness_to_weight(r, {}, o);
  EXPECT_DOUBLE_EQ(w[0], 1.0);   // below the 5th percentile: clamped
  EXPECT_DOUBLE_EQ(w[5], 1.0);
  EXPECT_DOUBLE_EQ(w[50], 0.55);
  EXPECT_DOUBLE_EQ(w[95], 0.1);
  EXPECT_DOUBLE_EQ(w[100], 0.1);
  const std::vector<double> flat(10, 3.0);
  for (double x : roughness_to_weight(flat, {}, o)) EXPECT_EQ(x, 1.0);  // degenerate range
}

TEST(Roughness, AnisotropyOfEquationFive) {
  EXPECT_DOUBLE_EQ(anisotropy(1, 3, 0), 0.5);
  EXPECT_DOUBLE_EQ(anisotropy(0, 2, 2), 0.5);
  EXPECT_EQ(anisotropy(0, 0, 0), 0.0);
}

TEST(Roughness, CotangentWeightsOfAnEquilateralPatch) {
  // Every angle is 60 degrees: interior edges weigh cot 60 = 1/sqrt 3, border edges half of it.
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(0.75), 0}, {1.5, std::sqrt(0.75), 0}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  const Adjacency adj = build_adjacency(m);
  const std::vector<double> w = cotangent_weights(m, adj);
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    const double expected = (adj.edge_kind[e] == EdgeKind::interior ? 1.0 : 0.5) / std::sqrt(3.0);
    EXPECT_NEAR(w[e], expected, 1e-15);
  }
}

TEST(Roughness, CotangentWeightsAreTheirDefinitionOnDefectiveMeshes) {
  // Over every triangle that holds both ends, in triangle order: the same
  // bits, with a fin (non-manifold edge), a flipped triangle and a fan hub.
  Mesh m = test::icosphere(1.0, 2);
  const Index fin = static_cast<Index>(m.points.size());
  m.points.emplace_back(0.2, 0.3, 1.5);
  const Triangle t0 = m.triangles[0];
  m.triangles.push_back({t0[0], t0[1], fin});
  std::swap(m.triangles[5][0], m.triangles[5][1]);
  const Index hub = static_cast<Index>(m.points.size());
  m.points.emplace_back(3, 0, 0);
  for (Index i = 0; i < 300; ++i) {
    m.points.emplace_back(3 + std::cos(i / 47.0), std::sin(i / 47.0), 0.1 * i);
    if (i > 0) m.triangles.push_back({hub, hub + i, hub + i + 1});
  }
  const Adjacency adj = build_adjacency(m);
  const std::vector<double> w = cotangent_weights(m, adj);
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    const auto [a, b] = adj.edge_vertices[e];
    double sum = 0;
    for (const Triangle& t : m.triangles) {
      Index c = a;
      bool has_a = false, has_b = false;
      for (Index x : t) {
        has_a |= x == a;
        has_b |= x == b;
        if (x != a && x != b) c = x;
      }
      if (!has_a || !has_b) continue;
      const Vec3 u = m.points[a] - m.points[c], v = m.points[b] - m.points[c];
      const double cross = u.cross(v).norm();
      if (cross > 0) sum += 0.5 * u.dot(v) / cross;
    }
    EXPECT_EQ(w[e], std::max(sum, 0.0)) << "edge " << a << "-" << b;
  }
  EXPECT_GT(count_edges(adj).non_manifold, 0u);
  EXPECT_GT(count_edges(adj).inconsistent, 0u);
}

TEST(Roughness, SphereIsSmoothAndIsotropic) {
  const Mesh m = test::icosphere(1.0, 4);
  const Adjacency adj = build_adjacency(m);
  const CurvatureField f = curvature_tensors(m, adj, 0.2);
  RoughnessOptions o;
  o.epsilon = 0.05;
  const RoughnessWeights r = roughness_weights(m, adj, f, o);
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    EXPECT_LT(r.anisotropy[v], 0.5);
    EXPECT_EQ(r.rw_gamma[v], 1.0);
    EXPECT_LT(r.curvature_roughness[v], 0.05);
  }
}

TEST(Roughness, WeightsOnBimbaSpanTheRangeAndFollowRoughness) {
  const Mesh m = read_mesh(TPDM_REPO_DATA "/bimba.off");
  const Adjacency adj = build_adjacency(m);
  const CurvatureField f = curvature_tensors(m, adj, 0.005 * bounding_box(m).diagonal());
  RoughnessOptions o;
  o.epsilon = 0.05;
  const RoughnessWeights r = roughness_weights(m, adj, f, o);
  std::size_t top = 0, bottom = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    ASSERT_GE(r.rw_kappa[v], 0.1);
    ASSERT_LE(r.rw_kappa[v], 1.0);
    ASSERT_GE(r.rw_gamma[v], 0.1);
    ASSERT_LE(r.rw_gamma[v], 1.0);
    top += r.rw_kappa[v] == 1.0;
    bottom += r.rw_kappa[v] == 0.1;
    if (r.anisotropy[v] < 0.5) EXPECT_EQ(r.rw_gamma[v], 1.0);
  }
  // About 5% of the vertices on each clamped end.
  EXPECT_NEAR(static_cast<double>(top) / m.points.size(), 0.05, 0.01);
  EXPECT_NEAR(static_cast<double>(bottom) / m.points.size(), 0.05, 0.01);
  // Rougher -> smaller weight: the map is decreasing.
  for (std::size_t a = 0; a < m.points.size(); a += 101)
    for (std::size_t b = 0; b < m.points.size(); b += 103)
      if (r.curvature_roughness[a] < r.curvature_roughness[b]) EXPECT_GE(r.rw_kappa[a], r.rw_kappa[b]);
}