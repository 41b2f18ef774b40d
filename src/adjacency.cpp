#include "tpdm/adjacency.hpp"

#include <algorithm>
#include <cstring>

#include <omp.h>

namespace tpdm {

namespace {

struct HalfEdge {
  Index other;  // larger endpoint
  Index face;
  bool forward;  // the triangle runs from the smaller to the larger endpoint
};

// The vertices whose entries this thread writes: each array is filled in
// parallel, in the order a single thread would fill it.
struct OwnedVertices {
  Index lo, hi;
  bool has(Index v) const { return v - lo < hi - lo; }  // unsigned: lo <= v < hi
};

OwnedVertices owned_vertices(std::size_t nv) {
  const std::size_t p = static_cast<std::size_t>(omp_get_thread_num());
  const std::size_t n = static_cast<std::size_t>(omp_get_num_threads());
  return {static_cast<Index>(nv * p / n), static_cast<Index>(nv * (p + 1) / n)};
}

// offset[v + 1] holds counts; afterwards offset[v] is where v's entries start.
void exclusive_prefix(FirstTouchVector<Index>& offset) {
  for (std::size_t v = 1; v < offset.size(); ++v) offset[v] += offset[v - 1];
}

// The half-edges of the triangles around v whose smaller endpoint is v
// (self-loops of degenerate triangles included, once), sorted by (other, face).
std::size_t half_edges_from(const Mesh& mesh, const Adjacency& adj, Index v, std::vector<HalfEdge>& out) {
  const auto faces = adj.faces(v);
  if (out.size() < 3 * faces.size()) out.resize(3 * faces.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Index f = faces[i];
    if (i > 0 && faces[i - 1] == f) continue;  // a triangle through v twice: its corners below, once
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] != v) continue;
      const Index next = t[(k + 1) % 3], prev = t[(k + 2) % 3];
      if (next >= v) out[n++] = {next, f, next != v};  // v -> next
      if (prev > v) out[n++] = {prev, f, false};      // prev -> v
    }
  }
  const auto before = [](const HalfEdge& p, const HalfEdge& q) {
    return p.other < q.other || (p.other == q.other && p.face < q.face);
  };
  if (n > 32) {  // a vertex of high valence: n log n (both sorts are stable: the same order)
    std::stable_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), before);
    return n;
  }
  for (std::size_t i = 1; i < n; ++i) {  // insertion sort: a handful of entries
    const HalfEdge x = out[i];
    std::size_t j = i;
    for (; j > 0 && before(x, out[j - 1]); --j) out[j] = out[j - 1];
    out[j] = x;
  }
  return n;
}

}  // namespace

Adjacency build_adjacency(const Mesh& mesh) {
  const std::size_t nv = mesh.points.size();
  const std::size_t nf = mesh.triangles.size();
  Adjacency adj;
  FirstTouchVector<Index> cursor(nv);

  // Triangles around each vertex, in triangle order.
  adj.face_offset.assign(nv + 1, 0);
#pragma omp parallel
  {
    const OwnedVertices own = owned_vertices(nv);
    for (const Triangle& t : mesh.triangles)
      for (Index v : t)
        if (own.has(v)) ++adj.face_offset[v + 1];
  }
  exclusive_prefix(adj.face_offset);
  adj.face_index.resize(adj.face_offset[nv]);
#pragma omp parallel
  {
    const OwnedVertices own = owned_vertices(nv);
    for (Index v = own.lo; v < own.hi; ++v) cursor[v] = adj.face_offset[v];
    for (std::size_t f = 0; f < nf; ++f)
      for (Index v : mesh.triangles[f])
        if (own.has(v)) adj.face_index[cursor[v]++] = static_cast<Index>(f);
  }

  // Edges by smaller endpoint, then larger: counted, then written, per vertex
  // from the half-edges of its triangles.
  FirstTouchVector<Index> edge_offset(nv + 1);
  edge_offset[0] = 0;
#pragma omp parallel
  {
    std::vector<HalfEdge> half;
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < nv; ++v) {
      const std::size_t n = half_edges_from(mesh, adj, static_cast<Index>(v), half);
      Index count = 0;
      for (std::size_t i = 0; i < n; ++i) count += i == 0 || half[i].other != half[i - 1].other;
      edge_offset[v + 1] = count;
    }
  }
  exclusive_prefix(edge_offset);
  const std::size_t ne = edge_offset[nv];
  adj.edge_vertices.resize(ne);
  adj.edge_faces.resize(ne);
  adj.edge_kind.resize(ne);
