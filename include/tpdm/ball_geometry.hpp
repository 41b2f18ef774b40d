// Exact pieces of a triangle mesh inside a ball, for eq. 1: the clipped
// length of an edge and the area of a triangle inside the ball.
#pragma once

#include "tpdm/mesh.hpp"

namespace tpdm {

// Area of triangle (a, b, c) inside the ball (center, radius), exact: the
// ball cuts the triangle's plane in a disk, intersected with the triangle as
// a polygon plus one circular sector per arc. (e1, e2, n) is an orthonormal
// frame with n the unit normal of the triangle.
double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e1, const Vec3& e2,
                          const Vec3& n, const Vec3& center, double radius);
double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius);

// Length of segment [p, q] inside the ball.
double segment_ball_length(const Vec3& p, const Vec3& q, const Vec3& center, double radius);

}  // namespace tpdm
