// The mesh type and its per-vertex quantities (src/mesh.cpp, src/weld.cpp).
#include <gtest/gtest.h>
#include <algorithm>
#include <map>
#include <random>
#include <vector>
#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/parallel.hpp"
#include <cmath>
#include <numbers>
#include "ball_walk.hpp"
#include "tpdm/curvature_tensor.hpp"
#include <csignal>
#include <fstream>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>
#include <sys/stat.h>
#include "tpdm/compare.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using tpdm::test::cylinder;
using tpdm::test::hemisphere;
using tpdm::test::icosphere;
using tpdm::test::torus;
using tpdm::test::TempDir;

TEST(Mesh, VertexNormalsFromTheConnectivityAreTheScatteredOnes) {
  // Computed per vertex in parallel, they must be the scatter's bits.
  for (const Mesh& m : {torus(3.0, 1.0, 60, 20), hemisphere(1.0, 12, 40)}) {
    const Adjacency adj = build_adjacency(m);
    const std::vector<Vec3> expected = vertex_normals(m), got = vertex_normals(m, adj);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t v = 0; v < expected.size(); ++v) {
      EXPECT_EQ(got[v], expected[v]) << v;
      EXPECT_EQ(vertex_normal(m, adj, static_cast<Index>(v)), expected[v]) << v;
    }
  }
}

TEST(Mesh, VertexAreasFromTheConnectivityAreTheScatteredOnes) {
  // Per vertex in parallel from its triangles: vertex_areas(mesh)'s bits,
  // with an unreferenced vertex (zero) and a border.
  Mesh m = tpdm::test::hemisphere(1.0, 12, 40);
  m.points.emplace_back(5, 5, 5);
  const std::vector<double> scattered = vertex_areas(m);
  const std::vector<double> gathered = vertex_areas(m, build_adjacency(m));
  ASSERT_EQ(gathered.size(), scattered.size());
  for (std::size_t v = 0; v < scattered.size(); ++v) EXPECT_EQ(gathered[v], scattered[v]) << v;
  EXPECT_EQ(gathered.back(), 0.0);
}

TEST(Mesh, DegeneracyIsScaleFree) {
  for (const double scale : {1e-300, 1e-100, 1.0, 1e100, 1e300}) {
    Mesh m;
    m.points = {{0, 0, 0}, {scale, 0, 0}, {0, scale, 0}, {2 * scale, 1e-14 * scale, 0}};
    EXPECT_FALSE(is_degenerate(m, {0, 1, 2})) << scale;
    EXPECT_TRUE(is_degenerate(m, {0, 1, 3})) << scale;  // a sliver at any scale
  }
  Mesh far;
  far.points = {{-1.5e308, 0, 0}, {1.5e308, 0, 0}, {0, 1e308, 0}};
  EXPECT_FALSE(is_degenerate(far, {0, 1, 2}));
}

TEST(Mesh, PrincipalBoxIsTheSameInAnyVertexOrder) {
  // A torus and a sphere have equal eigenvalues in their covariance: axes
  // found from a rounded sum would turn with the order of its terms, and the
  // box with them (1.4e-4 of the diagonal on a torus of 1M vertices). The
  // same bits in any vertex order and on one and two threads.
  const Mesh shapes[] = {torus(1.0, 0.4, 90, 40), icosphere(1.0, 4), cylinder(1.0, 2.0, 64, 16)};
  for (const Mesh& m : shapes) {
    const double d = box_diagonal(m);
    ASSERT_GT(d, 0);
    EXPECT_NEAR(d, bounding_box(m).diagonal(), 0.05 * d);  // a box of the shape, not of anything
    for (std::uint64_t seed : {1, 2, 3}) {
      std::vector<Index> perm(m.points.size()), to_new(m.points.size());
      for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = static_cast<Index>(k);
      std::shuffle(perm.begin(), perm.end(), std::mt19937_64(seed));
      Mesh s;
      for (std::size_t k = 0; k < perm.size(); ++k) s.points.push_back(m.points[perm[k]]), to_new[perm[k]] = Index(k);
      for (const Triangle& t : m.triangles) s.triangles.push_back({to_new[t[0]], to_new[t[1]], to_new[t[2]]});
      set_thread_count(1);
      const double one = box_diagonal(s);
      set_thread_count(2);
      const double two = box_diagonal(s);
      set_thread_count(0);
      EXPECT_EQ(one, d) << seed;
      EXPECT_EQ(two, d) << seed;
    }
  }
}
