// Vertex matching (paper Section 3.1): each reference vertex is projected to
// its closest point on the distorted surface; the triangle that holds the
// projection and its barycentric coordinates give eq. 2.
//
// The search runs on an Embree BVH over pairs of consecutive triangles that
// share an edge (float boxes, conservatively padded), or on a tree of
// oriented boxes where the triangles are slivers (SearchBoxes); every
// candidate's distance is computed in double precision, and ties go to the
// triangle of smaller index, so the answer is exact and does not depend on
// the BVH or the thread count. A tie may first prefer the triangles of a given
// vertex: a reference vertex is then matched onto its own triangles in an
// identical copy, even where another vertex lies at the same place
// (coincident vertices, touching components), so that identity gives 0.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/detail/first_touch.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

// No member initializers: arrays of them are left unwritten until the
// parallel loop that fills them (first_touch.hpp).
struct SurfacePoint {
  Index face;
  std::array<double, 3> bary;  // weights of face's vertices 0, 1, 2
  double distance;             // infinite: not projected
};
inline constexpr Index kNoVertex = static_cast<Index>(-1);

// What a point gets that is not projected (inactive, or nothing within reach).
inline constexpr SurfacePoint kNotProjected{0, {1.0, 0.0, 0.0}, std::numeric_limits<double>::infinity()};
using SurfacePoints = FirstTouchVector<SurfacePoint>;

// Closest point of a triangle to p, exact in double precision (Ericson's
// region test); returns the squared distance and fills bary.
double closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                 std::array<double, 3>& bary);

// The bounding boxes of a SurfaceIndex. Axis-aligned boxes (Embree's BVH)
// are the fastest where each triangle's box holds little more than the
// triangle; slivers that lie across the axes (a fan around a vertex of high
// valence, the long sides of a cylinder off the axes) have boxes that overlap
// by far more, and so do triangles packed close around a line (the pages of
// a book, a hub's fan): every query would test a share of all of them.
// Oriented boxes (their own tree) follow them. `automatic` takes oriented
// boxes where the axis-aligned ones hold more than kOrientedBoxesPast
// triangles at a point of the surface (the mean at the centroids of
// kSurfaceProbes triangles spread over the mesh). The answers are the same
// either way.
enum class SearchBoxes { automatic, axis_aligned, oriented };
inline constexpr double kOrientedBoxesPast = 32;
inline constexpr std::size_t kSurfaceProbes = 64;

// A closest-point index over the triangles of a mesh. The mesh must outlive it.
class SurfaceIndex {
 public:
  // `tie_keys` (empty: the triangles' indices): each triangle's rank among
  // triangles at the same distance (a renumbered mesh's file order).
  explicit SurfaceIndex(const Mesh& mesh, std::span<const Index> tie_keys = {},
                        SearchBoxes boxes = SearchBoxes::automatic);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  // Closest point to p among the triangles within max_distance (infinite:
  // all); distance stays infinite when none is. Among triangles at the same
  // distance, one that holds vertex `prefer` wins, then the smallest index
  // (or tie key).
  SurfacePoint closest(const Vec3& p, double max_distance = std::numeric_limits<double>::infinity(),
                       Index prefer = kNoVertex) const;

  // The squared distance of closest(p, max_distance), exact as computed
  // (closest's distance is its square root), and its triangle into face
  // where given; infinite (face untouched) when none is within.
  double closest_squared_distance(const Vec3& p, double max_distance = std::numeric_limits<double>::infinity(),
                                  Index* face = nullptr) const;

  // Every triangle that may come within `radius` of p (a superset: those
  // whose bounding box does, and the triangles paired with them), appended
  // to `out` after clearing it; all of them for an infinite radius. The
  // search stops once `out` holds more than `limit` (then incomplete).
  void triangles_near(const Vec3& p, double radius, std::vector<Index>& out,
                      std::size_t limit = std::numeric_limits<std::size_t>::max()) const;

  // Whether the index holds oriented boxes (SearchBoxes).
  bool oriented() const;

  // How many triangles' boxes hold a point of the surface: the mean over
  // kSurfaceProbes triangles' centroids (SearchBoxes::automatic's test),
  // each count stopped past 1,024.
  double boxes_at_surface_points() const;

  // closest's answer among `faces` alone (the same distances and ties), with
  // no search; kNotProjected when faces is empty.
  SurfacePoint closest_among(const Vec3& p, std::span<const Index> faces, Index prefer = kNoVertex) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // The search of closest: the squared distance found (infinite: none), and the point into out.
  double search(const Vec3& p, double max_distance, Index prefer, SurfacePoint& out) const;
};

// Projects every point whose `active` flag is set (all when active is empty),
// in parallel; the others get kNotProjected.
SurfacePoints project_points(const SurfaceIndex& index, std::span<const Vec3> points,
                             std::span<const std::uint8_t> active = {},
                             double max_distance = std::numeric_limits<double>::infinity());

// The same, with a bound per point on its distance to the surface (any point
// of the surface gives one): the search starts at that radius. The result is
// the same as without bounds; only the search is shorter. With
// prefer_same_index, point k prefers the triangles of vertex k on a tie;
// then, given `target` (the adjacency of the index's mesh), a point at bound
// 0 (on vertex k itself) takes the best of vertex k's triangles when that is
// at distance 0: the search's answer (nothing is nearer, and a tie goes to
// them), without the search.
SurfacePoints project_points(const SurfaceIndex& index, std::span<const Vec3> points,
                             std::span<const std::uint8_t> active, std::span<const double> bounds,
                             bool prefer_same_index = false, const Adjacency* target = nullptr);

}  // namespace tpdm
