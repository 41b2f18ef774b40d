// Eq. 3 (local tensor distance), and eq. 2 with eq. 4 (LTPDM).
#include "tpdm/tensor_distance.hpp"

#include <cmath>
#include <numbers>

#include "tpdm/angle.hpp"

namespace tpdm {

double line_angle(const Vec3& u, const Vec3& v) {
  // atan2 keeps full precision near 0 and pi/2, unlike acos.
  return polynomial_atan2(u.cross(v).norm(), std::abs(u.dot(v)));
}

double michelson_contrast(double k, double k2, double epsilon) {
  const double denom = k + k2 + epsilon;
  return denom > 0 ? std::abs((k - k2) / denom) : 0.0;
}

double local_tensor_distance(const Principal& r, const Principal& d, double epsilon) {
  // Minimum-angle correspondence: gamma_min -> gamma'_1, gamma_max -> gamma'_2.
  const double to_min = line_angle(r.dmin, d.dmin);
  const double to_max = line_angle(r.dmin, d.dmax);
  const bool keep = to_min <= to_max;
  const Vec3& g2 = keep ? d.dmax : d.dmin;
  const double k1 = keep ? d.kmin : d.kmax;
  const double k2 = keep ? d.kmax : d.kmin;
  const double theta_min = keep ? to_min : to_max;
  const double theta_max = line_angle(r.dmax, g2);
  constexpr double half_pi = std::numbers::pi / 2;
  return theta_min / half_pi * michelson_contrast(r.kmin, k1, epsilon) +
         theta_max / half_pi * michelson_contrast(r.kmax, k2, epsilon);
}

Principal principal_at(const CurvatureField& field, Index v) {
  return Principal{field.kmin[v], field.kmax[v], field.dmin[v], field.dmax[v]};
}

std::vector<double> local_perceptual_distances(const Mesh& distorted, const CurvatureField& reference_field,
                                               const CurvatureField& distorted_field,
                                               std::span<const SurfacePoint> matches,
                                               std::span<const double> weight, double epsilon,
                                               std::span<const std::uint8_t> active) {
  const std::size_t nv = reference_field.size();
  std::vector<double> out(nv, 0.0);
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::size_t i = 0; i < nv; ++i) {
    if (!active[i] || !std::isfinite(matches[i].distance)) continue;
    const Principal r = principal_at(reference_field, static_cast<Index>(i));
    const SurfacePoint& m = matches[i];
    const Triangle& t = distorted.triangles[m.face];
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      if (m.bary[k] == 0) continue;
      sum += m.bary[k] * local_tensor_distance(r, principal_at(distorted_field, t[k]), epsilon);
    }
    out[i] = weight[i] * sum;
  }
  return out;
}

}  // namespace tpdm
