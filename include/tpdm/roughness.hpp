// Roughness-based weights of the local tensor distance (paper Section 3.3),
// computed on the reference mesh. Rougher surface -> smaller weight (masking).
//
//   RW_gamma: roughness = circular std of the projected minimum curvature
//             directions of the 1-ring + the same for the maximum directions
//             (axial data: lines, period pi); RW_gamma = 1 where rho < 0.5.
//   RW_kappa: roughness = |H_i - sum_j w_ij H_j / sum_j w_ij| / (H_i + eps),
//             the normalised cotangent Laplacian of the mean curvature
//             H = (kmin + kmax) / 2 (divisive normalisation).
//   rho (eq. 5) = (kmax - kmin) / (kmax + kmin + eps).
// Each roughness is mapped linearly to [weight_min, weight_max]: the
// low_percentile of the reference's values to weight_max, the
// high_percentile to weight_min, clamped outside (docs/choices.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/curvature_tensor.hpp"

namespace tpdm {

struct RoughnessOptions {
  double epsilon = 0;                 // eq. 3 / 5 stabilisation constant (absolute)
  double anisotropy_threshold = 0.5;  // eq. 5: below it, RW_gamma = 1
  double weight_min = 0.1;            // eq. 4: RW in [weight_min, weight_max]
  double weight_max = 1.0;
  double low_percentile = 5;          // roughness mapped to weight_max
  double high_percentile = 95;        // roughness mapped to weight_min
};

struct RoughnessWeights {
  std::vector<double> anisotropy;            // rho, eq. 5
  std::vector<double> direction_roughness;   // before mapping (RW_gamma)
  std::vector<double> curvature_roughness;   // before mapping (RW_kappa)
  std::vector<double> rw_gamma, rw_kappa;    // mapped weights
  std::vector<double> weight() const;        // RW_gamma * RW_kappa, eq. 4
};

// Eq. 5.
double anisotropy(double kmin, double kmax, double epsilon);

// Axial (period pi) circular standard deviation of angles given as the sums
// of cos(2 phi) and sin(2 phi) over n samples: sqrt(-2 ln R) / 2.
double axial_circular_std(double sum_cos2, double sum_sin2, std::size_t n);

// Cotangent weight of every edge: (cot alpha + cot beta) / 2 over the
// triangles that use it, clamped at zero.
std::vector<double> cotangent_weights(const Mesh& mesh, const Adjacency& adjacency);

// Raw roughness values (before mapping).
// `normal`: the vertex normals (vertex_normals), for the tangent planes.
std::vector<double> direction_roughness(const Adjacency& adjacency, const CurvatureField& field,
                                        std::span<const Vec3> normal);
std::vector<double> curvature_roughness(const Adjacency& adjacency, const CurvatureField& field,
                                        const std::vector<double>& cot_weights, double epsilon);

// Linear map of roughness to weights (rougher -> smaller) over the values
// whose mask entry is set; a degenerate range maps everything to weight_max.
std::vector<double> roughness_to_weight(std::span<const double> roughness, std::span<const std::uint8_t> mask,
                                        const RoughnessOptions& options);

RoughnessWeights roughness_weights(const Mesh& mesh, const Adjacency& adjacency, const CurvatureField& field,
                                   const RoughnessOptions& options);

}  // namespace tpdm
