// Merging coincident vertices (Metro's -L, tpdm's --weld).
#include <bit>
#include <unordered_map>

#include "tpdm/mesh.hpp"

namespace tpdm {

namespace {

struct Key {
  std::uint64_t x, y, z;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const noexcept {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

}  // namespace

WeldedMesh weld_vertices(const Mesh& mesh) {
  WeldedMesh w;
  w.map.resize(mesh.points.size());
  std::unordered_map<Key, Index, KeyHash> first;
  first.reserve(mesh.points.size());
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v); };  // -0 is 0
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    const Vec3& p = mesh.points[v];
    const auto [it, inserted] = first.try_emplace(Key{bits(p[0]), bits(p[1]), bits(p[2])},
                                                  static_cast<Index>(w.mesh.points.size()));
    if (inserted) w.mesh.points.push_back(p);
    else ++w.merged;
    w.map[v] = it->second;
  }
  w.mesh.triangles.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) w.mesh.triangles.push_back({w.map[t[0]], w.map[t[1]], w.map[t[2]]});
  return w;
}

}  // namespace tpdm
