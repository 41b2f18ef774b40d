// Sums over many elements in parallel with the bits of one order (private
// to the library: its loops are OpenMP's).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tpdm {

// add(sum, i) for i < n, in blocks of 2^14 indices each summed from `zero`,
// the blocks' sums then added in order: the same bits for any thread count.
template <class T, class Add>
T ordered_sum(std::size_t n, const T& zero, Add add) {
  constexpr std::size_t kBlock = std::size_t{1} << 14;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<T> part(blocks, zero);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    T s = zero;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) add(s, i);
    part[b] = s;
  }
  T total = zero;
  for (const T& s : part) total += s;
  return total;
}

}  // namespace tpdm
