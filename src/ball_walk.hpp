// Eq. 1 at one vertex: the ball walk (internal). What every ball reads is
// built once per mesh (BallData); a walk gathers the vertices inside the ball
// from the centre, adds their stars (half of each incident edge's term, a
// third of each incident triangle's area), then corrects the frontier: the
// crossing edges clipped to the ball, the cut triangles' exact parts inside,
// and, at borders, the strip that has no dihedral angle.
#pragma once

#include <cstdlib>
#include <memory>
#include <vector>

#include "ball_geometry.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/detail/first_touch.hpp"

namespace tpdm {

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
  bool flat;              // every edge's beta / |e| is 0 (a plane): it adds nothing to any ball's tensor
  Index border_first;     // where its border edges start in BallData::border (when on_border)
};

// A border edge u-w seen from u, for the compensation at borders: what every
// ball that holds u would compute again.
struct BorderEdge {
  Vec3 direction;  // (w - u) normalised
  double whole;    // area of its triangle, as cut_triangle_ball_area gives it when wholly inside
  Index u, w;
  Index face;      // its triangle
};

// Everything the ball walk reads, built once per mesh.
struct BallData {
  // beta(e) / |e|: an edge's term of eq. 1 clipped to a fraction s of its
  // length is s beta(e) / |e| d dᵀ, d = the edge's vector (either way).
  FirstTouchVector<double> edge_weight;  // filled in parallel (first_touch.hpp)
  FirstTouchVector<VertexStar> stars;
  std::vector<BorderEdge> border;  // each vertex's border edges together, in ring order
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
  struct Border {
    const BorderEdge* edge;
    double strip;  // area of the strip without dihedral angle
  };
  std::vector<Border> border;                   // border edges in the ball
  std::vector<double> edge_lanes;               // the crossing edges' vectors and exit terms, in lanes
  CutTriangleBatch batch;                       // the cut triangles' inputs, in lanes
  std::vector<Index> cut_face;                  // their faces
  std::vector<double> cut_area;                 // their areas inside (first half) and whole (second half)
  std::vector<Index> face_slot;                 // open addressing: a cut triangle's face -> its index in batch
  std::size_t vertices;
  std::uint32_t mark = 0;

  explicit BallWorkspace(std::size_t vertices);
};

struct BallTensor {
  Mat3 tensor = Mat3::Zero();  // T(v) of eq. 1
  double area = 0;             // |B| (0 for a flat ball: every edge touching it has beta = 0, T = 0 without it)
  std::size_t vertices = 0;    // vertices inside the ball
};

inline constexpr double kBorderStripFraction = 0.75;  // half-height strip of a triangle
inline constexpr double kMaxBorderFraction = 0.5;


// Eq. 1 at vertex v. `workspace` must be made for the mesh's vertex count.
BallTensor curvature_tensor_at(const Mesh& mesh, const Adjacency& adjacency, const BallData& data, Index v,
                               double radius, BallWorkspace& workspace, bool compensate_borders = true);


}  // namespace tpdm
