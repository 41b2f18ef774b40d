// The vectorised exp(-x) (src/exp_negative.cpp): within 3 ulp of std::exp
// over the range MSDM2's weights use and beyond, 1 at 0, 0 past exp(-708),
// every length of array (the vectors' tails), the same bits in every width.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "exp_negative.hpp"

using tpdm::detail::exp_negative;

TEST(ExpNegative, WithinThreeUlpOfStdExp) {
  std::vector<double> x;
  for (int i = 0; i <= 200000; ++i) x.push_back(700.0 * i / 200000 + 1e-3 * (i % 7));
  std::vector<double> y = x;
  exp_negative(y.data(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = std::exp(-x[i]);
    ASSERT_LE(std::abs(y[i] - e), 3 * std::numeric_limits<double>::epsilon() * e) << "x = " << x[i];
  }
}

TEST(ExpNegative, EndsOfTheRange) {
  std::vector<double> x = {0.0, 1e-300, 708.0, 709.0, 1e6, INFINITY};
  exp_negative(x.data(), x.size());
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[1], 1.0);
  EXPECT_NEAR(x[2], std::exp(-708.0), 1e-15 * std::exp(-708.0));
  EXPECT_EQ(x[3], 0.0);
  EXPECT_EQ(x[4], 0.0);
  EXPECT_EQ(x[5], 0.0);
}

TEST(ExpNegative, EveryLengthTheSameBitsAndNothingBeyondIt) {
  double one = 0.5;
  exp_negative(&one, 1);
  EXPECT_LE(std::abs(one - std::exp(-0.5)), 3 * std::numeric_limits<double>::epsilon());
  for (std::size_t n = 0; n <= 19; ++n) {
    std::vector<double> x(n + 3, 0.5);
    x[n] = x[n + 1] = x[n + 2] = -7.0;  // past the end: left as they are
    exp_negative(x.data(), n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(x[i], one) << n;  // in a vector or in the tail alike
    EXPECT_EQ(x[n], -7.0);
    EXPECT_EQ(x[n + 2], -7.0);
  }
}

TEST(ExpNegative, EveryVectorWidthGivesTheSameBits) {
  std::vector<double> x;
  for (int i = 0; i <= 100003; ++i) x.push_back(710.0 * i / 100003 + 1e-9 * (i % 13));
  std::vector<double> two = x;
  tpdm::detail::exp_negative(two.data(), two.size(), 2);
  for (int width : {4, 8}) {
    if (width > tpdm::detail::exp_negative_lanes()) continue;  // not on this processor
    std::vector<double> y = x;
    tpdm::detail::exp_negative(y.data(), y.size(), width);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(y[i], two[i]) << "width " << width << ", x = " << x[i];
  }
  std::vector<double> y = x;
  exp_negative(y.data(), y.size());  // the processor's own width
  EXPECT_EQ(y, two);
}
