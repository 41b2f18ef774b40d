// Connectivity: edges, kinds, rings.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/parallel.hpp"

using namespace tpdm;

TEST(Adjacency, ClosedMeshHasOnlyInteriorEdges) {
  const Mesh m = test::icosphere(1.0, 2);
  const Adjacency adj = build_adjacency(m);
  const EdgeCounts c = count_edges(adj);
  EXPECT_EQ(c.interior, 3 * m.triangles.size() / 2);
  EXPECT_EQ(c.border + c.non_manifold + c.inconsistent, 0u);
  EXPECT_EQ(m.points.size() - adj.edge_count() + m.triangles.size(), 2u);  // Euler characteristic
  for (Index v = 0; v < m.points.size(); ++v) EXPECT_EQ(adj.neighbours(v).size(), adj.faces(v).size());
}

TEST(Adjacency, InteriorEdgeFacesAreOrderedByDirection) {
  const Mesh m = test::tetrahedron();
  const Adjacency adj = build_adjacency(m);
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    ASSERT_EQ(adj.edge_kind[e], EdgeKind::interior);
    const auto [a, b] = adj.edge_vertices[e];
    const Triangle& t = m.triangles[adj.edge_faces[e][0]];
    bool forward = false;
    for (int k = 0; k < 3; ++k) forward |= t[k] == a && t[(k + 1) % 3] == b;
    EXPECT_TRUE(forward) << "edge " << a << "-" << b;
  }
}

TEST(Adjacency, BordersNonManifoldAndInconsistentEdges) {
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  // Three triangles on edge 0-1 (non-manifold), one more glued with the wrong orientation to 0-2.
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {2, 0, 5}};
  const Adjacency adj = build_adjacency(m);
  const EdgeCounts c = count_edges(adj);
  EXPECT_EQ(c.non_manifold, 1u);
  EXPECT_EQ(c.inconsistent, 1u);
  EXPECT_EQ(c.interior, 0u);
  EXPECT_EQ(c.border, adj.edge_count() - 2);
}

TEST(Adjacency, BorderEdgeFaceSitsInTheSlotOfItsDirection) {
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Adjacency adj = build_adjacency(m);
  std::size_t borders = 0;
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    const auto [a, b] = adj.edge_vertices[e];
    for (int slot = 0; slot < 2; ++slot) {
      const Index f = adj.edge_faces[e][slot];
      if (f == kNoFace) continue;
      const Triangle& t = m.triangles[f];
      // Slot 0 runs a -> b, slot 1 runs b -> a.
      const Index from = slot == 0 ? a : b, to = slot == 0 ? b : a;
      bool runs = false;
      for (int k = 0; k < 3; ++k) runs |= t[k] == from && t[(k + 1) % 3] == to;
      EXPECT_TRUE(runs) << "edge " << a << "-" << b << " slot " << slot;
    }
    if (adj.edge_kind[e] == EdgeKind::border) {
      ++borders;
      EXPECT_NE(adj.edge_faces[e][0] == kNoFace, adj.edge_faces[e][1] == kNoFace);
    }
  }
  EXPECT_EQ(borders, 4u);
}

TEST(Adjacency, SameConnectivityMeansTheSameTrianglesAndVertexCount) {
  const Mesh a = tpdm::test::torus(3.0, 1.0, 24, 8);
  Mesh moved = a;
  for (Vec3& p : moved.points) p *= 1.01;  // positions do not matter
  EXPECT_TRUE(same_connectivity(a, moved));
  EXPECT_TRUE(same_connectivity(Mesh{}, Mesh{}));
  Mesh extra = a;
  extra.points.emplace_back(0, 0, 0);  // one more (unreferenced) vertex
  EXPECT_FALSE(same_connectivity(a, extra));
  Mesh rotated = a;
  std::rotate(rotated.triangles[5].begin(), rotated.triangles[5].begin() + 1, rotated.triangles[5].end());
  EXPECT_FALSE(same_connectivity(a, rotated));  // the same triangle, written from another corner
  Mesh fewer = a;
  fewer.triangles.pop_back();
  EXPECT_FALSE(same_connectivity(a, fewer));
}

