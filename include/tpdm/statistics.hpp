// Order statistics used by the roughness maps, the local percentile of the
// distance map and the median filter of Section 3.4.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace tpdm {

// q-th percentile (q in [0, 100]) of the values whose mask entry is non-zero
// (all values when the mask is empty), by linear interpolation between order
// statistics (the "type 7" rule of R and NumPy). Returns 0 for an empty set.
double percentile(std::span<const double> values, double q, std::span<const std::uint8_t> mask = {});

// Median of a small set (modifies the buffer's order); 0 when empty.
double median_in_place(std::span<double> values);

}  // namespace tpdm
