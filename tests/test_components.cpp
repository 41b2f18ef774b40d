// Touching components, Sec. 4.1 (src/components.cpp).
#include <gtest/gtest.h>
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

namespace {

const Mesh& bimba() {
  static const Mesh m = read_mesh(TPDM_REPO_DATA "/bimba.off");
  return m;
}

Mesh noisy(const Mesh& m, double amplitude, Region region = Region::all, std::uint64_t seed = 3) {
  NoiseOptions o;
  o.amplitude = amplitude;
  o.region = region;
  o.seed = seed;
  return add_noise(m, o);
}

Mesh transformed(const Mesh& m, const Eigen::Affine3d& t) {
  Mesh out = m;
  for (Vec3& p : out.points) p = t * p;
  return out;
}

// New vertex order and face order (and rotated corners), same surface.
Mesh permuted(const Mesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Index> perm(m.points.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);  // old -> new
  Mesh out;
  out.points.resize(m.points.size());
  for (std::size_t v = 0; v < m.points.size(); ++v) out.points[perm[v]] = m.points[v];
  for (const Triangle& t : m.triangles) {
    const int r = static_cast<int>(rng() % 3);
    out.triangles.push_back({perm[t[r]], perm[t[(r + 1) % 3]], perm[t[(r + 2) % 3]]});
  }
  std::shuffle(out.triangles.begin(), out.triangles.end(), rng);
  return out;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST(Components, ComponentsAreCountedOverTheVerticesInUse) {
  Mesh two = test::icosphere(1.0, 1);
  const Index n = static_cast<Index>(two.points.size());
  const std::size_t nt = two.triangles.size();
  for (Index v = 0; v < n; ++v) two.points.push_back(two.points[v] + Vec3(3, 0, 0));
  for (std::size_t f = 0; f < nt; ++f) {
    const Triangle t = two.triangles[f];
    two.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  }
  two.points.push_back(Vec3(9, 9, 9));  // unreferenced: not a component
  const Adjacency adj = build_adjacency(two);
  EXPECT_EQ(component_count(adj, referenced_vertices(two)), 2u);
  const Mesh one = test::icosphere(1.0, 1);
  EXPECT_EQ(component_count(build_adjacency(one), referenced_vertices(one)), 1u);
}
