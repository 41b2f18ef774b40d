// Global distance (paper Section 3.4, eq. 6): area-weighted Minkowski pooling
//
//   TPDM = ( sum_i w_i |LTPDM_i|^p )^(1/p),  w_i = s_i / sum_j s_j,
//
// s_i one third of the area of the triangles around vertex i, p = 2.5.
#pragma once

#include <span>

namespace tpdm {

// Summed in fixed blocks, so that the value does not depend on the thread count.
double minkowski_pooling(std::span<const double> values, std::span<const double> vertex_area, double p);

}  // namespace tpdm
