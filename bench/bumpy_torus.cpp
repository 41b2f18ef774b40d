#include "bumpy_torus.hpp"

#include <cmath>

#include "surfaces.hpp"

namespace tpdm::bench {

namespace {
double bumps(double u, double v) {
  return 1.0 + 0.08 * std::sin(5 * u) * std::cos(3 * v) + 0.01 * std::sin(41 * u) * std::sin(23 * v);
}
}  // namespace

Mesh bumpy_torus(int nu, int nv, double phase) { return test::torus(3.0, 1.0, nu, nv, phase, bumps); }

Mesh bumpy_torus_of_size(std::size_t n, double resolution_scale, double phase) {
  int nv = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n) / 4.0) * resolution_scale));
  nv += nv % 2;  // even, so that the offset rows close up
  return bumpy_torus(4 * nv, nv, phase);
}

}  // namespace tpdm::bench
