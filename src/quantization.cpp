// Uniform scalar quantization of vertex coordinates.
#include <cmath>

#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"

namespace tpdm {

Mesh quantize(const Mesh& mesh, int bits, QuantizeGrid grid) {
  if (bits < 1 || bits > 40) throw Error(ErrorCode::usage, "invalid option: quantization bits must be in [1, 40]");
  const BoundingBox box = bounding_box(mesh);
  const double levels = std::ldexp(1.0, bits);  // 2^bits intervals, 2^bits + 1 levels
  Vec3 step = (box.max - box.min) / levels;
  if (grid == QuantizeGrid::cube) step = Vec3::Constant(step.maxCoeff());
  Mesh out = mesh;
  for (Vec3& p : out.points)
    for (int k = 0; k < 3; ++k)
      if (step[k] > 0) p[k] = box.min[k] + std::round((p[k] - box.min[k]) / step[k]) * step[k];
  return out;
}

}  // namespace tpdm
