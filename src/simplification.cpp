// Quadric-error simplification through meshoptimizer.
#include <meshoptimizer.h>

#include <cmath>
#include <vector>

#include "simplification.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"

namespace tpdm {

namespace {
constexpr Index kUnused = static_cast<Index>(-1);
}

Mesh simplify(const Mesh& mesh, double ratio) {
  if (!(ratio > 0 && ratio <= 1)) throw Error(ErrorCode::usage, "invalid option: simplification ratio must be in (0, 1]");
  return detail::simplify_to(mesh, static_cast<std::size_t>(std::llround(ratio * static_cast<double>(mesh.triangles.size()))));
}

namespace detail {

Mesh simplify_to(const Mesh& mesh, std::size_t triangles, std::vector<Index>* kept_vertices) {
  // Positions relative to the box centre, over its size, so that float keeps
  // their precision at any scale.
  const BoundingBox box = bounding_box(mesh);
  const Vec3 centre = 0.5 * box.min + 0.5 * box.max;
  const double half = (0.5 * box.max - 0.5 * box.min).maxCoeff();
  const double inv = half > 0 ? std::ldexp(1.0, -std::ilogb(half)) : 1.0;
  std::vector<float> positions(3 * mesh.points.size());
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    for (int k = 0; k < 3; ++k) positions[3 * v + k] = static_cast<float>((mesh.points[v][k] - centre[k]) * inv);
  std::vector<unsigned> indices(3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) indices[3 * f + k] = mesh.triangles[f][k];
  const std::size_t target = 3 * triangles;
  std::vector<unsigned> kept(indices.size());
  // target_error 1 (the whole extent): stop on the triangle count, not on the error.
  const std::size_t n = meshopt_simplify(kept.data(), indices.data(), indices.size(), positions.data(),
                                         mesh.points.size(), 3 * sizeof(float), target, 1.0f, 0, nullptr);
  // Compact: only the vertices still used, in their original order, with their exact positions.
  std::vector<Index> remap(mesh.points.size(), kUnused);
  for (std::size_t i = 0; i < n; ++i) remap[kept[i]] = 0;
  Mesh out;
  if (kept_vertices) kept_vertices->clear();
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<Index>(out.points.size());
      out.points.push_back(mesh.points[v]);
      if (kept_vertices) kept_vertices->push_back(static_cast<Index>(v));
    }
  for (std::size_t i = 0; i + 2 < n; i += 3) {
    const Triangle t{remap[kept[i]], remap[kept[i + 1]], remap[kept[i + 2]]};
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) out.triangles.push_back(t);
  }
  if (out.triangles.empty()) throw Error(ErrorCode::bad_input, "simplification left no triangle");
  return out;
}

}  // namespace detail

}  // namespace tpdm
