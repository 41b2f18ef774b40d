// The closest point of a triangle to p, exact in double precision (Ericson's
// region test): the squared distance, and the barycentric weights in bary.
// Inline for the searches' inner loops; closest_point_on_triangle
// (matching.hpp) is the public name.
#pragma once

#include <algorithm>
#include <array>

#include "tpdm/mesh.hpp"

namespace tpdm::detail {

inline double closest_point(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, std::array<double, 3>& bary) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    bary = {1, 0, 0};
    return ap.squaredNorm();
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    bary = {0, 1, 0};
    return bp.squaredNorm();
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    bary = {1 - v, v, 0};
    return (p - (a + v * ab)).squaredNorm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    bary = {0, 0, 1};
    return cp.squaredNorm();
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    bary = {1 - w, 0, w};
    return (p - (a + w * ac)).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary = {0, 1 - w, w};
    return (p - (b + w * (c - b))).squaredNorm();
  }
  if (!(va + vb + vc > 0)) {  // degenerate triangle: the closest of its edges
    std::array<double, 3> best{1, 0, 0};
    double d2 = ap.squaredNorm();
    const Vec3* v[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      const Vec3& p0 = *v[k];
      const Vec3 e = *v[(k + 1) % 3] - p0;
      const double len2 = e.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - p0).dot(e) / len2, 0.0, 1.0) : 0.0;
      const double dk = (p - (p0 + t * e)).squaredNorm();
      if (dk < d2) {
        d2 = dk;
        best = {0, 0, 0};
        best[k] = 1 - t;
        best[(k + 1) % 3] = t;
      }
    }
    bary = best;
    return d2;
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  bary = {1 - v - w, v, w};
  return (p - (a + v * ab + w * ac)).squaredNorm();
}

}  // namespace tpdm::detail
