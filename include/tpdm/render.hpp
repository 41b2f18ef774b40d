// Pictures of distance maps without a display: a software rasteriser
// (z-buffer, per-vertex values interpolated then coloured, smooth shading so
// that the shape reads), a colour bar with its values and a title line, as a
// PNG (docs/choices.md, "Pictures"). The same input gives the same bytes,
// whatever the thread count.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tpdm/colormap.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

// 8-bit RGB, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width * height
  Rgb at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Where the camera looks from: along +z (front), -z, -x (left), +x, +y
// (top), -y, (1, 1, 1) (iso), or a grid of all seven.
enum class View { front, back, left, right, top, bottom, iso, all };
std::optional<View> parse_view(std::string_view name);
const char* view_name(View view);

struct RenderOptions {
  int width = 1024, height = 1024;        // of the whole picture, 64 to 8192 each
  View view = View::iso;
  Colormap colormap = Colormap::perceptual;
  std::optional<double> lo, hi;           // the values of the colour bar's ends (default: min(0, min) and the maximum)
  std::string title;                      // a line above the picture ("": none)
  std::string value_name = "LTPDM";       // under the colour bar
  int supersample = 2;                    // samples per pixel along each axis (anti-aliasing), 1 to 4
  bool colour_bar = true;
};

// Throws tpdm::Error (usage) naming an option out of its range.
void validate(const RenderOptions& options);

// The mesh coloured by `values` (one per vertex), or plain grey when they are empty.
Image render_map(const Mesh& mesh, std::span<const double> values, const RenderOptions& options);

// Three panels with one camera: the reference and the distorted mesh shaded
// grey, then the reference coloured by `values` (one per reference vertex).
Image render_side_by_side(const Mesh& reference, const Mesh& distorted, std::span<const double> values,
                          const RenderOptions& options);

// PNG bytes (stb_image_write); written atomically (output.hpp).
std::string encode_png(const Image& image);
void write_png(const Image& image, const std::string& path);

}  // namespace tpdm