#pragma omp parallel
  {
    std::vector<HalfEdge> half;
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < nv; ++v) {
      const std::size_t n = half_edges_from(mesh, adj, static_cast<Index>(v), half);
      std::size_t e = edge_offset[v];
      for (std::size_t i = 0; i < n;) {
        std::size_t end = i;
        while (end < n && half[end].other == half[i].other) ++end;
        const HalfEdge& h = half[i];
        // A border edge's triangle sits in the slot of its direction.
        std::array<Index, 2> faces = h.forward ? std::array<Index, 2>{h.face, kNoFace}
                                               : std::array<Index, 2>{kNoFace, h.face};
        EdgeKind kind = EdgeKind::border;
        if (end - i == 2) {
          const HalfEdge& g = half[i + 1];
          if (h.forward != g.forward) {
            kind = EdgeKind::interior;
            faces = h.forward ? std::array<Index, 2>{h.face, g.face} : std::array<Index, 2>{g.face, h.face};
          } else {
            kind = EdgeKind::inconsistent;
            faces = {h.face, g.face};
          }
        } else if (end - i > 2) {
          kind = EdgeKind::non_manifold;
          faces = {h.face, kNoFace};
        }
        adj.edge_vertices[e] = {static_cast<Index>(v), h.other};
        adj.edge_faces[e] = faces;
        adj.edge_kind[e] = kind;
        ++e;
        i = end;
      }
    }
  }

  // Vertex rings from the edges, in edge order.
  adj.ring_offset.assign(nv + 1, 0);
#pragma omp parallel
  {
    const OwnedVertices own = owned_vertices(nv);
    for (const auto& [a, b] : adj.edge_vertices) {
      if (own.has(a)) ++adj.ring_offset[a + 1];
      if (own.has(b)) ++adj.ring_offset[b + 1];
    }
  }
  exclusive_prefix(adj.ring_offset);
  adj.ring_vertex.resize(adj.ring_offset[nv]);
  adj.ring_edge.resize(adj.ring_offset[nv]);
#pragma omp parallel
  {
    const OwnedVertices own = owned_vertices(nv);
    for (Index v = own.lo; v < own.hi; ++v) cursor[v] = adj.ring_offset[v];
    for (std::size_t e = 0; e < ne; ++e) {
      const auto [a, b] = adj.edge_vertices[e];
      if (own.has(a)) {
        adj.ring_vertex[cursor[a]] = b;
        adj.ring_edge[cursor[a]++] = static_cast<Index>(e);
      }
      if (own.has(b)) {
        adj.ring_vertex[cursor[b]] = a;
        adj.ring_edge[cursor[b]++] = static_cast<Index>(e);
      }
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
  std::size_t n[4] = {0, 0, 0, 0};
  const std::size_t ne = adjacency.edge_count();
#pragma omp parallel for schedule(static) reduction(+ : n[:4])
  for (std::size_t e = 0; e < ne; ++e) ++n[static_cast<int>(adjacency.edge_kind[e])];
  EdgeCounts c;
  c.interior = n[static_cast<int>(EdgeKind::interior)];
  c.border = n[static_cast<int>(EdgeKind::border)];
  c.non_manifold = n[static_cast<int>(EdgeKind::non_manifold)];
  c.inconsistent = n[static_cast<int>(EdgeKind::inconsistent)];
  return c;
}

}  // namespace tpdm
