// Meshes made of touching components (paper Section 4.1, compression
// database): a reference vertex may project onto another component that
// touches it, even without distortion. As in the paper, such vertices are
// found by comparing the reference with itself (non-zero LTPDM), and their
// LTPDM in the real comparison is replaced by the median over their 1-ring.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tpdm/adjacency.hpp"

namespace tpdm {

// Number of connected components among the vertices that triangles use
// (`used`): with one, no vertex can project onto another component, and the
// self-comparison is skipped.
std::size_t component_count(const Adjacency& adjacency, std::span<const std::uint8_t> used);

// flags[i] = 1 where self_ltpdm[i] != 0.
std::vector<std::uint8_t> misprojected_vertices(std::span<const double> self_ltpdm);

// Replaces ltpdm[i] of every flagged vertex by the median of its 1-ring
// neighbours' values; unflagged neighbours are used when there are any,
// otherwise all neighbours. Reads the values before any replacement.
std::vector<double> median_fill(std::span<const double> ltpdm, std::span<const std::uint8_t> flags,
                                const Adjacency& adjacency);

}  // namespace tpdm
