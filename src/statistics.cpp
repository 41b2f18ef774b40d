#include "tpdm/statistics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <limits>

#include "ordered_sum.hpp"

namespace tpdm {

namespace {

// Doubles as unsigned integers of the same order (negatives flipped).
inline std::uint64_t order_key(double x) {
  const auto u = std::bit_cast<std::uint64_t>(x);
  return u >> 63 ? ~u : u | (std::uint64_t{1} << 63);
}

constexpr int kDigitBits = 16;
constexpr std::size_t kDigits = std::size_t{1} << kDigitBits;
constexpr std::size_t kFewEnough = 4096;  // candidates left to nth_element

bool selected(std::span<const std::uint8_t> mask, std::size_t i) { return mask.empty() || mask[i]; }

// The k-th smallest (0-based) of the selected values, exactly: radix
// selection on order_key, 16 bits at a time from the top, each round a
// parallel histogram of the values that share the digits chosen so far
// (integer counts: the same for any thread count), until few candidates are
// left for nth_element.
double kth_smallest(std::span<const double> values, std::span<const std::uint8_t> mask, std::size_t k) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(values.size());
  std::uint64_t prefix = 0;  // the digits chosen, in the top (64 - shift) bits
  int shift = 64;
  // Small sets: nth_element on them all (the histograms would cost more).
  std::vector<std::size_t> count(values.size() > kDigits ? kDigits : 0);
  while (shift > 0 && !count.empty()) {
    const int next = shift - kDigitBits;
    std::fill(count.begin(), count.end(), 0);
#pragma omp parallel
    {
      std::vector<std::size_t> local(kDigits, 0);
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        const auto j = static_cast<std::size_t>(i);
        if (!selected(mask, j)) continue;
        const std::uint64_t key = order_key(values[j]);
        if (shift < 64 && key >> shift != prefix) continue;
        ++local[(key >> next) & (kDigits - 1)];
      }
#pragma omp critical
      for (std::size_t d = 0; d < kDigits; ++d) count[d] += local[d];
    }
    std::size_t d = 0;
    while (k >= count[d]) k -= count[d++];
    prefix = (prefix << kDigitBits) | d;
    shift = next;
    if (count[d] <= kFewEnough) break;
  }
  std::vector<double> candidates;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (selected(mask, i) && (shift == 64 || (shift == 0 ? order_key(values[i]) == prefix
                                                         : order_key(values[i]) >> shift == prefix)))
      candidates.push_back(values[i]);
  std::nth_element(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(k), candidates.end(),
                   [](double a, double b) { return order_key(a) < order_key(b); });
  return candidates[k];
}

// The (k+1)-th smallest, knowing a, the k-th: a again when more than k + 1
// values are <= a, else the smallest value above a (one parallel pass).
double after_kth(std::span<const double> values, std::span<const std::uint8_t> mask, std::size_t k, double a) {
  const std::uint64_t ka = order_key(a);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(values.size());
  std::size_t at_most = 0;
  std::uint64_t above = ~std::uint64_t{0};
#pragma omp parallel for schedule(static) reduction(+ : at_most) reduction(min : above)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(i);
    if (!selected(mask, j)) continue;
    const std::uint64_t key = order_key(values[j]);
    if (key <= ka) ++at_most;
    else above = std::min(above, key);
  }
  if (at_most > k + 1) return a;
  // The value whose key is `above` (the key is a bijection).
  const std::uint64_t u = above >> 63 ? above & ~(std::uint64_t{1} << 63) : ~above;
  return std::bit_cast<double>(u);
}

}  // namespace

double percentile(std::span<const double> values, double q, std::span<const std::uint8_t> mask) {
  std::size_t m = values.size();
  if (!mask.empty()) {
    m = 0;
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(mask.size());
#pragma omp parallel for schedule(static) reduction(+ : m)
    for (std::ptrdiff_t i = 0; i < n; ++i) m += mask[static_cast<std::size_t>(i)] != 0;
  }
  if (m == 0) return 0.0;
  const double pos = std::clamp(q, 0.0, 100.0) / 100.0 * static_cast<double>(m - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(lo);
  const double a = kth_smallest(values, mask, lo);
  if (frac == 0 || lo + 1 >= m) return a;
  const double b = after_kth(values, mask, lo, a);
  return a + frac * (b - a);
}

double median_in_place(std::span<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t n = values.size();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(values.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace tpdm

namespace tpdm {

Summary summarize(std::span<const double> values, std::span<const std::uint8_t> mask, int bins) {
  Summary s;
  auto in = [&](std::size_t i) { return mask.empty() || mask[i]; };
  // x: sum, y: count; then the squared deviations, in fixed blocks (ordered_sum).
  const Eigen::Vector2d sum = ordered_sum(values.size(), Eigen::Vector2d(0, 0), [&](Eigen::Vector2d& a, std::size_t i) {
    if (in(i)) a += Eigen::Vector2d(values[i], 1.0);
  });
  s.count = static_cast<std::size_t>(sum[1]);
  if (s.count == 0) return s;
  s.mean = sum[0] / sum[1];
  const double var = ordered_sum(values.size(), 0.0, [&](double& a, std::size_t i) {
    if (in(i)) a += (values[i] - s.mean) * (values[i] - s.mean);
  });
  s.std = std::sqrt(var / sum[1]);
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (in(i)) {
      s.min = std::min(s.min, values[i]);
      s.max = std::max(s.max, values[i]);
    }
  for (int k = 0; k < 6; ++k) s.percentiles[k] = percentile(values, Summary::kPercentiles[k], mask);
  const int n = s.max > s.min ? std::max(1, bins) : 1;
  s.edges.resize(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) s.edges[static_cast<std::size_t>(k)] = s.min + (s.max - s.min) * k / n;
  s.edges.back() = s.max;
  s.counts.assign(static_cast<std::size_t>(n), 0);
  const double width = (s.max - s.min) / n;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!in(i)) continue;
    const int b = width > 0 ? static_cast<int>((values[i] - s.min) / width) : 0;
    ++s.counts[static_cast<std::size_t>(std::clamp(b, 0, n - 1))];
  }
  return s;
}

}  // namespace tpdm
