// Local tensor distance (paper Section 3.2, eq. 3) and the local perceptual
// distance map LTPDM (eq. 2 with eq. 4).
//
//   LTD = theta_min / (pi/2) * delta_kmin + theta_max / (pi/2) * delta_kmax
//
// gamma_min of the reference is paired with the principal direction of the
// distorted tensor closest to it (minimum angle between lines), gamma_max
// with the other one; amplitudes follow their directions. theta are angles
// between lines, in [0, pi/2]; delta is the Michelson-like contrast
// |k - k'| / (k + k' + eps).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tpdm/curvature_tensor.hpp"
#include "tpdm/matching.hpp"

namespace tpdm {

// Angle between the lines spanned by u and v, in [0, pi/2].
double line_angle(const Vec3& u, const Vec3& v);

// Michelson-like contrast of eq. 3; 0 when both amplitudes and eps are 0.
double michelson_contrast(double k, double k2, double epsilon);

// Eq. 3 between reference tensor r and distorted tensor d.
double local_tensor_distance(const Principal& r, const Principal& d, double epsilon);

Principal principal_at(const CurvatureField& field, Index v);

// Eq. 2 with eq. 4: LTPDM_i = sum_k b_k * weight_i * LTD(v_i, v'_k) for each
// active reference vertex i (others get 0). `weight` is RW_gamma * RW_kappa.
// `unweighted`, when given, gets sum_k b_k LTD(v_i, v'_k) (eq. 2 before eq. 4).
std::vector<double> local_perceptual_distances(const Mesh& distorted, const CurvatureField& reference_field,
                                               const CurvatureField& distorted_field,
                                               std::span<const SurfacePoint> matches,
                                               std::span<const double> weight, double epsilon,
                                               std::span<const std::uint8_t> active,
                                               std::vector<double>* unweighted = nullptr);

}  // namespace tpdm
