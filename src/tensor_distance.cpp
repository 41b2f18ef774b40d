// Eq. 3 (local tensor distance), and eq. 2 with eq. 4 (LTPDM).
#include "clones.hpp"
#include "tpdm/tensor_distance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "angle.hpp"

namespace tpdm {

namespace {

// Pairs of tensors (reference, distorted) whose eq. 3 is computed together:
// their numbers gathered one array per input, then one loop without
// branches (the atan2 too: angle.hpp).
constexpr std::size_t kPairs = 192;  // a block of 64 vertices, three corners each
struct TensorPairs {
  enum Input { rdmin, rdmax = 3, ddmin = 6, ddmax = 9, rkmin = 12, rkmax, dkmin, dkmax, count };
  double x[count][kPairs];
  void set(std::size_t m, const Principal& r, const Principal& d) {
    for (int c = 0; c < 3; ++c) {
      x[rdmin + c][m] = r.dmin[c], x[rdmax + c][m] = r.dmax[c];
      x[ddmin + c][m] = d.dmin[c], x[ddmax + c][m] = d.dmax[c];
    }
    x[rkmin][m] = r.kmin, x[rkmax][m] = r.kmax, x[dkmin][m] = d.kmin, x[dkmax][m] = d.kmax;
  }
};

// line_angle and michelson_contrast of lane m, with selections.
inline double lane_angle(double ux, double uy, double uz, double vx, double vy, double vz) {
  const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
  return polynomial_atan2(std::sqrt(cx * cx + cy * cy + cz * cz), std::abs(ux * vx + uy * vy + uz * vz));
}
inline double lane_contrast(double k, double k2, double epsilon) {
  const double denom = k + k2 + epsilon;
  const double q = (k - k2) / (denom > 0 ? denom : 1.0);
  return denom > 0 ? std::abs(q) : 0.0;
}

// out[m] = eq. 3 for pair m. Clones for AVX-512, AVX2 and the baseline, the
// same bits in each (no FMA).
TPDM_CLONES
void tensor_distance_kernel(std::size_t n, const TensorPairs& P, double epsilon, double* __restrict out) {
  using I = TensorPairs::Input;
  const auto& x = P.x;
  constexpr double half_pi = std::numbers::pi / 2;
  for (std::size_t m = 0; m < n; ++m) {
    // Minimum-angle correspondence: gamma_min -> gamma'_1, gamma_max -> gamma'_2.
    const double to_min = lane_angle(x[I::rdmin][m], x[I::rdmin + 1][m], x[I::rdmin + 2][m], x[I::ddmin][m],
                                     x[I::ddmin + 1][m], x[I::ddmin + 2][m]);
    const double to_max = lane_angle(x[I::rdmin][m], x[I::rdmin + 1][m], x[I::rdmin + 2][m], x[I::ddmax][m],
                                     x[I::ddmax + 1][m], x[I::ddmax + 2][m]);
    const bool keep = to_min <= to_max;
    const double gx = keep ? x[I::ddmax][m] : x[I::ddmin][m];
    const double gy = keep ? x[I::ddmax + 1][m] : x[I::ddmin + 1][m];
    const double gz = keep ? x[I::ddmax + 2][m] : x[I::ddmin + 2][m];
    const double k1 = keep ? x[I::dkmin][m] : x[I::dkmax][m];
    const double k2 = keep ? x[I::dkmax][m] : x[I::dkmin][m];
    const double theta_min = keep ? to_min : to_max;
    const double theta_max = lane_angle(x[I::rdmax][m], x[I::rdmax + 1][m], x[I::rdmax + 2][m], gx, gy, gz);
    out[m] = theta_min / half_pi * lane_contrast(x[I::rkmin][m], k1, epsilon) +
             theta_max / half_pi * lane_contrast(x[I::rkmax][m], k2, epsilon);
  }
}

}  // namespace

double line_angle(const Vec3& u, const Vec3& v) {
  // atan2 keeps full precision near 0 and pi/2, unlike acos.
  return lane_angle(u[0], u[1], u[2], v[0], v[1], v[2]);
}

double michelson_contrast(double k, double k2, double epsilon) { return lane_contrast(k, k2, epsilon); }

double local_tensor_distance(const Principal& r, const Principal& d, double epsilon) {
  TensorPairs P;
  P.set(0, r, d);
  double out;
  tensor_distance_kernel(1, P, epsilon, &out);
  return out;
}

Principal principal_at(const CurvatureField& field, Index v) {
  return Principal{field.kmin[v], field.kmax[v], field.dmin[v], field.dmax[v]};
}

std::vector<double> local_perceptual_distances(const Mesh& distorted, const CurvatureField& reference_field,
                                               const CurvatureField& distorted_field,
                                               std::span<const SurfacePoint> matches,
                                               std::span<const double> weight, double epsilon,
                                               std::span<const std::uint8_t> active, std::vector<double>* unweighted) {
  const std::size_t nv = reference_field.size();
  constexpr std::size_t kBlock = kPairs / 3;
  const std::size_t blocks = (nv + kBlock - 1) / kBlock;
  std::vector<double> out(nv, 0.0);
  if (unweighted) unweighted->assign(nv, 0.0);
#pragma omp parallel
  {
    TensorPairs P;
    double ltd[kPairs];
#pragma omp for schedule(dynamic, 64)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * kBlock, last = std::min(nv, first + kBlock);
      std::size_t n = 0;
      for (std::size_t i = first; i < last; ++i) {
        if (!active[i] || !std::isfinite(matches[i].distance)) continue;
        const Principal r = principal_at(reference_field, static_cast<Index>(i));
        const Triangle& t = distorted.triangles[matches[i].face];
        for (int k = 0; k < 3; ++k)
          if (matches[i].bary[k] != 0) P.set(n++, r, principal_at(distorted_field, t[k]));
      }
      tensor_distance_kernel(n, P, epsilon, ltd);
      // Eq. 2: the corners' distances by their barycentric weights, in corner order.
      n = 0;
      for (std::size_t i = first; i < last; ++i) {
        if (!active[i] || !std::isfinite(matches[i].distance)) continue;
        double sum = 0;
        for (int k = 0; k < 3; ++k)
          if (matches[i].bary[k] != 0) sum += matches[i].bary[k] * ltd[n++];
        out[i] = weight[i] * sum;
        if (unweighted) (*unweighted)[i] = sum;
      }
    }
  }
  return out;
}

}  // namespace tpdm
