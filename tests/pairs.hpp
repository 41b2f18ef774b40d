// Pairs of meshes that several tests compare: Bimba, noisy copies of a mesh,
// rigid motions, and the same surface with its vertices and faces reordered.
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

namespace tpdm::test {

inline const Mesh& bimba() {
  static const Mesh m = read_mesh(TPDM_REPO_DATA "/bimba.off");
  return m;
}

inline Mesh noisy(const Mesh& m, double amplitude, Region region = Region::all, std::uint64_t seed = 3) {
  NoiseOptions o;
  o.amplitude = amplitude;
  o.region = region;
  o.seed = seed;
  return add_noise(m, o);
}

inline Mesh transformed(const Mesh& m, const Eigen::Affine3d& t) {
  Mesh out = m;
  for (Vec3& p : out.points) p = t * p;
  return out;
}

// New vertex order and face order (and rotated corners), same surface.
inline Mesh permuted(const Mesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Index> perm(m.points.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);  // old -> new
  Mesh out;
  out.points.resize(m.points.size());
  for (std::size_t v = 0; v < m.points.size(); ++v) out.points[perm[v]] = m.points[v];
  for (const Triangle& t : m.triangles) {
    const int r = static_cast<int>(rng() % 3);
    out.triangles.push_back({perm[t[r]], perm[t[(r + 1) % 3]], perm[t[(r + 2) % 3]]});
  }
  std::shuffle(out.triangles.begin(), out.triangles.end(), rng);
  return out;
}

inline double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace tpdm::test
