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
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/first_touch.hpp"
#include "tpdm/ball_geometry.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

using Mat3 = Eigen::Matrix3d;

// Signed dihedral angle beta(e) of every edge (0 where the edge is not
// interior), from the triangles on either side.
std::vector<double> dihedral_angles(const Mesh& mesh, const Adjacency& adjacency);

// Signed dihedral angle at an edge a->b between triangle (a, b, c1) and
// triangle (b, a, c2), in (-pi, pi]; the atan2 form.
double dihedral_angle(const Vec3& a, const Vec3& b, const Vec3& c1, const Vec3& c2);

// What a vertex brings to every ball that holds it: half of each incident
// edge's term of eq. 1, a third of each incident triangle's area. The walk
// adds these sums for every vertex inside and then corrects, at the
// frontier, the edges and triangles that the sphere cuts.
struct VertexStar {
  double tensor[6];       // xx, yy, zz, xy, xz, yz of sum_e beta |e| / 2 ê êᵀ = beta / |e| / 2 d dᵀ
  double area;            // sum_f |f| / 3
  bool on_border;         // has a border edge
  bool regular;           // every edge interior or border: each edge's triangle on either side is known
};

// Everything the ball walk reads, built once per mesh.
struct BallData {
  // beta(e) / |e|: an edge's term of eq. 1 clipped to a fraction s of its
  // length is s beta(e) / |e| d dᵀ, d = the edge's vector (either way).
  FirstTouchVector<double> edge_weight;  // filled in parallel (first_touch.hpp)
  FirstTouchVector<VertexStar> stars;
};

BallData ball_data(const Mesh& mesh, const Adjacency& adjacency);

// Reusable buffers of the ball walk (one per thread).
struct BallWorkspace {
  // stamp[u] == mark when u is inside the current ball, mark + 1 when it was
  // found outside (mark grows by 2 per ball). Only the stamps start at zero:
  // the rest is written before it is read.
  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint32_t[], Free> stamp;  // calloc: zero pages without a pass
  std::unique_ptr<Index[]> first_crossing;      // where a vertex inside has its crossing edges
  std::vector<Index> queue;                     // vertices inside, in walk order (grown ahead)
  struct Crossing {
    Index inside, outside, edge, regular;  // regular: the inside end's star is (VertexStar)
  };
  std::vector<Crossing> crossing;               // edges leaving the ball
  struct Cut {
    Index face;               // a triangle the sphere cuts,
    std::uint8_t lone;        // its lone vertex (0, 1, 2 in the triangle),
    std::uint8_t one_inside;  // inside (the others outside) or outside
  };
  std::vector<Cut> cut;                         // those found around irregular vertices
  struct BorderEdge {
    Vec3 direction;
    Index face;
    double strip;  // area of the strip without dihedral angle
  };
  std::vector<BorderEdge> border;               // border edges in the ball
  std::vector<double> edge_lanes;               // the crossing edges' vectors and exit terms, in lanes
  CutTriangleBatch batch;                       // the cut triangles' inputs, in lanes
  std::vector<double> cut_area;                 // their areas inside (first half) and whole (second half)
  std::size_t vertices;
  std::uint32_t mark = 0;

  explicit BallWorkspace(std::size_t vertices);
};

struct BallTensor {
  Mat3 tensor = Mat3::Zero();  // T(v) of eq. 1
  double area = 0;             // |B|
  std::size_t vertices = 0;    // vertices inside the ball
};

inline constexpr double kBorderStripFraction = 0.75;  // half-height strip of a triangle
inline constexpr double kMaxBorderFraction = 0.5;

struct CurvatureOptions {
  bool compensate_borders = true;
};

// Eq. 1 at vertex v. `workspace` must be made for the mesh's vertex count.
BallTensor curvature_tensor_at(const Mesh& mesh, const Adjacency& adjacency, const BallData& data, Index v,
                               double radius, BallWorkspace& workspace, bool compensate_borders = true);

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
