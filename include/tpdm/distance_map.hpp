// The per-vertex distance map (paper Fig. 7) as a PLY file that MeshLab
// opens: the reference mesh, a float "quality" per vertex (LTPDM) and
// red/green/blue colours from a blue-to-red ramp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm {

using Rgb = std::array<std::uint8_t, 3>;

// Ramp from blue (t = 0) through cyan, green and yellow to red (t = 1);
// t is clamped to [0, 1].
Rgb colour_ramp(double t);

// Colours of `values` mapped linearly from [lo, hi] onto the ramp.
std::vector<Rgb> colourise(const std::vector<double>& values, double lo, double hi);

// Binary little-endian PLY with x, y, z, quality, red, green, blue.
// Throws tpdm::Error (output) when the file cannot be written.
void write_distance_map(const Mesh& mesh, const std::vector<double>& values, double lo, double hi,
                        const std::string& path);

}  // namespace tpdm
