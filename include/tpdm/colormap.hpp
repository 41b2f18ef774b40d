// Colour maps of the distance maps (PLY colours, pictures, reports).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace tpdm {

using Rgb = std::array<std::uint8_t, 3>;

enum class Colormap {
  perceptual,  // tpdm's own, the default: lightness rising steadily in OKLab, violet-blue to yellow (docs/choices.md)
  jet,         // blue, cyan, green, yellow, red: the paper's Fig. 7 and MeshLab's look
  gray,        // black to white
};

std::optional<Colormap> parse_colormap(std::string_view name);  // "perceptual", "jet", "gray"
const char* colormap_name(Colormap map);

// The colour of t in [0, 1] (clamped; NaN is the low end).
Rgb colour_of(Colormap map, double t);

}  // namespace tpdm
