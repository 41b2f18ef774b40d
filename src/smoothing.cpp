// Taubin lambda/mu smoothing (Taubin 1995), umbrella Laplacian.
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"

namespace tpdm {

Mesh taubin_smooth(const Mesh& mesh, const TaubinOptions& o) {
  if (o.iterations < 0) throw Error(ErrorCode::usage, "invalid option: Taubin iterations must be >= 0");
  const Adjacency adj = build_adjacency(mesh);
  const std::vector<std::uint8_t> sel = select_region(mesh, o.region);
  Mesh out = mesh;
  std::vector<Vec3> next(mesh.points.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(mesh.points.size());
  for (int it = 0; it < 2 * o.iterations; ++it) {
    const double factor = it % 2 == 0 ? o.lambda : o.mu;
#pragma omp parallel for schedule(static, 4096)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const Index v = static_cast<Index>(i);
      const auto ring = adj.neighbours(v);
      next[v] = out.points[v];
      if (!sel[v] || ring.empty()) continue;
      Vec3 mean = Vec3::Zero();
      for (Index w : ring) mean += out.points[w];
      mean /= static_cast<double>(ring.size());
      next[v] += factor * (mean - out.points[v]);
    }
    out.points.swap(next);
  }
  return out;
}

}  // namespace tpdm