namespace {

// The connectivity written out from its definition (adjacency.hpp), one
// container at a time.
struct Direct {
  std::vector<std::array<Index, 2>> edge_vertices, edge_faces;
  std::vector<EdgeKind> edge_kind;
  std::vector<std::vector<std::pair<Index, Index>>> ring;  // (neighbour, edge), in edge order
  std::vector<std::vector<Index>> faces;                   // in triangle order, once per corner
};

Direct direct_connectivity(const Mesh& m) {
  Direct d;
  std::map<std::array<Index, 2>, std::vector<std::pair<Index, bool>>> uses;  // (face, runs smaller -> larger)
  d.faces.resize(m.points.size());
  for (Index f = 0; f < m.triangles.size(); ++f) {
    const Triangle& t = m.triangles[f];
    for (int k = 0; k < 3; ++k) {
      d.faces[t[k]].push_back(f);
      const Index a = t[k], b = t[(k + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  }
  d.ring.resize(m.points.size());
  for (auto& [edge, u] : uses) {
    std::sort(u.begin(), u.end());
    const Index e = static_cast<Index>(d.edge_vertices.size());
    d.edge_vertices.push_back(edge);
    std::array<Index, 2> faces{kNoFace, kNoFace};
    EdgeKind kind = EdgeKind::border;
    if (u.size() == 1) faces[u[0].second ? 0 : 1] = u[0].first;
    else if (u.size() == 2 && u[0].second != u[1].second) {
      kind = EdgeKind::interior;
      faces = u[0].second ? std::array<Index, 2>{u[0].first, u[1].first} : std::array<Index, 2>{u[1].first, u[0].first};
    } else if (u.size() == 2) {
      kind = EdgeKind::inconsistent;
      faces = {u[0].first, u[1].first};
    } else {
      kind = EdgeKind::non_manifold;
      faces = {u[0].first, kNoFace};
    }
    d.edge_faces.push_back(faces);
    d.edge_kind.push_back(kind);
    d.ring[edge[0]].push_back({edge[1], e});
    d.ring[edge[1]].push_back({edge[0], e});
  }
  return d;
}

void expect_connectivity(const Adjacency& adj, const Direct& d, const std::string& what) {
  ASSERT_EQ(adj.edge_count(), d.edge_vertices.size()) << what;
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    EXPECT_EQ(adj.edge_vertices[e], d.edge_vertices[e]) << what << " edge " << e;
    EXPECT_EQ(adj.edge_faces[e], d.edge_faces[e]) << what << " edge " << e;
    EXPECT_EQ(adj.edge_kind[e], d.edge_kind[e]) << what << " edge " << e;
  }
  for (Index v = 0; v < d.ring.size(); ++v) {
    std::vector<std::pair<Index, Index>> ring;
    for (std::size_t k = 0; k < adj.neighbours(v).size(); ++k) ring.push_back({adj.neighbours(v)[k], adj.neighbour_edges(v)[k]});
    EXPECT_EQ(ring, d.ring[v]) << what << " vertex " << v;
    const auto faces = adj.faces(v);
    EXPECT_EQ(std::vector<Index>(faces.begin(), faces.end()), d.faces[v]) << what << " vertex " << v;
  }
}

}  // namespace

// Random triangle soups (repeated corners, edges of one to many triangles,
// both orientations, unreferenced vertices), built by 1, 2 and 3 threads.
TEST(Adjacency, IsItsDefinitionWhateverTheThreadCount) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    Mesh m;
    const Index nv = 4 + rng() % 40;
    m.points.assign(nv, Vec3::Zero());
    const int nf = 1 + static_cast<int>(rng() % 120);
    for (int f = 0; f < nf; ++f) {
      Triangle t{static_cast<Index>(rng() % nv), static_cast<Index>(rng() % nv), static_cast<Index>(rng() % nv)};
      if (trial % 2 == 0) t[1] = t[0] == t[2] ? t[1] : (t[0] + 1) % nv;  // more shared edges
      m.triangles.push_back(t);
    }
    const Direct d = direct_connectivity(m);
    for (int threads : {1, 2, 3}) {
      set_thread_count(threads);
      expect_connectivity(build_adjacency(m), d, "trial " + std::to_string(trial) + ", " + std::to_string(threads) + " threads");
    }
  }
  set_thread_count(0);
  const Mesh torus = tpdm::test::torus(3.0, 1.0, 40, 16);
  expect_connectivity(build_adjacency(torus), direct_connectivity(torus), "torus");
}

TEST(Adjacency, RingsAreSortedAndAHubCostsNLogN) {
  // A fan of 50,000 triangles around vertex 0, given in shuffled order: the
  // hub's half-edges are sorted (not insertion-sorted), its ring is in
  // increasing order, as every ring is (the ball walk's lookups rely on it).
  Mesh m;
  const Index n = 50000;
  m.points.emplace_back(0, 0, 0);
  for (Index i = 0; i < n; ++i) m.points.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0);
  for (Index i = 0; i < n; ++i) m.triangles.push_back({0, 1 + i, 1 + (i + 1) % n});
  std::shuffle(m.triangles.begin(), m.triangles.end(), std::mt19937(3));
  const Adjacency adj = build_adjacency(m);
  EXPECT_EQ(adj.neighbours(0).size(), n);
  for (Index v = 0; v <= n; ++v) {
    const auto ring = adj.neighbours(v);
    ASSERT_TRUE(std::is_sorted(ring.begin(), ring.end())) << v;
    ASSERT_EQ(std::adjacent_find(ring.begin(), ring.end()), ring.end()) << v;
  }
  EXPECT_EQ(count_edges(adj).interior, std::size_t{n});  // the spokes; the rim is border
  EXPECT_EQ(count_edges(adj).border, std::size_t{n});
}