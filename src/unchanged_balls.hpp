// Eq. 1 on a mesh that differs from another of the same triangles at some
// vertices only (a local distortion, an identical copy): the balls that
// cannot differ between them keep the other mesh's curvatures (internal).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm::detail {

// The vertices of `b` whose position differs (bitwise) from `a`'s, two meshes
// of the same triangles (the caller's to ensure; `adjacency` theirs).
struct MovedVertices {
  std::vector<std::uint8_t> moved;  // per vertex; empty when most vertices moved (nothing to keep)
  std::size_t count = 0;            // vertices moved
  double longest_edge = 0;          // of a (0 when none moved)
};
MovedVertices moved_vertices(const Mesh& a, const Adjacency& adjacency, const Mesh& b);

// unchanged[v] = 1 where vertex v's curvatures at `radius` are certainly the
// same bits on b as on a: no moved vertex lies within radius + the longest
// edge of a of v in a. A ball of eq. 1 reads only the vertices inside it and
// their rings (positions, dihedral angles, triangle areas, normals), all
// within that distance, and the same numbers give the same bits. Empty when
// none is kept (or most vertices moved).
std::vector<std::uint8_t> unchanged_balls(const Mesh& a, const MovedVertices& moved, double radius);
// The same from the two meshes (moved_vertices, then the balls).
std::vector<std::uint8_t> unchanged_balls(const Mesh& a, const Adjacency& adjacency, const Mesh& b, double radius);

// The longest edge of `mesh` (adjacency its connectivity).
double longest_edge(const Mesh& mesh, const Adjacency& adjacency);

// curvature_tensors(mesh, adjacency, radius, options), with the values of
// `known` (the field of a mesh of the same triangles at the same radius and
// options) where unchanged[v] (from unchanged_balls); a mesh far from unit
// size, computed on a scaled copy (detail::normalising_exponent), is computed
// whole.
CurvatureField curvature_tensors(const Mesh& mesh, const Adjacency& adjacency, double radius,
                                 const CurvatureOptions& options, const CurvatureField& known,
                                 std::span<const std::uint8_t> unchanged);

}  // namespace tpdm::detail
