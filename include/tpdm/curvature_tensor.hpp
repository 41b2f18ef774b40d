// Curvature tensor of Cohen-Steiner and Morvan (paper eq. 1), its principal
// curvature amplitudes and directions (paper Section 2.3).
//
//   T(v) = 1/|B| * sum_e beta(e) |e ∩ B| ê êᵀ
//
// B is the ball of radius r around v; the sum runs over the edges with at
// least one end inside B, each clipped to B; beta(e) is the signed dihedral
// angle (positive where the surface is convex for outward faces, zero on
// border, non-manifold and inconsistently oriented edges); |B| is the area of
// the mesh inside the ball (triangles with a vertex inside, clipped exactly).
// The ball is gathered by a breadth-first walk from v over the vertices inside.
//
// Borders (project's choice, docs/choices.md): a border edge has no dihedral
// angle, so the strip of surface along it carries no curvature in the
// direction of the edge. With compensate_borders, the tensor's component
// along each border edge direction d is divided by (1 - c), c the fraction
// of |B| in that strip (3/4 of the border triangle's part in B, capped at
// 1/2). Closed meshes are unaffected.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

using Mat3 = Eigen::Matrix3d;

struct CurvatureOptions {
  bool compensate_borders = true;  // the border strip's share of |B| (docs/choices.md)
};

// Curvature amplitudes and directions from T. Of the three eigenvectors, the
// one most aligned with the vertex normal is the normal; of the other two,
// the eigenvector of the larger |eigenvalue| is the MINIMUM curvature
// direction (the normal-cycle tensor swaps them). kmin <= kmax are the
// absolute values of the two tangent eigenvalues.
struct Principal {
  double kmin = 0, kmax = 0;
  Vec3 dmin = Vec3::UnitX(), dmax = Vec3::UnitY();
};
Principal principal_curvatures(const Mat3& tensor, const Vec3& normal);
// The same for n tensors at once (their Jacobi rotations interleaved and
// vectorised): out[i] is principal_curvatures(tensors[i], normals[i]), bit for bit.
void principal_curvatures(std::size_t n, const Mat3* tensors, const Vec3* normals, Principal* out);

// Principal curvatures of every vertex (unreferenced vertices get zeros).
struct CurvatureField {
  std::vector<double> kmin, kmax;
  std::vector<Vec3> dmin, dmax;
  std::vector<std::uint32_t> ball_size;  // vertices inside each ball
  std::size_t size() const { return kmin.size(); }
};

// Parallel over vertices; the result does not depend on the thread count.
// Average of the mean curvature (kmin + kmax) / 2 over the vertices whose
// `used` flag is set; eps of eq. 3 and 5 is a fraction of it. 0 when none.
double average_mean_curvature(const CurvatureField& field, std::span<const std::uint8_t> used);

CurvatureField curvature_tensors(const Mesh& mesh, const Adjacency& adjacency, double radius,
                                 const CurvatureOptions& options = {});
CurvatureField curvature_tensors(const Mesh& mesh, double radius, const CurvatureOptions& options = {});

}  // namespace tpdm
