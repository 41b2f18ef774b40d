// The per-vertex distance map (paper Fig. 7) as a PLY file that MeshLab
// opens: the reference mesh, a float "quality" per vertex (LTPDM) and
// red/green/blue colours from a colour map (colormap.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tpdm/colormap.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

// Colours of `values` mapped linearly from [lo, hi] onto the colour map.
std::vector<Rgb> colourise(const std::vector<double>& values, double lo, double hi,
                           Colormap map = Colormap::perceptual);

// Binary little-endian PLY with x, y, z, quality, red, green, blue, written
// atomically. Throws tpdm::Error (output) when the file cannot be written.
void write_distance_map(const Mesh& mesh, const std::vector<double>& values, double lo, double hi,
                        const std::string& path, Colormap map = Colormap::perceptual);

}  // namespace tpdm
