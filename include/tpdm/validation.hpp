// Agreement of a metric with subjective scores (paper Section 4.1): the
// psychometric fit of eq. 7, and the Pearson (PLCC) and Spearman (SROCC)
// correlations of Tables 2 to 5.
#pragma once

#include <span>
#include <vector>

namespace tpdm {

struct PsychometricFit {
  double a = 0, b = 0;
  double residual = 0;  // root mean square of y - Phi(a + b x)
  bool converged = false;
};

// Non-linear least squares (Levenberg-Marquardt) of y ~ Phi(a + b x), from
// the starting point (a0, b0). y must lie in [0, 1] (normalised MOS).
PsychometricFit fit_psychometric(std::span<const double> x, std::span<const double> y, double a0 = -1.14,
                                 double b0 = 11.47);

// Pearson linear correlation; NaN where it is undefined (fewer than 2
// values, or either side constant).
double pearson(std::span<const double> x, std::span<const double> y);

// Ranks from 1, ties given the average of their ranks.
std::vector<double> average_ranks(std::span<const double> x);

// Spearman rank-order correlation: Pearson of the average ranks (NaN where undefined).
double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace tpdm
