// A pair's shared connectivity and triangle indices (pair_structures.hpp).
#include "pair_structures.hpp"

namespace tpdm::detail {

PairStructures::PairStructures(const Mesh& a, const Mesh& b, std::span<const Index> keys_a, std::span<const Index> keys_b)
    : sides_{Side{&a, nullptr, nullptr, keys_a}, Side{&b, nullptr, nullptr, keys_b}},
      same_triangles_(same_connectivity(a, b)) {}

PairStructures::Side* PairStructures::side(const Mesh& m) {
  for (Side& s : sides_)
    if (s.mesh == &m) return &s;
  return nullptr;
}

const Adjacency* PairStructures::adjacency(const Mesh& m) {
  Side* s = side(m);
  if (!s) return nullptr;
  if (!s->adjacency) {
    Side& other = sides_[s == &sides_[0] ? 1 : 0];
    s->adjacency = same_triangles_ && other.adjacency ? other.adjacency
                                                      : std::make_shared<const Adjacency>(build_adjacency(m));
    if (same_triangles_) other.adjacency = s->adjacency;
  }
  return s->adjacency.get();
}

void PairStructures::adopt(const Mesh& m, const Adjacency& adjacency) {
  Side* s = side(m);
  if (!s || s->adjacency) return;
  s->adjacency = std::shared_ptr<const Adjacency>(std::shared_ptr<const Adjacency>(), &adjacency);  // not owned
  Side& other = sides_[s == &sides_[0] ? 1 : 0];
  if (same_triangles_ && !other.adjacency) other.adjacency = s->adjacency;
}

const SurfaceIndex* PairStructures::index(const Mesh& m) {
  Side* s = side(m);
  if (!s) return nullptr;
  if (!s->index) s->index = std::make_unique<const SurfaceIndex>(m, s->keys);
  return s->index.get();
}

std::span<const Index> PairStructures::triangle_keys(const Mesh& m) {
  const Side* s = side(m);
  return s ? s->keys : std::span<const Index>{};
}

}  // namespace tpdm::detail
