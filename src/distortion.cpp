#include "tpdm/distortion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "tpdm/adjacency.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/roughness.hpp"
#include "counter_random.hpp"
#include "scaling.hpp"

namespace tpdm {

double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return detail::uniform01_hashed(detail::splitmix64(seed), stream, index);
}

std::vector<double> vertex_roughness(const Mesh& mesh, double radius_ratio, int smoothing) {
  const Adjacency adj = build_adjacency(mesh);
  const CurvatureField field = curvature_tensors(mesh, adj, radius_ratio * box_diagonal(mesh));
  RoughnessOptions ro;
  ro.epsilon = CompareOptions{}.epsilon_ratio * average_mean_curvature(field, referenced_vertices(mesh));
  const std::vector<double> w = roughness_weights(mesh, adj, field, ro).weight();
  std::vector<double> r(w.size());
  for (std::size_t v = 0; v < w.size(); ++v) r[v] = 1.0 - w[v];
  // Averaged over the 1-ring `smoothing` times: regions become patches of
  // the surface rather than scattered vertices (docs/choices.md).
  std::vector<double> next(r.size());
  for (int it = 0; it < smoothing; ++it) {
    for (std::size_t v = 0; v < r.size(); ++v) {
      double sum = r[v];
      for (Index j : adj.neighbours(static_cast<Index>(v))) sum += r[j];
      next[v] = sum / static_cast<double>(1 + adj.neighbours(static_cast<Index>(v)).size());
    }
    r.swap(next);
  }
  return r;
}

std::vector<std::uint8_t> select_region(const Mesh& mesh, Region region, double radius_ratio) {
  const std::vector<std::uint8_t> used = referenced_vertices(mesh);
  if (region == Region::all) return used;
  const std::vector<double> rough = vertex_roughness(mesh, radius_ratio, kRegionSmoothing);
  std::vector<Index> order;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) order.push_back(static_cast<Index>(v));
  // Ties broken by index, so that the halves are well defined.
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return rough[a] != rough[b] ? rough[a] < rough[b] : a < b;
  });
  std::vector<std::uint8_t> sel(used.size(), 0);
  const std::size_t half = order.size() / 2;
  if (region == Region::smooth)
    for (std::size_t k = 0; k < half; ++k) sel[order[k]] = 1;
  else
    for (std::size_t k = order.size() - half; k < order.size(); ++k) sel[order[k]] = 1;
  return sel;
}

Mesh add_noise(const Mesh& mesh, const NoiseOptions& o) {
  // Far from unit size: on a copy scaled by 2^-k (the noise is relative), scaled back.
  if (const int k = detail::normalising_exponent(mesh); k != 0) return detail::scaled(add_noise(detail::scaled(mesh, k), o), -k);
  const std::vector<std::uint8_t> sel = select_region(mesh, o.region);
  double d = bounding_box(mesh).diagonal();
  if (o.scale == NoiseScale::centroid) {
    Vec3 c = Vec3::Zero();
    std::size_t n = 0;
    const auto used = referenced_vertices(mesh);
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
      if (used[v]) {
        c += mesh.points[v];
        ++n;
      }
    c /= static_cast<double>(std::max<std::size_t>(n, 1));
    double s = 0;
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
      if (used[v]) s += (mesh.points[v] - c).norm();
    d = s / static_cast<double>(std::max<std::size_t>(n, 1));
  }
  const std::vector<Vec3> normal = vertex_normals(mesh);
  Mesh out = mesh;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (!sel[v]) continue;
    auto u = [&](std::uint64_t stream) { return 2.0 * uniform01(o.seed, stream, v) - 1.0; };
    switch (o.direction) {
      case NoiseDirection::normal:
        out.points[v] += u(0) * o.amplitude * d * normal[v];
        break;
      case NoiseDirection::random: {
        // Uniform direction on the sphere (Archimedes), uniform signed length.
        const double z = u(1);
        const double phi = std::numbers::pi * u(2);
        const double rxy = std::sqrt(std::max(0.0, 1 - z * z));
        out.points[v] += u(0) * o.amplitude * d * Vec3(rxy * std::cos(phi), rxy * std::sin(phi), z);
        break;
      }
      case NoiseDirection::xyz:
        for (int k = 0; k < 3; ++k) out.points[v][k] += u(3 + static_cast<std::uint64_t>(k)) * o.amplitude * d;
        break;
    }
  }
  return out;
}

}  // namespace tpdm

namespace tpdm {

double rms_displacement(const Mesh& before, const Mesh& after) {
  double s = 0;
  for (std::size_t v = 0; v < before.points.size(); ++v) s += (after.points[v] - before.points[v]).squaredNorm();
  return std::sqrt(s / static_cast<double>(before.points.size()));
}

Mesh apply(const Mesh& mesh, const DistortionStep& step) {
  switch (step.kind) {
    case DistortionStep::Kind::noise: return add_noise(mesh, step.noise);
    case DistortionStep::Kind::taubin: return taubin_smooth(mesh, step.taubin);
    case DistortionStep::Kind::quantize: return quantize(mesh, step.bits, step.grid);
    case DistortionStep::Kind::simplify: return simplify(mesh, step.ratio);
  }
  return mesh;
}

}  // namespace tpdm
