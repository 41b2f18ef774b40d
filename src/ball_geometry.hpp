// Exact pieces of a triangle mesh inside a ball, for eq. 1: the clipped
// length of an edge and the area of a triangle inside the ball.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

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
// Written with selections only, so that loops over it vectorise.
inline double exit_parameter(double b, double a, double c) {
  const double disc = b * b - a * c;
  const double s = std::sqrt(disc > 0 ? disc : 0.0);
  const bool away = b > 0;
  const double t = (away ? -c : s - b) / (away ? b + s : a);
  const double lo = t > 0 ? t : 0.0;
  return lo < 1 ? lo : 1.0;
}

// The terms of exit_parameter for the segment from p (inside) to q.
struct ExitTerms {
  Vec3 d;          // q - p
  double b, a, c;  // m.d, |d|^2, |m|^2 - r^2 with m = p - centre
};
inline ExitTerms exit_terms(const Vec3& p, const Vec3& q, const Vec3& center, double r2) {
  const Vec3 d = q - p, m = p - center;
  return {d, m.dot(d), d.squaredNorm(), m.squaredNorm() - r2};
}
inline double exit_parameter(const ExitTerms& e) { return exit_parameter(e.b, e.a, e.c); }

// The lone vertex of a triangle with one or two vertices inside, from the
// mask of its vertices inside (bit k for vertex k): the one inside when one
// is (one_inside), the one outside when two are.
struct LoneVertex {
  int k;
  bool one_inside;
};
inline LoneVertex lone_vertex(int mask) {
  constexpr int kLone[8] = {0, 0, 1, 2, 2, 1, 0, 0};
  return {kLone[mask & 7], mask == 1 || mask == 2 || mask == 4};
}

// The same for n segments at once (the ~70 edges that leave a ball): the
// same bits, in a loop without branches (vectorised, AVX-512 or AVX2 where there is).
void exit_parameters(std::size_t n, const double* b, const double* a, const double* c, double* t);

// Area inside the ball of a triangle that the sphere cuts, seen from its lone
// vertex k: inside with the two others outside (one_inside), or outside with
// the two others inside; (k, i, j) run in the triangle's order. t_i and t_j
// are the exit parameters of the crossing edges k-i and k-j, each from its
// end inside. With |f| and n the triangle's area and unit normal, from
// (p_i - p_k) x (p_j - p_k), the part inside is the polygon cut at the two
// exit points X, Y, |f| t_i t_j (one vertex inside) or
// |f| (1 - (1 - t_i)(1 - t_j)) (two inside), plus the circular segment
// between the chord XY and the arc,
//   rho^2 (asin s - s sqrt(1 - s^2)),  s = |XY| / (2 rho),  rho^2 = r^2 - h^2,
// or the disk less it when the disk's centre lies beyond the chord. Falls
// back to triangle_ball_area where the sphere cuts the far edge i-j too.
double cut_triangle_ball_area(const Vec3& pk, const Vec3& pi, const Vec3& pj, bool one_inside, double t_i,
                              double t_j, const Vec3& center, double radius);

// Many cut triangles at once (the ~70 of a ball), one lane per input: the
// same numbers as cut_triangle_ball_area, computed for all of them in loops
// without branches (vectorised, with AVX-512 or AVX2 where the processor has it).
class CutTriangleBatch {
 public:
  void reserve(std::size_t n);  // room for n triangles (what the lanes held is not kept when they grow)
  void set(std::size_t m, const Vec3& pk, const Vec3& pi, const Vec3& pj, bool one_inside, double t_i, double t_j) {
    double* const p = lanes_.data() + m;
    const std::size_t c = capacity_;
    p[kx * c] = pk[0], p[ky * c] = pk[1], p[kz * c] = pk[2];
    p[ix * c] = pi[0], p[iy * c] = pi[1], p[iz * c] = pi[2];
    p[jx * c] = pj[0], p[jy * c] = pj[1], p[jz * c] = pj[2];
    p[ti * c] = t_i, p[tj * c] = t_j, p[one * c] = one_inside ? 1.0 : 0.0;
  }
  // out[m] = the area inside the ball of triangle m, for m < n; whole[m],
  // where asked for, the triangle's area (as the kernel computed it).
  void areas(std::size_t n, const Vec3& center, double radius, double* out, double* whole = nullptr);
  bool one_inside(std::size_t m) const { return lanes_[static_cast<std::size_t>(one) * capacity_ + m] > 0; }

  enum Lane { kx, ky, kz, ix, iy, iz, jx, jy, jz, ti, tj, one, lane_count };

 private:
  std::size_t capacity_ = 0;
  std::vector<double> lanes_, pieces_;
  double* lane(int l) { return lanes_.data() + static_cast<std::size_t>(l) * capacity_; }
};

// The same from the triangle alone, with one or two vertices inside.
double cut_triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius);

// Length of segment [p, q] inside the ball.
double segment_ball_length(const Vec3& p, const Vec3& q, const Vec3& center, double radius);

}  // namespace tpdm
