// Scale-free numerics: meshes far from unit size are computed on a copy
// scaled by a power of two (exact), so that no product of coordinates
// underflows or overflows (docs/choices.md, "Scale").
#pragma once

#include <cmath>

#include "tpdm/mesh.hpp"

namespace tpdm::detail {

// Meshes whose largest extent lies within 2^-kScaleWindow .. 2^kScaleWindow
// are computed as they are: nothing in the pipeline under- or overflows there,
// and scaling by a power of two would change no bit of the results.
inline constexpr int kScaleWindow = 40;

// k such that the mesh's used vertices scaled by 2^-k have their largest
// extent in [1, 2); 0 when that extent is within the window (or zero).
int normalising_exponent(const Mesh& mesh);

// A copy with every point multiplied by 2^-k (exact).
Mesh scaled(const Mesh& mesh, int k);

// Largest |coordinate| of the used vertices.
double largest_coordinate(const Mesh& mesh);

// Throws tpdm::Error (bad_input) when `distorted`, scaled like the reference
// (by 2^-k), has coordinates beyond 2^200: no comparison can mean anything.
void check_relative_size(const Mesh& distorted, int k);

}  // namespace tpdm::detail
