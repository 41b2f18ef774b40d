// Exact pieces of a triangle mesh inside a ball, for eq. 1: the clipped
// length of an edge and the area of a triangle inside the ball.
#pragma once

#include <algorithm>
#include <cmath>

#include "tpdm/mesh.hpp"

namespace tpdm {

// Area of triangle (a, b, c) inside the ball (center, radius), exact: the
// ball cuts the triangle's plane in a disk, intersected with the triangle as
// a polygon plus one circular sector per arc. (e1, e2, n) is an orthonormal
// frame with n the unit normal of the triangle.
double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e1, const Vec3& e2,
                          const Vec3& n, const Vec3& center, double radius);
double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius);

// Exit point of a segment p + t (q - p) from p inside the ball to q outside:
// the larger root t in [0, 1] of |m + t d|^2 = r^2, with b = m.d, a = |d|^2,
// c = |m|^2 - r^2 <= 0 (m = p - centre). The form without cancellation.
inline double exit_parameter(double b, double a, double c) {
  const double s = std::sqrt(std::max(0.0, b * b - a * c));
  const bool away = b > 0;
  const double t = (away ? -c : s - b) / (away ? b + s : a);
  return std::clamp(t, 0.0, 1.0);
}

// Area inside the ball of a triangle (a, b, c) that the sphere cuts, with one
// or two vertices inside; d2 are the vertices' squared distances to the
// centre (the same numbers that decided which are inside), exit[m] the exit
// parameter of edge (m, m+1) from its end inside (read for the two crossing
// edges only), `area` and `normal` the triangle's area and unit normal. The
// part inside is the polygon cut at the two exit points X, Y, |f| t1 t2 (one
// vertex inside) or |f| (1 - (1 - t1)(1 - t2)) (two inside), plus the
// circular segment between the chord XY and the arc,
//   rho^2 (asin s - s sqrt(1 - s^2)),  s = |XY| / (2 rho),  rho^2 = r^2 - h^2,
// or the disk less it when the disk's centre lies beyond the chord. Falls
// back to triangle_ball_area where the sphere cuts the third edge too.
double cut_triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const double d2[3], const double exit[3],
                              double area, const Vec3& normal, const Vec3& center, double radius);
// The same from the triangle alone (computes d2, exit, area and normal).
double cut_triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius);

// Length of segment [p, q] inside the ball.
double segment_ball_length(const Vec3& p, const Vec3& q, const Vec3& center, double radius);

}  // namespace tpdm
