// Exact clipping of edges and triangles by the ball of eq. 1.
#include "tpdm/ball_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tpdm {

namespace {

struct P2 {
  double x, y;
};
inline double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
inline double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
inline double norm2(P2 a) { return a.x * a.x + a.y * a.y; }

// Area of the counter-clockwise triangle p[0..2] inside the disk of squared
// radius R2 centred at the origin. Walks the edges once: the parts inside
// are fan triangles from the origin, and each arc from an exit point to the
// next entry point adds a sector (one atan2 per arc).
double triangle_disk_area(const P2 p[3], double R2) {
  // A vertex on the circle up to rounding counts as inside, so that no arc
  // runs between two nearly equal points on either side of it.
  bool in[3];
  int inside = 0;
  for (int k = 0; k < 3; ++k) inside += in[k] = norm2(p[k]) <= R2 * (1 + 1e-12);
  if (inside == 3) return 0.5 * (cross(p[0], p[1]) + cross(p[1], p[2]) + cross(p[2], p[0]));

  // Whether the centre lies in the triangle (on its boundary counts). If not,
  // the triangle is seen from the centre under less than pi, and so is every
  // arc: a negative angle is rounding, not a turn of nearly 2 pi.
  const bool contains = cross(p[0], p[1]) >= 0 && cross(p[1], p[2]) >= 0 && cross(p[2], p[0]) >= 0;
  double area = 0;
  bool have_exit = false, have_first_entry = false;
  P2 exit{}, first_entry{};
  double sectors = 0;  // sum of swept angles
  auto arc = [&](P2 from, P2 to) {
    double theta = std::atan2(cross(from, to), dot(from, to));
    if (theta < 0) theta = contains ? theta + 2 * std::numbers::pi : 0.0;
    sectors += theta;
  };
  auto enter = [&](P2 y) {
    if (have_exit) arc(exit, y);
    else if (!have_first_entry) {
      first_entry = y;
      have_first_entry = true;
    }
    have_exit = false;
  };
  for (int k = 0; k < 3; ++k) {
    const P2 A = p[k], B = p[(k + 1) % 3];
    const P2 D{B.x - A.x, B.y - A.y};
    const double a = norm2(D);
    const double b = dot(A, D);
    const double c = norm2(A) - R2;
    const double disc = b * b - a * c;
    if (in[k] && in[(k + 1) % 3]) {
      area += 0.5 * cross(A, B);
      continue;
    }
    if (!(disc > 0) || a == 0) continue;  // outside -> outside, missing the disk
    const double s = std::sqrt(disc);
    const double t1u = (-b - s) / a, t2u = (-b + s) / a;
    const double t1 = std::clamp(t1u, 0.0, 1.0);
    const double t2 = std::clamp(t2u, 0.0, 1.0);
    const P2 Y{A.x + t1 * D.x, A.y + t1 * D.y};  // entry (A itself when A is inside)
    const P2 X{A.x + t2 * D.x, A.y + t2 * D.y};  // exit (B itself when B is inside)
    if (in[k]) {
      area += 0.5 * cross(A, X);
      exit = X;
      have_exit = true;
    } else if (in[(k + 1) % 3]) {
      enter(Y);
      area += 0.5 * cross(Y, B);
    } else if (t1u < 1 && t2u > 0 && t1 < t2) {
      // The edge crosses the disk (an end on the circle, outside by rounding, counts).
      enter(Y);
      area += 0.5 * cross(Y, X);
      exit = X;
      have_exit = true;
    }
  }
  if (have_exit && have_first_entry) arc(exit, first_entry);
  if (!have_exit && !have_first_entry && inside == 0) {
    // No crossing: the disk is inside the triangle or away from it.
    return contains ? std::numbers::pi * R2 : 0.0;
  }
  return std::max(0.0, area + 0.5 * R2 * sectors);
}

}  // namespace

double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e1, const Vec3& e2,
                          const Vec3& n, const Vec3& center, double radius) {
  const double d = (center - a).dot(n);
  const double R2 = radius * radius - d * d;
  if (!(R2 > 0)) return 0;
  // Coordinates in the plane relative to the centre's projection; the frame
  // is right-handed, so the triangle is counter-clockwise.
  P2 p[3];
  const Vec3* v[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vec3 q = *v[k] - center;
    p[k] = {q.dot(e1), q.dot(e2)};
  }
  return triangle_disk_area(p, R2);
}

double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len == 0) return 0;
  const Vec3 e1 = (b - a).normalized();
  const Vec3 un = n / len;
  return triangle_ball_area(a, b, c, e1, un.cross(e1), un, center, radius);
}

double segment_ball_length(const Vec3& p, const Vec3& q, const Vec3& center, double radius) {
  const Vec3 d = q - p;
  const double a = d.squaredNorm();
  if (a == 0) return 0;
  const Vec3 m = p - center;
  const double b = m.dot(d);
  const double c = m.squaredNorm() - radius * radius;
  const double disc = b * b - a * c;
  if (disc <= 0) return 0;
  const double s = std::sqrt(disc);
  const double t0 = std::clamp((-b - s) / a, 0.0, 1.0);
  const double t1 = std::clamp((-b + s) / a, 0.0, 1.0);
  return (t1 - t0) * std::sqrt(a);
}

}  // namespace tpdm
