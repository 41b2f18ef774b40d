#include "tpdm/distance_map.hpp"

#include <algorithm>
#include <cmath>

#include "tpdm/output.hpp"
#include "writing_detail.hpp"

namespace tpdm {

Rgb colour_ramp(double t) {
  // Piecewise linear through blue, cyan, green, yellow, red ("jet" without the dark ends).
  static const double stops[5][3] = {{0, 0, 255}, {0, 255, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};
  if (!(t > 0)) t = 0;  // also maps NaN to the low end
  if (t > 1) t = 1;
  const double x = t * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double f = x - i;
  Rgb c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
  return c;
}

std::vector<Rgb> colourise(const std::vector<double>& values, double lo, double hi) {
  std::vector<Rgb> out(values.size());
  const double span = hi - lo;
  for (std::size_t i = 0; i < values.size(); ++i)
    out[i] = colour_ramp(span > 0 ? (values[i] - lo) / span : 0.0);
  return out;
}

void write_distance_map(const Mesh& mesh, const std::vector<double>& values, double lo, double hi,
                        const std::string& path) {
  std::vector<float> quality(values.begin(), values.end());
  const std::vector<Rgb> colours = colourise(values, lo, hi);
  detail::PlyVertexExtras extras;
  extras.quality = &quality;
  extras.colours = &colours;
  extras.float_coordinates = true;
  write_file_atomic(path, detail::encode_ply(mesh, true, extras));
}

}  // namespace tpdm
