// Exact clipping of edges and triangles by the ball of eq. 1.
#include "tpdm/ball_geometry.hpp"

#include <algorithm>
#include <array>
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

namespace {

// g(s) = asin(s) - s sqrt(1 - s^2) = sum_k 2 C(2k, k) / 4^k / (2k + 3) s^(2k + 3),
// the circular segment over rho^2. Nine terms hold it to rounding for s^2 <= 1/64.
constexpr int kSegmentTerms = 9;
constexpr double kSeriesLimit = 1.0 / 64;
constexpr std::array<double, kSegmentTerms> segment_coefficients() {
  std::array<double, kSegmentTerms> c{};
  c[0] = 2.0 / 3.0;
  for (int k = 1; k < kSegmentTerms; ++k)
    c[k] = c[k - 1] * (2.0 * k - 1) / (2.0 * k) * (2.0 * k + 1) / (2.0 * k + 3);
  return c;
}
constexpr auto kSegment = segment_coefficients();

// g(s) for s^2 = z: the polynomial in Estrin's form (short dependency chains).
double circular_segment(double z) {
  if (z <= kSeriesLimit) {
    const auto& c = kSegment;
    const double z2 = z * z, z4 = z2 * z2;
    const double p = (c[0] + c[1] * z) + z2 * (c[2] + c[3] * z) +
                     z4 * ((c[4] + c[5] * z) + z2 * (c[6] + c[7] * z) + z4 * c[8]);
    return p * z * std::sqrt(z);
  }
  const double s = std::sqrt(std::min(z, 1.0));
  return std::asin(s) - s * std::sqrt(std::max(0.0, 1 - z));
}

}  // namespace

double cut_triangle_ball_area(const Vec3& pk, const Vec3& pi, const Vec3& pj, bool one_inside, double d2_i,
                              double t_i, double t_j, double area, const Vec3& normal, const Vec3& center,
                              double radius) {
  if (!(area > 0)) return 0;
  const double r2 = radius * radius;
  // The far edge i-j of a lone vertex inside must miss the disk, or the
  // boundary has more than one arc.
  {
    const Vec3 d = pj - pi;
    const double dd = d.squaredNorm(), md = (pi - center).dot(d);
    if (one_inside & (md < 0) & (md > -dd) & (d2_i * dd - md * md < r2 * dd))
      return triangle_ball_area(pk, pi, pj, center, radius);
  }
  // The exit points on the crossing edges, from their ends inside; selections
  // rather than branches: the two cases alternate at random.
  const Vec3 di = pi - pk, dj = pj - pk;
  const double si = one_inside ? t_i : 1 - t_i, sj = one_inside ? t_j : 1 - t_j;
  const Vec3 X = pk + si * di, Y = pk + sj * dj;
  const double w1 = one_inside;
  const double polygon = area * (w1 * (t_i * t_j) + (1 - w1) * (1 - (1 - t_i) * (1 - t_j)));
  const double h = (center - pk).dot(normal);
  const double rho2 = r2 - h * h;
  if (!(rho2 > 0)) return polygon;
  const double segment = rho2 * circular_segment((X - Y).squaredNorm() * (0.25 / rho2));
  // Which side of the chord the disk's centre lies on: (centre - M) is the
  // in-plane perpendicular from the chord's midpoint M plus a normal part.
  const Vec3 M = 0.5 * (X + Y);
  const bool centre_on_k_side = (pk - M).dot(center - M) > 0;
  // The arc lies away from a lone vertex inside, towards a lone vertex outside.
  const double major = one_inside != centre_on_k_side;
  return std::clamp(polygon + segment + major * (std::numbers::pi * rho2 - 2 * segment), 0.0, area);
}

double cut_triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len == 0) return 0;
  const Vec3* p[3] = {&a, &b, &c};
  const double r2 = radius * radius;
  double d2[3];
  for (int m = 0; m < 3; ++m) d2[m] = (*p[m] - center).squaredNorm();
  const int mask = (d2[0] <= r2) | (d2[1] <= r2) << 1 | (d2[2] <= r2) << 2;
  if (mask == 7) return 0.5 * len;
  if (mask == 0) return triangle_ball_area(a, b, c, center, radius);
  // The lone vertex: the one inside, or the one outside.
  const bool one = mask == 1 || mask == 2 || mask == 4;
  const int k = one ? (mask == 1 ? 0 : mask == 2 ? 1 : 2) : (mask == 6 ? 0 : mask == 5 ? 1 : 2);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  // Exit parameters of edges k-i and k-j from their ends inside.
  auto exit_from = [&](int from, int to) {
    const Vec3 d = *p[to] - *p[from];
    return exit_parameter((*p[from] - center).dot(d), d.squaredNorm(), d2[from] - r2);
  };
  const double t_i = one ? exit_from(k, i) : exit_from(i, k);
  const double t_j = one ? exit_from(k, j) : exit_from(j, k);
  return cut_triangle_ball_area(*p[k], *p[i], *p[j], one, d2[i], t_i, t_j, 0.5 * len, n / len, center, radius);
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
