// MSDM2 in one direction the plain way, for tests: each scale on its own,
// each ball by a depth-first walk with a set of the vertices reached, each
// closest point by trying every triangle, the eigenvalues by Eigen's
// iterative solver, one running sum per statistic. It follows MEPP2's
// algorithm as docs/metrics.md (MSDM2, items 1 to 5) describes it and shares
// no code with src/msdm2*.cpp: the library's fast stages must give its
// numbers. Slow: meshes of a few thousand vertices.
#pragma once

#include <vector>

#include "tpdm/mesh.hpp"
#include "tpdm/msdm2.hpp"

namespace tpdm::test {

// The local MSDM2 of every vertex of `sampled` (matched onto `target`),
// averaged over the scales, as Msdm2Direction::local. Where several triangles
// are closest to rounding (squared distances within 1e-9 relative, as on
// the edge two triangles share), the rounding of each implementation decides
// and MEPP2's interpolation depends on the choice (docs/metrics.md, MSDM2,
// item 3): the triangle faces[v] then, which must be one of them (else
// std::runtime_error); without faces, one holding vertex v when the meshes
// have as many vertices, else the smallest index.
std::vector<double> msdm2_reference_local(const Mesh& sampled, const Mesh& target, const Msdm2Options& options = {},
                                          const std::vector<Index>* faces = nullptr);

}  // namespace tpdm::test
