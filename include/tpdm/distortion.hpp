// The standard distortions of the subjective databases: uniform noise and
// Taubin smoothing, on the whole mesh or restricted to its smooth or rough
// half (paper Fig. 1; the masking database is made this way), coordinate
// quantization, and quadric-error simplification.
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

// Taubin lambda/mu smoothing with the umbrella (uniform) Laplacian: each
// iteration moves every selected vertex by lambda * L, then by mu * L.
struct TaubinOptions {
  int iterations = 10;
  double lambda = 0.5;
  double mu = -0.53;
  Region region = Region::all;
};
Mesh taubin_smooth(const Mesh& mesh, const TaubinOptions& options);

// Quantization to `bits` bits per coordinate. per_axis: on each axis the
// step is that axis's bounding-box extent / 2^bits (MEPP's convention);
// cube: one step, the longest side / 2^bits, for all axes (mesh codecs).
// Every coordinate is rounded to the nearest level.
enum class QuantizeGrid { per_axis, cube };
Mesh quantize(const Mesh& mesh, int bits, QuantizeGrid grid = QuantizeGrid::per_axis);

// Keeps about `ratio` of the triangles with meshoptimizer's quadric-error
// edge-collapse simplifier; the result has a new connectivity and no
// unreferenced vertices. The simplifier may stop short of the target where
// collapses would break the topology.
Mesh simplify(const Mesh& mesh, double ratio);

// One distortion of a `tpdm degrade` chain.
struct DistortionStep {
  enum class Kind { noise, taubin, quantize, simplify } kind;
  NoiseOptions noise;
  TaubinOptions taubin;
  int bits = 12;
  QuantizeGrid grid = QuantizeGrid::per_axis;
  double ratio = 0.5;
};
Mesh apply(const Mesh& mesh, const DistortionStep& step);

// RMS distance moved by the vertices from `before` to `after` (same vertex count).
double rms_displacement(const Mesh& before, const Mesh& after);

// Uniform double in [0, 1) from (seed, stream, index): a counter-based
// generator (splitmix64), independent of evaluation order.
double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

}  // namespace tpdm
