// Vertex matching (paper Section 3.1): each reference vertex is projected to
// its closest point on the distorted surface; the triangle that holds the
// projection and its barycentric coordinates give eq. 2.
//
// The search runs on an Embree BVH over pairs of consecutive triangles that
// share an edge (float boxes, conservatively padded); every
// candidate's distance is computed in double precision, and ties go to the
// triangle of smaller index, so the answer is exact and does not depend on
// the BVH or the thread count.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm {

struct SurfacePoint {
  Index face = 0;
  std::array<double, 3> bary{1.0, 0.0, 0.0};  // weights of face's vertices 0, 1, 2
  double distance = std::numeric_limits<double>::infinity();
};

// Closest point of a triangle to p, exact in double precision (Ericson's
// region test); returns the squared distance and fills bary.
double closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                 std::array<double, 3>& bary);

// A closest-point index over the triangles of a mesh. The mesh must outlive it.
class SurfaceIndex {
 public:
  explicit SurfaceIndex(const Mesh& mesh);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  // Closest point to p among the triangles within max_distance (infinite:
  // all); distance stays infinite when none is.
  SurfacePoint closest(const Vec3& p, double max_distance = std::numeric_limits<double>::infinity()) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Projects every point whose `active` flag is set (all when active is empty),
// in parallel.
std::vector<SurfacePoint> project_points(const SurfaceIndex& index, std::span<const Vec3> points,
                                         std::span<const std::uint8_t> active = {},
                                         double max_distance = std::numeric_limits<double>::infinity());

// The same, with a bound per point on its distance to the surface (any point
// of the surface gives one): the search starts at that radius. The result is
// the same as without bounds; only the search is shorter.
std::vector<SurfacePoint> project_points(const SurfaceIndex& index, std::span<const Vec3> points,
                                         std::span<const std::uint8_t> active, std::span<const double> bounds);

}  // namespace tpdm
