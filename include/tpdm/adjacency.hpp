// Mesh connectivity, built once in flat arrays (compressed rows).
//
// Edges are the unordered vertex pairs that triangles use. An edge is
// "interior" when exactly two triangles use it in opposite directions; a
// border edge (one triangle), a non-manifold edge (three or more) and an edge
// between two triangles of opposite orientation have no dihedral angle.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tpdm/detail/first_touch.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

inline constexpr Index kNoFace = static_cast<Index>(-1);

enum class EdgeKind : std::uint8_t { interior, border, non_manifold, inconsistent };

struct Adjacency {
  // Edge e joins edge_vertices[e][0] < edge_vertices[e][1]. For interior and
  // border edges, edge_faces[e][0] is the triangle that runs from the smaller
  // to the larger vertex and edge_faces[e][1] the one that runs back (kNoFace
  // where there is none); for the other kinds, two of their triangles.
  FirstTouchVector<std::array<Index, 2>> edge_vertices;
  FirstTouchVector<std::array<Index, 2>> edge_faces;
  FirstTouchVector<EdgeKind> edge_kind;

  // Vertex v's neighbours are ring_vertex[ring_offset[v] .. ring_offset[v+1]),
  // in increasing order, joined by the edges ring_edge[...] (same positions).
  FirstTouchVector<Index> ring_offset, ring_vertex, ring_edge;

  // Triangles around vertex v: face_offset[v] .. face_offset[v+1] in face_index.
  FirstTouchVector<Index> face_offset, face_index;

  std::size_t edge_count() const { return edge_vertices.size(); }
  std::span<const Index> neighbours(Index v) const {
    return {ring_vertex.data() + ring_offset[v], ring_vertex.data() + ring_offset[v + 1]};
  }
  std::span<const Index> neighbour_edges(Index v) const {
    return {ring_edge.data() + ring_offset[v], ring_edge.data() + ring_offset[v + 1]};
  }
  std::span<const Index> faces(Index v) const {
    return {face_index.data() + face_offset[v], face_index.data() + face_offset[v + 1]};
  }
};

// Linear in the mesh size and parallel: each thread fills the entries of its
// own vertex range (the same arrays, in the same order, for any thread
// count); a vertex's edges come from the half-edges of its own triangles.
Adjacency build_adjacency(const Mesh& mesh);

// Whether a and b have the same vertex count and the same triangles, in the
// same order: then one's adjacency is the other's (noise, quantization,
// smoothing and watermarking keep the connectivity).
bool same_connectivity(const Mesh& a, const Mesh& b);

// Counts of edge kinds, for warnings.
struct EdgeCounts {
  std::size_t interior = 0, border = 0, non_manifold = 0, inconsistent = 0;
};
EdgeCounts count_edges(const Adjacency& adjacency);

}  // namespace tpdm
