// The balls of eq. 1 that two meshes of the same triangles share.
#include "unchanged_balls.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace tpdm::detail {

namespace {

// The cells of a grid of side h, hashed to the slots of a table (mask + 1 of them).
struct CellHash {
  double h;
  std::uint64_t mask;
  std::int64_t cell(double x) const {  // far cells share one: that only marks more balls
    return static_cast<std::int64_t>(std::clamp(std::floor(x / h), -1e18, 1e18));
  }
  std::uint64_t slot(std::int64_t i, std::int64_t j, std::int64_t k) const {
    std::uint64_t x = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull;
    x ^= static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full + (x >> 29);
    x ^= static_cast<std::uint64_t>(k) * 0x165667B19E3779F9ull + (x >> 31);
    x ^= x >> 32;
    return x & mask;
  }
};

}  // namespace

MovedVertices moved_vertices(const Mesh& a, const Adjacency& adj, const Mesh& b) {
  MovedVertices out;
  const std::size_t n = a.points.size();
  if (n != b.points.size() || a.triangles.size() != b.triangles.size()) return out;
  auto differs = [&](std::size_t v) { return std::memcmp(a.points[v].data(), b.points[v].data(), sizeof(Vec3)) != 0; };
  // Most vertices moved (a global distortion): known from every 64th, first.
  std::size_t sampled = 0, sampled_moved = 0;
  for (std::size_t v = 0; v < n; v += 64) ++sampled, sampled_moved += differs(v);
  if (4 * sampled_moved > 3 * sampled) return out;
  std::vector<std::uint8_t> moved(n);
  std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t v = 0; v < n; ++v) {
    moved[v] = differs(v);
    count += moved[v];
  }
  if (count > n / 2) return out;
  out.moved = std::move(moved);
  out.count = count;
  if (count > 0) out.longest_edge = longest_edge(a, adj);
  return out;
}

std::vector<std::uint8_t> unchanged_balls(const Mesh& a, const MovedVertices& m, double radius) {
  const std::size_t n = a.points.size();
  if (m.moved.size() != n || !(radius > 0)) return {};
  std::vector<std::uint8_t> unchanged(n, 1);
  if (m.count == 0) return unchanged;
  const std::vector<std::uint8_t>& moved = m.moved;
  // Every vertex within radius + the longest edge of a moved vertex lies in
  // one of the 27 cells of side h around the moved vertex's cell.
  CellHash grid{(radius + m.longest_edge) * (1 + 1e-9), 0};
  if (!(grid.h > 0) || !std::isfinite(grid.h)) return {};
  // The cells of the moved vertices, one per run of moved vertices in the
  // same cell (neighbours often share one), then the 27 around each as bits
  // of a hash table about 8 times their number, at most 32 MB (a collision
  // only marks a ball as changed).
  std::vector<std::array<std::int64_t, 3>> cells;
  for (std::size_t v = 0; v < n; ++v) {
    if (!moved[v]) continue;
    const Vec3& p = a.points[v];
    const std::array<std::int64_t, 3> c = {grid.cell(p[0]), grid.cell(p[1]), grid.cell(p[2])};
    if (cells.empty() || cells.back() != c) cells.push_back(c);
  }
  int bits = 12;
  while (bits < 28 && (std::uint64_t{1} << bits) < 8 * 27 * static_cast<std::uint64_t>(cells.size())) ++bits;
  grid.mask = (std::uint64_t{1} << bits) - 1;
  std::vector<std::uint64_t> near((std::size_t{1} << bits) / 64, 0);
  for (const auto& [i, j, k] : cells)
    for (std::int64_t di = -1; di <= 1; ++di)
      for (std::int64_t dj = -1; dj <= 1; ++dj)
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          const std::uint64_t s = grid.slot(i + di, j + dj, k + dk);
          near[s >> 6] |= std::uint64_t{1} << (s & 63);
        }
  std::size_t kept = 0;
#pragma omp parallel for schedule(static) reduction(+ : kept)
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = a.points[v];
    const std::uint64_t s = grid.slot(grid.cell(p[0]), grid.cell(p[1]), grid.cell(p[2]));
    unchanged[v] = !moved[v] && !(near[s >> 6] >> (s & 63) & 1);
    kept += unchanged[v];
  }
  if (kept == 0) return {};
  return unchanged;
}

std::vector<std::uint8_t> unchanged_balls(const Mesh& a, const Adjacency& adj, const Mesh& b, double radius) {
  return unchanged_balls(a, moved_vertices(a, adj, b), radius);
}

double longest_edge(const Mesh& mesh, const Adjacency& adj) {
  const std::size_t ne = adj.edge_count();
  double longest = 0;
#pragma omp parallel for schedule(static) reduction(max : longest)
  for (std::size_t e = 0; e < ne; ++e)
    longest = std::max(longest, (mesh.points[adj.edge_vertices[e][0]] - mesh.points[adj.edge_vertices[e][1]]).norm());
  return longest;
}

}  // namespace tpdm::detail
