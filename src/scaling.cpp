#include "scaling.hpp"

#include <algorithm>

#include "tpdm/error.hpp"

namespace tpdm::detail {

namespace {

// The box of the used vertices (empty: lo > hi).
void used_box(const Mesh& mesh, Vec3& lo, Vec3& hi) {
  const auto used = referenced_vertices(mesh);
  lo = Vec3::Constant(INFINITY);
  hi = Vec3::Constant(-INFINITY);
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (used[v]) {
      lo = lo.cwiseMin(mesh.points[v]);
      hi = hi.cwiseMax(mesh.points[v]);
    }
}

}  // namespace

int normalising_exponent(const Mesh& mesh) {
  Vec3 lo, hi;
  used_box(mesh, lo, hi);
  if (!(lo[0] <= hi[0])) return 0;
  // Half-differences: finite for any finite coordinates.
  const double half = (0.5 * hi - 0.5 * lo).maxCoeff();
  if (!(half > 0) || !std::isfinite(half)) return 0;
  const int k = std::ilogb(half) + 1;  // extent = 2 half, in [2^k, 2^(k+1))
  return k >= -kScaleWindow && k <= kScaleWindow ? 0 : k;
}

Mesh scaled(const Mesh& mesh, int k) {
  Mesh out;
  out.triangles = mesh.triangles;
  out.points.resize(mesh.points.size());
  const std::size_t n = mesh.points.size();
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) out.points[v][a] = std::ldexp(mesh.points[v][a], -k);
  return out;
}

double largest_coordinate(const Mesh& mesh) {
  Vec3 lo, hi;
  used_box(mesh, lo, hi);
  if (!(lo[0] <= hi[0])) return 0;
  return std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
}

void check_relative_size(const Mesh& distorted, int k) {
  const double largest = std::ldexp(largest_coordinate(distorted), -k);
  if (!(largest <= 0x1p200))
    throw Error(ErrorCode::bad_input,
                "the distorted mesh's coordinates are more than 2^200 times the reference's size: the meshes cannot "
                "be aligned");
}

}  // namespace tpdm::detail
