#include "tpdm/adjacency.hpp"

#include <algorithm>
#include <cstring>

namespace tpdm {

namespace {

struct HalfEdge {
  Index other;  // larger endpoint
  Index face;
  bool forward;  // the triangle runs from the smaller to the larger endpoint
};

}  // namespace

Adjacency build_adjacency(const Mesh& mesh) {
  const std::size_t nv = mesh.points.size();
  const std::size_t nf = mesh.triangles.size();
  Adjacency adj;

  // Triangles around each vertex.
  adj.face_offset.assign(nv + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) ++adj.face_offset[v + 1];
  for (std::size_t v = 0; v < nv; ++v) adj.face_offset[v + 1] += adj.face_offset[v];
  adj.face_index.resize(3 * nf);
  {
    std::vector<Index> fill(adj.face_offset.begin(), adj.face_offset.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      for (Index v : mesh.triangles[f]) adj.face_index[fill[v]++] = static_cast<Index>(f);
  }

  // Half-edges bucketed by their smaller endpoint, then sorted inside each bucket.
  std::vector<Index> bucket(nv + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++bucket[std::min(t[k], t[(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) bucket[v + 1] += bucket[v];
  std::vector<HalfEdge> half(3 * nf);
  {
    std::vector<Index> fill(bucket.begin(), bucket.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      const Triangle& t = mesh.triangles[f];
      for (int k = 0; k < 3; ++k) {
        const Index a = t[k], b = t[(k + 1) % 3];
        half[fill[std::min(a, b)]++] = {std::max(a, b), static_cast<Index>(f), a < b};
      }
    }
  }
  adj.edge_vertices.reserve(3 * nf / 2 + 16);
  adj.edge_faces.reserve(3 * nf / 2 + 16);
  adj.edge_kind.reserve(3 * nf / 2 + 16);
  for (std::size_t v = 0; v < nv; ++v) {
    auto first = half.begin() + bucket[v];
    auto last = half.begin() + bucket[v + 1];
    std::sort(first, last, [](const HalfEdge& x, const HalfEdge& y) {
      return x.other != y.other ? x.other < y.other : x.face < y.face;
    });
    for (auto it = first; it != last;) {
      auto end = it;
      while (end != last && end->other == it->other) ++end;
      const std::size_t n = static_cast<std::size_t>(end - it);
      // A border edge's triangle sits in the slot of its direction.
      std::array<Index, 2> faces = it->forward ? std::array<Index, 2>{it->face, kNoFace}
                                               : std::array<Index, 2>{kNoFace, it->face};
      EdgeKind kind = EdgeKind::border;
      if (n == 2) {
        if (it->forward != (it + 1)->forward) {
          kind = EdgeKind::interior;
          faces = it->forward ? std::array<Index, 2>{it->face, (it + 1)->face}
                              : std::array<Index, 2>{(it + 1)->face, it->face};
        } else {
          kind = EdgeKind::inconsistent;
          faces = {it->face, (it + 1)->face};
        }
      } else if (n > 2) {
        kind = EdgeKind::non_manifold;
        faces = {it->face, kNoFace};
      }
      adj.edge_vertices.push_back({static_cast<Index>(v), it->other});
      adj.edge_faces.push_back(faces);
      adj.edge_kind.push_back(kind);
      it = end;
    }
  }

  // Vertex rings from the edges.
  adj.ring_offset.assign(nv + 1, 0);
  for (const auto& e : adj.edge_vertices) {
    ++adj.ring_offset[e[0] + 1];
    ++adj.ring_offset[e[1] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) adj.ring_offset[v + 1] += adj.ring_offset[v];
  adj.ring_vertex.resize(adj.ring_offset[nv]);
  adj.ring_edge.resize(adj.ring_offset[nv]);
  {
    std::vector<Index> fill(adj.ring_offset.begin(), adj.ring_offset.end() - 1);
    for (std::size_t e = 0; e < adj.edge_vertices.size(); ++e) {
      const auto [a, b] = adj.edge_vertices[e];
      adj.ring_vertex[fill[a]] = b;
      adj.ring_edge[fill[a]++] = static_cast<Index>(e);
      adj.ring_vertex[fill[b]] = a;
      adj.ring_edge[fill[b]++] = static_cast<Index>(e);
    }
  }
  return adj;
}

bool same_connectivity(const Mesh& a, const Mesh& b) {
  return a.points.size() == b.points.size() && a.triangles.size() == b.triangles.size() &&
         (a.triangles.empty() ||
          std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * sizeof(Triangle)) == 0);
}

EdgeCounts count_edges(const Adjacency& adjacency) {
  EdgeCounts c;
  for (EdgeKind k : adjacency.edge_kind) {
    switch (k) {
      case EdgeKind::interior: ++c.interior; break;
      case EdgeKind::border: ++c.border; break;
      case EdgeKind::non_manifold: ++c.non_manifold; break;
      case EdgeKind::inconsistent: ++c.inconsistent; break;
    }
  }
  return c;
}

}  // namespace tpdm
