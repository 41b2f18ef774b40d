// Quadric-error simplification to a triangle count (distortion.hpp's
// simplify, and the display copies of reports).
#pragma once

#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm::detail {

// About `triangles` triangles (meshoptimizer stops on the count, not on an
// error bound); the vertices still used, in their original order, with their
// exact positions; `kept_vertices` (may be null) gets their input indices.
// Throws tpdm::Error (bad_input) when no triangle is left.
Mesh simplify_to(const Mesh& mesh, std::size_t triangles, std::vector<Index>* kept_vertices = nullptr);

}  // namespace tpdm::detail
