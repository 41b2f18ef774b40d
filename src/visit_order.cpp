// Vertex orders for the walks (visit_order.hpp).
#include "visit_order.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace tpdm::detail {

namespace {

// The bits of x (< 2^21) spread to every third position.
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

}  // namespace

std::vector<Index> morton_order(std::span<const Vec3> points) {
  const std::size_t n = points.size();
  int levels = 0;  // the most with 8^levels <= n / 2, at most 7 (2M cells)
  while (levels < 7 && (std::size_t{8} << (3 * levels)) <= n / 2) ++levels;
  const std::size_t cells = std::size_t{1} << (3 * levels);
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  bool any = false;
  for (const Vec3& p : points)
    if (p.allFinite()) lo = any ? lo.cwiseMin(p) : p, hi = any ? hi.cwiseMax(p) : p, any = true;
  const double side = double(std::size_t{1} << levels);
  Vec3 scale;
  for (int k = 0; k < 3; ++k) scale[k] = hi[k] > lo[k] ? side / (hi[k] - lo[k]) : 0.0;
  std::vector<std::uint32_t> cell(n);
  std::vector<std::size_t> start(cells + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v) {
    std::uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double q = (points[v][k] - lo[k]) * scale[k];  // NaN and beyond the box: clamped
      code |= spread(q >= 0 ? static_cast<std::uint64_t>(std::min(q, side - 1)) : 0) << k;
    }
    cell[v] = static_cast<std::uint32_t>(code);
  }
  for (std::size_t v = 0; v < n; ++v) ++start[cell[v] + 1];
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<Index> order(n);
  for (std::size_t v = 0; v < n; ++v) order[start[cell[v]]++] = static_cast<Index>(v);
  return order;
}

bool vertex_order_is_local(const Mesh& mesh) {
  std::size_t sampled = 0, near = 0;
  auto close = [](Index a, Index b) { return (a > b ? a - b : b - a) <= kLocalGap; };
  for (std::size_t f = 0; f < mesh.triangles.size(); f += 64) {
    const Triangle& t = mesh.triangles[f];
    ++sampled;
    near += close(t[0], t[1]) || close(t[1], t[2]) || close(t[2], t[0]);
  }
  return sampled == 0 || double(near) >= kLocalShare * double(sampled);
}

bool triangle_order_is_local(const Mesh& mesh) {
  std::size_t sampled = 0, near = 0;
  for (std::size_t f = 0; f + 1 < mesh.triangles.size(); f += 64) {
    const Triangle &t = mesh.triangles[f], &u = mesh.triangles[f + 1];
    ++sampled;
    bool shared = false;
    for (Index a : t)
      for (Index b : u) shared |= a == b;
    near += shared;
  }
  return sampled == 0 || double(near) >= kLocalShare * double(sampled);
}

std::vector<Index> triangle_space_order(const Mesh& mesh) {
  std::vector<Vec3> centroid(mesh.triangles.size());
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < centroid.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    centroid[f] = (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]]) / 3;
  }
  return morton_order(centroid);
}

std::vector<Index> breadth_first_order(const Adjacency& adj) {
  const std::size_t n = adj.ring_offset.empty() ? 0 : adj.ring_offset.size() - 1;
  std::vector<Index> order;
  order.reserve(n);
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s] || adj.face_offset[s] == adj.face_offset[s + 1]) continue;
    seen[s] = 1;
    order.push_back(static_cast<Index>(s));
    for (std::size_t head = order.size() - 1; head < order.size(); ++head) {
      const Index v = order[head];
      for (Index k = adj.ring_offset[v]; k < adj.ring_offset[v + 1]; ++k) {
        const Index w = adj.ring_vertex[k];
        if (!seen[w]) seen[w] = 1, order.push_back(w);
      }
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!seen[v]) order.push_back(static_cast<Index>(v));
  return order;
}

