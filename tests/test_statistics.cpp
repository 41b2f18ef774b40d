// Order statistics and summaries (src/statistics.cpp).
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <numbers>
#include "surfaces.hpp"
#include "tpdm/io.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/roughness.hpp"
#include "tpdm/statistics.hpp"

using namespace tpdm;


TEST(Statistics, PercentileInterpolatesAndHonoursTheMask) {
  const std::vector<double> v = {4, 1, 3, 2, 100};
  const std::vector<std::uint8_t> mask = {1, 1, 1, 1, 0};
  EXPECT_DOUBLE_EQ(percentile(v, 50, mask), 2.5);
  EXPECT_DOUBLE_EQ(percentile(v, 100, mask), 4);
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(percentile(v, 25), 2);
  EXPECT_EQ(percentile(std::vector<double>{}, 50), 0.0);
  std::vector<double> m = {5, 1, 3, 2};
  EXPECT_DOUBLE_EQ(median_in_place(m), 2.5);
}

// The order statistics of sorted values, interpolated (type 7).
double sorted_percentile(const std::vector<double>& v, double q) {
  const double pos = q / 100 * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(lo);
  return frac == 0 || lo + 1 >= v.size() ? v[lo] : v[lo] + frac * (v[lo + 1] - v[lo]);
}
TEST(Statistics, PercentileIsTheSortedOrderStatisticWhateverTheThreadCount) {
  // Shapes the radix selection must handle: spread over many exponents,
  // crowded in one (many rounds), heavily tied, signed; masked or not.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<double>> sets(4, std::vector<double>(300001));
  for (std::size_t i = 0; i < sets[0].size(); ++i) {
    sets[0][i] = std::exp(40 * u(rng) - 20);
    sets[1][i] = 1 + 1e-9 * u(rng);
    sets[2][i] = std::floor(7 * u(rng));
    sets[3][i] = u(rng) - 0.5;
  }
  std::vector<std::uint8_t> mask(sets[0].size());
  for (auto& m : mask) m = u(rng) < 0.7;
  for (const auto& v : sets) {
    std::vector<double> all = v, kept;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (mask[i]) kept.push_back(v[i]);
    std::sort(all.begin(), all.end());
    std::sort(kept.begin(), kept.end());
    for (int threads : {1, 2, 3}) {
      set_thread_count(threads);
      for (double q : {0.0, 5.0, 37.3, 50.0, 95.0, 100.0}) {
        EXPECT_EQ(percentile(v, q), sorted_percentile(all, q)) << q << " threads " << threads;
        EXPECT_EQ(percentile(v, q, mask), sorted_percentile(kept, q)) << q << " threads " << threads;
      }
    }
  }
  set_thread_count(0);
}

TEST(Statistics, SummaryOfValues) {
  // 1..100: mean 50.5, population std sqrt((100^2 - 1) / 12), the percentiles
  // as percentile() gives them, a histogram that counts every value once.
  std::vector<double> v(100);
  for (int i = 0; i < 100; ++i) v[static_cast<std::size_t>(i)] = i + 1;
  std::shuffle(v.begin(), v.end(), std::mt19937(5));
  const Summary s = summarize(v, {}, 10);
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  EXPECT_NEAR(s.std, std::sqrt((100.0 * 100 - 1) / 12), 1e-12);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 100.0);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(s.percentiles[k], percentile(v, Summary::kPercentiles[k])) << k;
  ASSERT_EQ(s.counts.size(), 10u);
  ASSERT_EQ(s.edges.size(), 11u);
  for (std::size_t c : s.counts) EXPECT_EQ(c, 10u);
  // A mask, and a constant set: one bin.
  std::vector<std::uint8_t> mask(100, 0);
  mask[3] = mask[7] = 1;
  EXPECT_EQ(summarize(v, mask).count, 2u);
  const Summary flat = summarize(std::vector<double>(5, 2.0));
  EXPECT_EQ(flat.counts, std::vector<std::size_t>{5});
  EXPECT_EQ(flat.std, 0.0);
  EXPECT_EQ(summarize(std::vector<double>{}).count, 0u);
}
