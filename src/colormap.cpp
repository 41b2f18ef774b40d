#include "tpdm/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace tpdm {

namespace {

constexpr std::uint8_t kPerceptual[256][3] = {
#include "colormap_table.inc"
};

}  // namespace

std::optional<Colormap> parse_colormap(std::string_view name) {
  if (name == "perceptual") return Colormap::perceptual;
  if (name == "jet") return Colormap::jet;
  if (name == "gray" || name == "grey") return Colormap::gray;
  return std::nullopt;
}

const char* colormap_name(Colormap map) {
  switch (map) {
    case Colormap::perceptual: return "perceptual";
    case Colormap::jet: return "jet";
    case Colormap::gray: return "gray";
  }
  return "?";
}

Rgb colour_of(Colormap map, double t) {
  if (!(t > 0)) t = 0;  // NaN too
  if (t > 1) t = 1;
  switch (map) {
    case Colormap::perceptual: {
      const double x = t * 255.0;
      const int i = std::min(254, static_cast<int>(x));
      const double f = x - i;
      Rgb c;
      for (int k = 0; k < 3; ++k)
        c[k] = static_cast<std::uint8_t>(std::lround(kPerceptual[i][k] + f * (kPerceptual[i + 1][k] - kPerceptual[i][k])));
      return c;
    }
    case Colormap::jet: {
      // Piecewise linear through blue, cyan, green, yellow, red ("jet" without the dark ends).
      static const double stops[5][3] = {{0, 0, 255}, {0, 255, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};
      const double x = t * 4.0;
      const int i = std::min(3, static_cast<int>(x));
      const double f = x - i;
      Rgb c;
      for (int k = 0; k < 3; ++k)
        c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
      return c;
    }
    case Colormap::gray: {
      const auto g = static_cast<std::uint8_t>(std::lround(255 * t));
      return {g, g, g};
    }
  }
  return {0, 0, 0};
}

}  // namespace tpdm
