// Benchmark input: a smooth closed surface with detail at any size.
#pragma once

#include "tpdm/mesh.hpp"

namespace tpdm::bench {

// Torus (ring radius 3, tube radius 1) whose tube radius carries two
// sinusoidal bumps, a large and a fine one; nu x nv vertices, alternate rows
// offset by half a cell. `phase` shifts the sampling (re-triangulation).
Mesh bumpy_torus(int nu, int nv, double phase = 0.0);

// nu x nv with nu = 4 nv and about n vertices.
Mesh bumpy_torus_of_size(std::size_t n, double resolution_scale = 1.0, double phase = 0.0);

}  // namespace tpdm::bench