std::vector<Index> spatial_breadth_first_order(const Mesh& mesh) {
  const std::size_t n = mesh.points.size(), nf = mesh.triangles.size();
  const std::vector<Index> space = morton_order(mesh.points);  // space[k] = old
  std::vector<Index> to_space(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) to_space[space[k]] = static_cast<Index>(k);
  std::vector<Triangle> tri(nf);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    tri[f] = {to_space[t[0]], to_space[t[1]], to_space[t[2]]};
  }
  // Around each vertex, the other two corners of each of its triangles, in
  // the triangles' order (a counting sort): the walk then reads each
  // vertex's entries together.
  std::vector<Index> first(n + 1, 0);
  for (const Triangle& t : tri)
    for (Index v : t) ++first[v + 1];
  for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
  std::vector<std::array<Index, 2>> around(first[n]);
  std::vector<Index> at(first.begin(), first.end() - 1);
  for (const Triangle& t : tri)
    for (int k = 0; k < 3; ++k) around[at[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
  std::vector<Index> order;
  order.reserve(n);
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s] || first[s] == first[s + 1]) continue;
    seen[s] = 1;
    order.push_back(static_cast<Index>(s));
    for (std::size_t head = order.size() - 1; head < order.size(); ++head) {
      const Index v = order[head];
      for (Index k = first[v]; k < first[v + 1]; ++k)
        for (Index w : around[k])
          if (!seen[w]) seen[w] = 1, order.push_back(w);
    }
  }
  for (Index& v : order) v = space[v];
  for (std::size_t v = 0; v < n; ++v)
    if (first[to_space[v]] == first[to_space[v] + 1]) order.push_back(static_cast<Index>(v));
  return order;
}

namespace {

// points[k] = in[order[k]], in parallel.
std::vector<Vec3> points_in_order(std::span<const Vec3> in, std::span<const Index> order) {
  std::vector<Vec3> out(order.size());
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = in[order[k]];
  return out;
}

// The triangles with their corners renumbered (order: new -> old), sorted by
// their first corner in the new order (a counting sort, stable: a ball's
// triangles then lie together too); triangle_order gets new -> old. The
// corners are renumbered in parallel, the sort is one pass over them.
std::vector<Triangle> triangles_in_order(std::span<const Triangle> in, std::span<const Index> order,
                                         std::vector<Index>& triangle_order) {
  const std::size_t n = order.size(), nf = in.size();
  std::vector<Index> to_new(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) to_new[order[k]] = static_cast<Index>(k);
  std::vector<Triangle> u(nf);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f) u[f] = {to_new[in[f][0]], to_new[in[f][1]], to_new[in[f][2]]};
  std::vector<Index> start(n + 1, 0);
  for (const Triangle& t : u) ++start[std::min({t[0], t[1], t[2]}) + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<Triangle> out(nf);
  triangle_order.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = u[f];
    const Index at = start[std::min({t[0], t[1], t[2]})]++;
    out[at] = t;
    triangle_order[at] = static_cast<Index>(f);
  }
  return out;
}

}  // namespace

Renumbered renumbered(const Mesh& in, std::vector<Index> order, bool with_adjacency) {
  Renumbered r;
  r.mesh.points = points_in_order(in.points, order);
  r.mesh.triangles = triangles_in_order(in.triangles, order, r.triangle_order);
  if (with_adjacency) r.adjacency = build_adjacency(r.mesh);
  r.order = std::move(order);
  return r;
}

std::vector<Index> renumber_in_place(Mesh& mesh, std::span<const Index> order) {
  std::vector<Index> triangle_order;
  mesh.points = points_in_order(mesh.points, order);
  mesh.triangles = triangles_in_order(mesh.triangles, order, triangle_order);
  return triangle_order;
}

void restore_order(Mesh& mesh, std::span<const Index> order, std::span<const Index> triangle_order) {
  {
    std::vector<Vec3> points(mesh.points.size());
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < order.size(); ++k) points[order[k]] = mesh.points[k];
    mesh.points = std::move(points);
  }
  std::vector<Triangle> triangles(mesh.triangles.size());
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < triangle_order.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    triangles[triangle_order[f]] = {order[t[0]], order[t[1]], order[t[2]]};
  }
  mesh.triangles = std::move(triangles);
}

bool renumbers_reference(const Mesh& reference) {
  return !vertex_order_is_local(reference) && count_degenerate_triangles(reference) == 0;
}

bool takes_reference_order(const Mesh& distorted, std::size_t reference_vertices) {
  return distorted.points.size() == reference_vertices && count_degenerate_triangles(distorted) == 0;
}

std::optional<Renumbered> renumbered_reference(const Mesh& reference) {
  if (!renumbers_reference(reference)) return std::nullopt;
  return renumbered(reference, spatial_breadth_first_order(reference), false);
}

}  // namespace tpdm::detail
