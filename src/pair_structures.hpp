// What the metrics of one pair build of its two meshes, built once, on first
// use, and shared by every metric of the pair (compare_pair: MSDM2, FMPD,
// Hausdorff and RMS): each mesh's connectivity, one for both when they have
// the same triangles (or the prepared reference's, adopted), and each mesh's
// triangle index. It answers only for the
// two meshes it was made with; for any other mesh (a metric's own scaled or
// cleaned copy) it has nothing, and the metric builds its own.
#pragma once

#include <memory>
#include <span>

#include "tpdm/adjacency.hpp"
#include "tpdm/fmpd.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/mesh.hpp"
#include "tpdm/msdm2.hpp"
#include "tpdm/surface_distance.hpp"

namespace tpdm::detail {

class PairStructures {
 public:
  // `keys_a`, `keys_b` (empty: the triangles' indices): the triangles'
  // numbers in the files of renumbered meshes (Renumbered::triangle_order),
  // which the surface samples and the indices' ties follow.
  PairStructures(const Mesh& a, const Mesh& b, std::span<const Index> keys_a = {}, std::span<const Index> keys_b = {});
  PairStructures(const PairStructures&) = delete;
  PairStructures& operator=(const PairStructures&) = delete;
  bool holds(const Mesh& m) const { return sides_[0].mesh == &m || sides_[1].mesh == &m; }
  bool same_triangles() const { return same_triangles_; }  // the two meshes' (same_connectivity)
  // nullptr when m is neither of the two meshes.
  const Adjacency* adjacency(const Mesh& m);
  // m's connectivity built already (a PreparedReference's), used instead of
  // building it again: it must be build_adjacency(m) and outlive this.
  void adopt(const Mesh& m, const Adjacency& adjacency);
  const SurfaceIndex* index(const Mesh& m);
  std::span<const Index> triangle_keys(const Mesh& m);  // empty when none, or m is neither mesh

 private:
  struct Side {
    const Mesh* mesh;
    std::shared_ptr<const Adjacency> adjacency;
    std::unique_ptr<const SurfaceIndex> index;
    std::span<const Index> keys;
  };
  Side* side(const Mesh& m);
  Side sides_[2];
  bool same_triangles_;
};

// The metrics with what `shared` holds of their meshes (nullptr: they build
// their own); the same values as without.
Msdm2Result msdm2(const Mesh& reference, const Mesh& distorted, const Msdm2Options& options, PairStructures* shared);
FmpdResult fmpd(const Mesh& reference, const Mesh& distorted, const FmpdOptions& options, PairStructures* shared);
SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SamplingOptions& options, PairStructures* shared);

}  // namespace tpdm::detail
