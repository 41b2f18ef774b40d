// Distortions and the two applications of Section 4.2.
#include <gtest/gtest.h>

#include <set>

#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/applications.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;

namespace {

const Mesh& bimba() {
  static const Mesh m = read_mesh(TPDM_REPO_DATA "/bimba.off");
  return m;
}

}  // namespace

TEST(Distortion, NoiseIsReproducibleAndBounded) {
  const Mesh& m = bimba();
  const double d = bounding_box(m).diagonal();
  for (NoiseDirection dir : {NoiseDirection::normal, NoiseDirection::random, NoiseDirection::xyz}) {
    NoiseOptions o;
    o.amplitude = 0.003;
    o.direction = dir;
    o.seed = 42;
    const Mesh a = add_noise(m, o), b = add_noise(m, o);
    EXPECT_EQ(a.points, b.points);
    o.seed = 43;
    EXPECT_NE(add_noise(m, o).points, a.points);
    double largest = 0;
    for (std::size_t v = 0; v < m.points.size(); ++v) {
      const Vec3 delta = a.points[v] - m.points[v];
      // Normal and random: |u| A d along a unit vector; xyz: each coordinate within A d.
      const double bound = dir == NoiseDirection::xyz ? o.amplitude * d * std::sqrt(3.0) : o.amplitude * d;
      ASSERT_LE(delta.norm(), bound * (1 + 1e-12));
      if (dir == NoiseDirection::xyz) ASSERT_LE(delta.cwiseAbs().maxCoeff(), o.amplitude * d * (1 + 1e-12));
      largest = std::max(largest, delta.norm());
    }
    EXPECT_GT(largest, 0.5 * o.amplitude * d);  // the bound is approached
  }
}

TEST(Distortion, CentroidScaleUsesTheMeanDistanceToTheCentroid) {
  const Mesh m = test::icosphere(2.0, 3);
  NoiseOptions o;
  o.amplitude = 0.01;
  o.scale = NoiseScale::centroid;
  const Mesh a = add_noise(m, o);
  for (std::size_t v = 0; v < m.points.size(); ++v) ASSERT_LE((a.points[v] - m.points[v]).norm(), 0.02 * (1 + 1e-9));
}

TEST(Distortion, RegionsSplitTheVerticesByRoughness) {
  const Mesh& m = bimba();
  const auto smooth = select_region(m, Region::smooth);
  const auto rough = select_region(m, Region::rough);
  const std::vector<double> r = vertex_roughness(m, 0.005, kRegionSmoothing);
  std::size_t ns = 0, nr = 0;
  double ms = 0, mr = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    ASSERT_FALSE(smooth[v] && rough[v]);
    if (smooth[v]) ++ns, ms += r[v];
    if (rough[v]) ++nr, mr += r[v];
  }
  EXPECT_EQ(ns, m.points.size() / 2);
  EXPECT_EQ(nr, m.points.size() / 2);
  EXPECT_LT(ms / ns, mr / nr);
  // Noise restricted to a region moves only that region.
  NoiseOptions o;
  o.amplitude = 0.002;
  o.region = Region::smooth;
  const Mesh a = add_noise(m, o);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (!smooth[v]) ASSERT_EQ(a.points[v], m.points[v]);
}

TEST(Distortion, TaubinSmoothingRemovesNoiseAndRespectsTheRegion) {
  const Mesh m = test::icosphere(1.0, 4);
  NoiseOptions o;
  o.amplitude = 0.005;
  const Mesh noisy = add_noise(m, o);
  auto radial_error = [](const Mesh& x) {
    double s = 0;
    for (const Vec3& p : x.points) s += std::abs(p.norm() - 1.0);
    return s / static_cast<double>(x.points.size());
  };
  TaubinOptions t;
  t.iterations = 10;
  EXPECT_LT(radial_error(taubin_smooth(noisy, t)), 0.5 * radial_error(noisy));
  // Taubin's mu step keeps the size: no shrinking of the clean sphere.
  EXPECT_LT(radial_error(taubin_smooth(m, t)), 0.01);
  t.region = Region::rough;
  const auto rough = select_region(noisy, Region::rough);
  const Mesh partial = taubin_smooth(noisy, t);
  for (std::size_t v = 0; v < m.points.size(); ++v)
    if (!rough[v]) ASSERT_EQ(partial.points[v], noisy.points[v]);
}

TEST(Distortion, QuantizationLevelsAndError) {
  const Mesh& m = bimba();
  const BoundingBox box = bounding_box(m);
  for (int q : {4, 8, 11}) {
    for (QuantizeGrid grid : {QuantizeGrid::per_axis, QuantizeGrid::cube}) {
      const Mesh out = quantize(m, q, grid);
      Vec3 step = (box.max - box.min) / std::ldexp(1.0, q);
      if (grid == QuantizeGrid::cube) step = Vec3::Constant(step.maxCoeff());
      for (int k = 0; k < 3; ++k) {
        std::set<double> values;
        for (std::size_t v = 0; v < m.points.size(); ++v) {
          values.insert(out.points[v][k]);
          ASSERT_LE(std::abs(out.points[v][k] - m.points[v][k]), 0.5 * step[k] * (1 + 1e-9));
        }
        EXPECT_LE(values.size(), (std::size_t{1} << q) + 1) << "axis " << k;
      }
    }
  }
}

TEST(Distortion, SimplificationReachesTheRatioAndKeepsAValidMesh) {
  const Mesh& m = bimba();
  for (double ratio : {0.5, 0.2}) {
    const Mesh s = simplify(m, ratio);
    EXPECT_NEAR(static_cast<double>(s.triangles.size()) / m.triangles.size(), ratio, 0.05 * ratio);
    const auto used = referenced_vertices(s);
    for (auto u : used) EXPECT_TRUE(u);
    for (const Triangle& t : s.triangles) {
      for (Index v : t) ASSERT_LT(v, s.points.size());
      ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    }
    const EdgeCounts c = count_edges(build_adjacency(s));
    EXPECT_EQ(c.border, 0u);  // Bimba is closed and stays closed
    EXPECT_EQ(c.non_manifold, 0u);
  }
}