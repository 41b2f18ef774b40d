// Eq. 6.
#include "tpdm/pooling.hpp"

#include <Eigen/Core>
#include <cmath>

#include "ordered_sum.hpp"

namespace tpdm {

double minkowski_pooling(std::span<const double> values, std::span<const double> vertex_area, double p) {
  // x: sum of area * |LTPDM|^p, y: sum of area.
  const Eigen::Vector2d sum = ordered_sum(values.size(), Eigen::Vector2d(0, 0), [&](Eigen::Vector2d& s, std::size_t i) {
    s[1] += vertex_area[i];
    if (values[i] != 0) s[0] += vertex_area[i] * std::pow(std::abs(values[i]), p);
  });
  return sum[1] > 0 && sum[0] > 0 ? std::pow(sum[0] / sum[1], 1.0 / p) : 0.0;
}

}  // namespace tpdm
