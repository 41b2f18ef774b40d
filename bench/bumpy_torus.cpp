#include "bumpy_torus.hpp"

#include <cmath>
#include <numbers>

namespace tpdm::bench {

Mesh bumpy_torus(int nu, int nv, double phase) {
  constexpr double pi = std::numbers::pi;
  Mesh m;
  m.points.reserve(static_cast<std::size_t>(nu) * nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * pi * (i + phase + 0.5 * (j % 2)) / nu;
      const double v = 2 * pi * (j + phase) / nv;
      const double r = 1.0 + 0.08 * std::sin(5 * u) * std::cos(3 * v) + 0.01 * std::sin(41 * u) * std::sin(23 * v);
      m.points.emplace_back((3 + r * std::cos(v)) * std::cos(u), (3 + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return static_cast<Index>((j % nv) * nu + (i % nu)); };
  m.triangles.reserve(2 * m.points.size());
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return m;
}

Mesh bumpy_torus_of_size(std::size_t n, double resolution_scale, double phase) {
  int nv = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n) / 4.0) * resolution_scale));
  nv += nv % 2;  // even, so that the offset rows close up
  return bumpy_torus(4 * nv, nv, phase);
}

}  // namespace tpdm::bench
