// Eq. 6.
#include "tpdm/pooling.hpp"

#include <cmath>
#include <vector>

namespace tpdm {

double minkowski_pooling(std::span<const double> values, std::span<const double> vertex_area, double p) {
  constexpr std::size_t block = 1 << 14;
  const std::size_t n = values.size();
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<double> num(blocks, 0.0), den(blocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0, a = 0;
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
      a += vertex_area[i];
      if (values[i] != 0) s += vertex_area[i] * std::pow(std::abs(values[i]), p);
    }
    num[b] = s;
    den[b] = a;
  }
  double s = 0, a = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    s += num[b];
    a += den[b];
  }
  return a > 0 && s > 0 ? std::pow(s / a, 1.0 / p) : 0.0;
}

}  // namespace tpdm
