// Vertex orders for the per-vertex walks (eq. 1's balls, MSDM2's
// neighbourhoods). A walk reads each vertex's neighbours; when a file lists
// its vertices in an order unrelated to where they lie (shuffled, or sorted
// by a coordinate), every ball's vertices are scattered over memory and the
// walks run up to ten times slower. Such a mesh is renumbered for the walks,
// breadth first: a pair once, both meshes in the reference's order
// (spatial_breadth_first_order); a stage alone in an order that depends on
// its connectivity alone (two meshes of the same triangles get the same
// one). The results come back in the file's order. docs/choices.md,
// "Vertex order".
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm::detail {

// Whether the vertex order is local: at least kLocalShare of the triangles
// (sampled, one in 64) have two corners at most kLocalGap apart in the
// order. A grid and a breadth-first order have nearly all, the meshes of
// ../shared/data/meshes 36 to 100 % but dinosaur.off (0.2 %), a shuffle or
// a sort by one coordinate under 2 %. (A test of the rings instead, at least 10 % of
// the edges within kLocalGap, gave the same answer on every one of them.)
inline constexpr double kLocalShare = 0.1;
inline constexpr Index kLocalGap = 8;
bool vertex_order_is_local(const Mesh& mesh);
// Whether the triangle order is local: at least kLocalShare of the
// triangles (sampled) share a corner with the next one.
bool triangle_order_is_local(const Mesh& mesh);

// The points sorted by the cell of a Morton (Z-order) grid over their box,
// two to four points per cell (up to 2M cells), by index within a cell (one
// counting sort): for independent queries (the matchings, the surface
// distances), so that consecutive ones read the same part of the other mesh.
std::vector<Index> morton_order(std::span<const Vec3> points);

// The triangles in the Morton order of their centroids (as morton_order).
std::vector<Index> triangle_space_order(const Mesh& mesh);

// Breadth first over the connectivity, each component from its vertex of
// smallest index, each vertex's neighbours in increasing index (unreferenced
// vertices last, in index order): order[new] = old.
std::vector<Index> breadth_first_order(const Adjacency& adjacency);

// Breadth first without a connectivity: over the triangles around each
// vertex (in the triangles' order), each component from its first vertex in
// morton_order, on a copy of the triangles numbered in that order, so that
// a file in no local order is read in one (unreferenced vertices last, in
// index order): order[new] = old. For a pair (renumbered_reference): the
// distorted mesh takes the reference's order.
std::vector<Index> spatial_breadth_first_order(const Mesh& mesh);

// A mesh with its vertices renumbered: points[new] = in.points[order[new]],
// the triangles sorted by their first corner in the new order (stable),
// their corners renumbered.
struct Renumbered {
  Mesh mesh;
  Adjacency adjacency;                // of `mesh` (empty when not asked for)
  std::vector<Index> order;           // vertices, new -> old
  std::vector<Index> triangle_order;  // triangles, new -> old
};
Renumbered renumbered(const Mesh& mesh, std::vector<Index> order, bool with_adjacency = true);

// The meshes of a pair renumbered once for all of its metrics
// (compare_pair, run_pairs). The reference, breadth first, when its
// vertices are in no local order (vertex_order_is_local) and it holds no
// degenerate triangle (the triangle keys must stay those of the metrics'
// triangles); nullopt: as it is.
std::optional<Renumbered> renumbered_reference(const Mesh& reference);
// Its decision alone (for renumbering in place: batch.cpp).
bool renumbers_reference(const Mesh& reference);
// Whether the distorted mesh takes the renumbered reference's order: when it
// has as many vertices (equal indices then still pair the meshes' vertices,
// and two meshes of the same triangles stay so) and no degenerate triangle
// (renumber_in_place); otherwise it stays as it is.
bool takes_reference_order(const Mesh& distorted, std::size_t reference_vertices);

// renumbered() in place: the mesh becomes renumbered(mesh, order).mesh
// (each array through one buffer of its size, in turn: no second mesh is
// held); returns the triangle order. restore_order undoes it exactly.
std::vector<Index> renumber_in_place(Mesh& mesh, std::span<const Index> order);
void restore_order(Mesh& mesh, std::span<const Index> order, std::span<const Index> triangle_order);

// out[order[k]] = in[k]: per-vertex values of the renumbered mesh in the input's order.
template <class T>
std::vector<T> in_input_order(const std::vector<T>& in, std::span<const Index> order) {
  std::vector<T> out(in.size());
  for (std::size_t k = 0; k < in.size(); ++k) out[order[k]] = in[k];
  return out;
}
// out[k] = in[order[k]]: per-vertex values of the input for the renumbered mesh.
template <class T>
std::vector<T> in_new_order(std::span<const T> in, std::span<const Index> order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = in[order[k]];
  return out;
}

}  // namespace tpdm::detail
