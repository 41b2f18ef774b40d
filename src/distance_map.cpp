#include "tpdm/distance_map.hpp"

#include <algorithm>
#include <cmath>

#include "tpdm/output.hpp"
#include "writing_detail.hpp"

namespace tpdm {

std::vector<Rgb> colourise(const std::vector<double>& values, double lo, double hi, Colormap map) {
  std::vector<Rgb> out(values.size());
  const double span = hi - lo;
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = colour_of(map, span > 0 ? (values[i] - lo) / span : 0.0);
  return out;
}

void write_distance_map(const Mesh& mesh, const std::vector<double>& values, double lo, double hi,
                        const std::string& path, Colormap map) {
  std::vector<float> quality(values.begin(), values.end());
  const std::vector<Rgb> colours = colourise(values, lo, hi, map);
  detail::PlyVertexExtras extras;
  extras.quality = &quality;
  extras.colours = &colours;
  extras.float_coordinates = true;
  write_file_atomic(path, detail::encode_ply(mesh, true, extras));
}

}  // namespace tpdm
