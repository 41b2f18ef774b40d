// Section 4.1 (compression database): repair of misprojected vertices.
#include "tpdm/components.hpp"

#include "tpdm/statistics.hpp"

namespace tpdm {

std::size_t component_count(const Adjacency& adj, std::span<const std::uint8_t> used) {
  const std::size_t nv = used.size();
  std::vector<std::uint8_t> seen(nv, 0);
  std::vector<Index> stack;
  std::size_t count = 0;
  for (std::size_t s = 0; s < nv; ++s) {
    if (!used[s] || seen[s]) continue;
    ++count;
    seen[s] = 1;
    stack.assign(1, static_cast<Index>(s));
    while (!stack.empty()) {
      const Index u = stack.back();
      stack.pop_back();
      for (Index w : adj.neighbours(u))
        if (!seen[w]) {
          seen[w] = 1;
          stack.push_back(w);
        }
    }
  }
  return count;
}

std::vector<std::uint8_t> misprojected_vertices(std::span<const double> self_ltpdm) {
  std::vector<std::uint8_t> flags(self_ltpdm.size(), 0);
  for (std::size_t i = 0; i < self_ltpdm.size(); ++i) flags[i] = self_ltpdm[i] != 0;
  return flags;
}

std::vector<double> median_fill(std::span<const double> ltpdm, std::span<const std::uint8_t> flags,
                                const Adjacency& adj) {
  std::vector<double> out(ltpdm.begin(), ltpdm.end());
  std::vector<double> buffer;
  for (std::size_t i = 0; i < ltpdm.size(); ++i) {
    if (!flags[i]) continue;
    buffer.clear();
    for (Index j : adj.neighbours(static_cast<Index>(i)))
      if (!flags[j]) buffer.push_back(ltpdm[j]);
    if (buffer.empty())
      for (Index j : adj.neighbours(static_cast<Index>(i))) buffer.push_back(ltpdm[j]);
    out[i] = median_in_place(buffer);
  }
  return out;
}

}  // namespace tpdm
