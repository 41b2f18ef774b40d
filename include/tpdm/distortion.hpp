// Distortions used to test the metric and in the demo: uniform noise, on the
// whole mesh or restricted to its smooth or rough half (paper Fig. 1; the
// masking database is made this way).
#pragma once

#include <cstdint>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm {

enum class Region { all, smooth, rough };
enum class NoiseDirection { normal, random, xyz };
enum class NoiseScale { diagonal, centroid };

struct NoiseOptions {
  double amplitude = 0.001;  // A: displacement u * A * d, u uniform in [-1, 1]
  NoiseDirection direction = NoiseDirection::normal;
  NoiseScale scale = NoiseScale::diagonal;  // d: bounding-box diagonal or mean distance to the centroid
  Region region = Region::all;
  std::uint64_t seed = 1;
};

// Roughness per vertex, the one behind the metric's masking weights:
// 1 - RW_gamma * RW_kappa at the given radius ratio (0 smoothest, 0.99
// roughest), then averaged `smoothing` times over the 1-ring.
std::vector<double> vertex_roughness(const Mesh& mesh, double radius_ratio = 0.005, int smoothing = 0);

// Ring averages applied before the halves of select_region are taken.
inline constexpr int kRegionSmoothing = 5;

// selected[v] = 1 for the vertices of `region`: all referenced vertices, or
// the half with the lowest (smooth) or highest (rough) roughness, smoothed
// kRegionSmoothing times so that the halves are patches of the surface.
std::vector<std::uint8_t> select_region(const Mesh& mesh, Region region, double radius_ratio = 0.005);

// Moves every selected vertex; reproducible for a given seed, whatever the
// thread count or the order of evaluation.
Mesh add_noise(const Mesh& mesh, const NoiseOptions& options);

// Uniform double in [0, 1) from (seed, stream, index): a counter-based
// generator (splitmix64), independent of evaluation order.
double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

}  // namespace tpdm
