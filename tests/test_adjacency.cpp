// Connectivity: edges, kinds, rings.
#include <gtest/gtest.h>

#include <algorithm>

#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/adjacency.hpp"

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
