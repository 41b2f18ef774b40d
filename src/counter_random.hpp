// The counter-based generator behind uniform01 (distortion.hpp): the
// number for (seed, stream, index) is a hash of the three, so any point
// of a sequence can be made in any order, on any thread.
#pragma once

#include <cstdint>

namespace tpdm::detail {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// uniform01(seed, stream, index) with seed_hash = splitmix64(seed), hashed once.
inline double uniform01_hashed(std::uint64_t seed_hash, std::uint64_t stream, std::uint64_t index) {
  const std::uint64_t h = splitmix64(splitmix64(seed_hash ^ stream) ^ index);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace tpdm::detail
