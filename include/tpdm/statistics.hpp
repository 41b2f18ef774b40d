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

namespace tpdm {

// The spread of per-vertex values (Metro's -h, MeshLab's quality histogram):
// over the values whose mask entry is set (all when the mask is empty).
struct Summary {
  std::size_t count = 0;
  double mean = 0, std = 0;  // population standard deviation
  double min = 0, max = 0;
  static constexpr double kPercentiles[6] = {5, 25, 50, 75, 95, 99};
  double percentiles[6] = {0, 0, 0, 0, 0, 0};  // at kPercentiles, as percentile() interpolates
  std::vector<double> edges;                   // bins + 1 edges, equally spaced from min to max
  std::vector<std::size_t> counts;             // values in [edges[i], edges[i+1]) (the last bin closed)
};

// The same for any thread count (sums in fixed blocks).
Summary summarize(std::span<const double> values, std::span<const std::uint8_t> mask = {}, int bins = 20);

}  // namespace tpdm
