// Hausdorff and RMS baselines, psychometric fitting, correlations, `eval`.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/evaluation.hpp"
#include "tpdm/io.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/validation.hpp"

using namespace tpdm;

TEST(Validation, PearsonAndSpearmanOnHandComputedData) {
  const std::vector<double> x = {1, 2, 3, 4, 5}, y = {2, 4, 5, 4, 5};
  // Pearson by hand: mean 3 and 4, sxy = 6, sxx = 10, syy = 6 -> 6 / sqrt(60).
  EXPECT_NEAR(pearson(x, y), 6 / std::sqrt(60.0), 1e-15);
  // Ranks of y with ties: 2 -> 1, 4 -> 2.5, 5 -> 4.5.
  EXPECT_EQ(average_ranks(y), (std::vector<double>{1, 2.5, 4.5, 2.5, 4.5}));
  // Spearman: Pearson of (1..5) and those ranks: deviations (-2 -1 0 1 2) and
  // (-2 -0.5 1.5 -0.5 1.5): sxy = 7, sxx = 10, syy = 9 -> 7 / sqrt(90).
  EXPECT_NEAR(spearman(x, y), 7 / std::sqrt(90.0), 1e-15);
  // An exact monotone relation gives 1 (and -1 reversed), whatever its shape.
  const std::vector<double> e = {std::exp(1.0), std::exp(2.0), std::exp(3.0), std::exp(4.0), std::exp(5.0)};
  EXPECT_DOUBLE_EQ(spearman(x, e), 1.0);
  const std::vector<double> r = {5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(spearman(x, r), -1.0);
  // Undefined correlations are NaN, never 0: a constant column, fewer than 2 values.
  EXPECT_TRUE(std::isnan(pearson(x, std::vector<double>(5, 1.0))));
  EXPECT_TRUE(std::isnan(spearman(std::vector<double>{1.0}, std::vector<double>{2.0})));
}

TEST(Validation, PsychometricFitRecoversItsParameters) {
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) {
    x.push_back(0.01 * i);
    y.push_back(normal_cdf(-1.5 + 9.0 * x.back()));
  }
  const PsychometricFit f = fit_psychometric(x, y, 0.0, 1.0);
  EXPECT_TRUE(f.converged);
  EXPECT_NEAR(f.a, -1.5, 1e-6);
  EXPECT_NEAR(f.b, 9.0, 1e-5);
  EXPECT_LT(f.residual, 1e-8);
}