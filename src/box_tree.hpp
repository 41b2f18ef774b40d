// A bounding volume hierarchy of oriented boxes over a mesh's triangles: the
// closest-point index for meshes whose triangles' axis-aligned boxes overlap
// far more than the triangles (fans and rows of slivers, whose boxes span
// their whole length across), where Embree's boxes would make each query test
// a share of all triangles (docs/choices.md, Section 3.1).
//
// Each node's box takes the principal axes of its triangles' corners, or the
// coordinate axes where that box is smaller; a node holds its children, a
// leaf up to kLeafSize triangles. Boxes are padded for rounding, so that a
// triangle never lies outside its boxes as computed; the queries prune only
// what lies farther than the distance to beat.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm::detail {

class BoxTree {
 public:
  static constexpr std::size_t kLeafSize = 4;

  explicit BoxTree(const Mesh& mesh);

  // Each triangle within the distance to beat, nearest boxes first:
  // visit(f) for each triangle f of a leaf whose box lies within
  // sqrt(best_d2); visit may lower best_d2 (the search shrinks with it).
  template <class Visit>
  void nearest(const Vec3& p, const double& best_d2, Visit&& visit) const;

  // visit(f) for each triangle of a leaf whose box lies within r of p (every
  // triangle within r among them), until visit returns false.
  template <class Visit>
  void within(const Vec3& p, double r, Visit&& visit) const;

 private:
  struct Node {
    Vec3 centre;
    std::array<Vec3, 3> axis;  // orthonormal
    Vec3 half;                 // the half extents along the axes, padded
    std::uint32_t first;       // a leaf: its triangles tri_[first, first + count); else its first child
    std::uint32_t count;       // 0: not a leaf (the children are first and first + 1)
  };
  // The squared distance from p to the node's box (0 inside), a lower bound on its triangles'.
  static double box_d2(const Node& b, const Vec3& p) {
    const Vec3 d = p - b.centre;
    double s = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = std::abs(d.dot(b.axis[k])) - b.half[k];
      if (t > 0) s += t * t;
    }
    return s;
  }
  // A box at squared distance lb2 may hold a triangle at d2 only if lb2 <= d2 beyond the rounding.
  static bool may_beat(double lb2, double d2) { return lb2 <= d2 * (1 + 1e-9); }

  void build(const Mesh& mesh, const std::vector<Vec3>& centroid, std::uint32_t node, std::uint32_t children,
             std::uint32_t begin, std::uint32_t end, int depth);

  std::vector<Node> node_;
  std::vector<Index> tri_;  // the triangles in leaf order
};

template <class Visit>
void BoxTree::nearest(const Vec3& p, const double& best_d2, Visit&& visit) const {
  if (node_.empty()) return;
  struct Entry {
    std::uint32_t node;
    double d2;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, box_d2(node_[0], p)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (!may_beat(e.d2, best_d2)) continue;
    const Node& n = node_[e.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) visit(tri_[i]);
      continue;
    }
    Entry a{n.first, box_d2(node_[n.first], p)}, b{n.first + 1, box_d2(node_[n.first + 1], p)};
    if (a.d2 < b.d2) std::swap(a, b);  // the nearer child on top
    if (may_beat(a.d2, best_d2)) stack[top++] = a;
    if (may_beat(b.d2, best_d2)) stack[top++] = b;
  }
}

template <class Visit>
void BoxTree::within(const Vec3& p, double r, Visit&& visit) const {
  if (node_.empty()) return;
  const double r2 = r * r;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = node_[stack[--top]];
    if (!may_beat(box_d2(n, p), r2)) continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
        if (!visit(tri_[i])) return;
      continue;
    }
    stack[top++] = n.first + 1;
    stack[top++] = n.first;
  }
}

}  // namespace tpdm::detail
