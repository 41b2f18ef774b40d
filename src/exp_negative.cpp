// exp(-x) over arrays (exp_negative.hpp).
#include "exp_negative.hpp"

#include <bit>
#include <cstdint>
#include <cstring>

#pragma GCC diagnostic ignored "-Wpsabi"  // the vectors never cross a call

namespace tpdm::detail {

namespace {

using Double2 = double __attribute__((vector_size(16)));
using Int2 = std::int64_t __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));
using Int4 = std::int64_t __attribute__((vector_size(32)));
using Double8 = double __attribute__((vector_size(64)));
using Int8 = std::int64_t __attribute__((vector_size(64)));

// x = k ln2 + r, |r| <= ln2/2 (Cody and Waite's two-part ln2); exp(r) by its
// Taylor series to r^13 / 13! (truncation below 4e-18), Estrin's scheme; times 2^k.
template <class D, class I>
__attribute__((always_inline)) inline D exp_negative(D x) {
  const D zero = D{} + 0.0, limit = zero + 708.0, magic = zero + 6755399441055744.0;  // 1.5 * 2^52 rounds to integers
  const I underflow = x > limit;
  x = underflow ? limit : x;
  const D kf = magic - x * 1.4426950408889634;
  const D k = kf - magic;
  const D r = (-x - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;
  const D r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const D a0 = 1.0 + r, a1 = 0.5 + r * (1.0 / 6), a2 = 1.0 / 24 + r * (1.0 / 120), a3 = 1.0 / 720 + r * (1.0 / 5040);
  const D a4 = 1.0 / 40320 + r * (1.0 / 362880), a5 = 1.0 / 3628800 + r * (1.0 / 39916800);
  const D a6 = 1.0 / 479001600 + r * (1.0 / 6227020800.0);
  const D b0 = a0 + r2 * a1, b1 = a2 + r2 * a3, b2 = a4 + r2 * a5;
  const D p = (b0 + r4 * b1) + r8 * (b2 + r4 * a6);
  const I bits = ((std::bit_cast<I>(kf) - std::bit_cast<I>(magic)) + 1023) << 52;
  const D y = p * std::bit_cast<D>(bits);
  return underflow ? zero : y;
}

// Two vectors at a time, for the latency; the tail in a zero-padded one.
template <class D, class I>
__attribute__((always_inline)) inline void exp_negative_array(double* x, std::size_t n) {
  constexpr std::size_t w = sizeof(D) / sizeof(double);
  std::size_t i = 0;
  for (; i + 2 * w <= n; i += 2 * w) {
    D a, b;
    std::memcpy(&a, x + i, sizeof a);
    std::memcpy(&b, x + i + w, sizeof b);
    a = exp_negative<D, I>(a), b = exp_negative<D, I>(b);
    std::memcpy(x + i, &a, sizeof a);
    std::memcpy(x + i + w, &b, sizeof b);
  }
  for (; i < n; i += w) {
    const std::size_t m = n - i < w ? n - i : w;
    D a{};
    std::memcpy(&a, x + i, m * sizeof(double));
    a = exp_negative<D, I>(a);
    std::memcpy(x + i, &a, m * sizeof(double));
  }
}

// Not TPDM_CLONES (clones.hpp): a clone compiles the same code for each
// target, and four-lane vectors in the baseline clone cost twice two-lane
// ones; so one function per width, chosen once at start-up.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) void exp_negative_avx2(double* x, std::size_t n) {
  exp_negative_array<Double4, Int4>(x, n);
}
__attribute__((target("avx512f"))) void exp_negative_avx512(double* x, std::size_t n) {
  exp_negative_array<Double8, Int8>(x, n);
}
#endif
const int lanes = [] {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") ? 8 : __builtin_cpu_supports("avx2") ? 4 : 2;
#else
  return 2;
#endif
}();

}  // namespace

void exp_negative(double* x, std::size_t n) { exp_negative(x, n, lanes); }

int exp_negative_lanes() { return lanes; }

void exp_negative(double* x, std::size_t n, int width) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (width == 8 && lanes == 8) return exp_negative_avx512(x, n);
  if (width >= 4 && lanes >= 4) return exp_negative_avx2(x, n);
#endif
  exp_negative_array<Double2, Int2>(x, n);
}

}  // namespace tpdm::detail
