// Eq. 7.
#include "tpdm/psychometric.hpp"

#include <cmath>
#include <numbers>

namespace tpdm {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double psychometric_score(double value, double a, double b) { return normal_cdf(a + b * value); }

}  // namespace tpdm
