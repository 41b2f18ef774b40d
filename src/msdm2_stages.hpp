// The stages of MSDM2 (msdm2.hpp), one file each: the curvature
// (msdm2_curvature.cpp), the matching and the local statistics
// (msdm2_statistics.cpp); msdm2.cpp runs them over the scales.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm::detail {

// Room for `more` entries after the first `used` of v: the walks' buffers
// only grow, and keep their counts themselves.
template <class T>
inline void room(std::vector<T>& v, std::size_t used, std::size_t more) {
  if (used + more > v.size()) [[unlikely]] v.resize(2 * (used + more));
}

// Per radius (increasing) and vertex, the mean of the two largest principal
// curvatures in absolute value times `unit`: the normal-cycle tensor summed
// over the edges that MEPP2's walk reaches within the radius, over pi r^2.
// The balls of all radii come from one walk. Where unchanged[v] (from
// unchanged_balls at the largest radius, for a mesh of the same triangles
// whose curvatures at the same radii and unit are `known`), known's values.
std::vector<std::vector<double>> msdm2_curvature(const Mesh& mesh, const Adjacency& adjacency,
                                                 std::span<const double> radii, double unit,
                                                 const std::vector<std::vector<double>>* known = nullptr,
                                                 std::span<const std::uint8_t> unchanged = {});

// For n symmetric 3x3 tensors (t[0..5][i]: xx, yy, zz, xy, xz, yz), the mean
// of the two largest eigenvalues in absolute value, times unit, into out.
// Eigen's closed form (SelfAdjointEigenSolver::computeDirect: shift by the
// mean eigenvalue, scale to [-1, 1], the characteristic cubic's trigonometric
// roots, in its order of operations) with tpdm's atan2 (angle.hpp) and cos
// and sin series in place of the C library's, so that the loop vectorises;
// a diagonal tensor gives its diagonal. The same bits in every clone.
void msdm2_mean_of_largest_two(const double* const* t, std::size_t n, double unit, double* out);

// Each vertex of `sampled` on `target`: its closest point, the triangle, and
// the weights of that triangle's three vertices for interpolating a value.
struct Msdm2Match {
  std::vector<Vec3> nearest;
  std::vector<Index> face;
  std::vector<std::array<double, 3>> weight;
};
Msdm2Match msdm2_match(const Mesh& sampled, const Mesh& target, const SurfaceIndex& index, bool barycentric,
                       const Adjacency* target_adjacency = nullptr);

// Adds to local[v], for each used vertex v of `sampled`, its score at each
// scale i: (f1 + f2 + w f3) / (2 + w) from the Gaussian-weighted statistics
// of the curvatures over a ball of radii[i] (increasing). values holds, per
// vertex, its curvature at each scale, then the target's at its match
// (2 x scales numbers). The balls of all scales come from one walk (each
// one's samples are those of MEPP2's walk at its radius).
void msdm2_add_scales(const Mesh& sampled, const Adjacency& adjacency, std::span<const std::uint8_t> used,
                      std::span<const double> values, const Msdm2Match& match, std::span<const double> radii,
                      double structure_weight, std::vector<double>& local);

}  // namespace tpdm::detail
