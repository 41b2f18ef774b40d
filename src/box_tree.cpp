// The oriented-box hierarchy of box_tree.hpp: built top down, each node's
// triangles split at the median of their centroids along the box axis where
// the centroids spread most.
#include "box_tree.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>

#include "tpdm/error.hpp"

namespace tpdm::detail {

namespace {

// Nodes below a node of m triangles (its descendants), the median split's shape.
std::uint32_t descendants(std::uint32_t m) {
  if (m <= BoxTree::kLeafSize) return 0;
  const std::uint32_t left = m / 2;
  return 2 + descendants(left) + descendants(m - left);
}

struct Extent {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  double area() const {  // half the box's surface
    const Vec3 e = hi - lo;
    return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
  }
};

}  // namespace

BoxTree::BoxTree(const Mesh& mesh) {
  const std::size_t nf = mesh.triangles.size();
  if (nf == 0) return;
  if (nf >= (std::size_t(1) << 31)) throw Error(ErrorCode::internal, "box tree: too many triangles");
  tri_.resize(nf);
  std::vector<Vec3> centroid(nf);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    tri_[f] = static_cast<Index>(f);
    centroid[f] = (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]]) / 3;
  }
  node_.resize(1 + descendants(static_cast<std::uint32_t>(nf)));
#pragma omp parallel
#pragma omp single
  build(mesh, centroid, 0, 1, 0, static_cast<std::uint32_t>(nf), 0);
}

// Node `node` over tri_[begin, end); split, its children are `children` and
// children + 1, and their descendants follow (the left one's, then the right's).
void BoxTree::build(const Mesh& mesh, const std::vector<Vec3>& centroid, std::uint32_t node, std::uint32_t children,
                    std::uint32_t begin, std::uint32_t end, int depth) {
  Node& n = node_[node];
  const std::uint32_t m = end - begin;
  // The principal axes of the corners (each triangle's three).
  Vec3 mean = Vec3::Zero();
  for (std::uint32_t i = begin; i < end; ++i)
    for (Index v : mesh.triangles[tri_[i]]) mean += mesh.points[v];
  mean /= 3.0 * m;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double size = 0;  // the largest |coordinate| of the corners about the mean, for the padding
  for (std::uint32_t i = begin; i < end; ++i)
    for (Index v : mesh.triangles[tri_[i]]) {
      const Vec3 d = mesh.points[v] - mean;
      cov += d * d.transpose();
      size = std::max(size, d.cwiseAbs().maxCoeff());
    }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Vec3 a0 = eig.eigenvectors().col(2), a1 = eig.eigenvectors().col(1);
  a0.normalize();
  a1 = (a1 - a1.dot(a0) * a0).normalized();
  std::array<Vec3, 3> axis{a0, a1, a0.cross(a1).normalized()};
  const bool frame_ok = axis[0].allFinite() && axis[1].allFinite() && axis[2].allFinite();
  // The corners' extents along those axes and along the coordinate axes; the smaller box is kept.
  Extent oriented, aligned;
  for (std::uint32_t i = begin; i < end; ++i)
    for (Index v : mesh.triangles[tri_[i]]) {
      const Vec3 d = mesh.points[v] - mean;
      aligned.lo = aligned.lo.cwiseMin(d), aligned.hi = aligned.hi.cwiseMax(d);
      if (frame_ok) {
        const Vec3 q(d.dot(axis[0]), d.dot(axis[1]), d.dot(axis[2]));
        oriented.lo = oriented.lo.cwiseMin(q), oriented.hi = oriented.hi.cwiseMax(q);
      }
    }
  const bool use_oriented = frame_ok && oriented.area() < aligned.area();
  if (!use_oriented) axis = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  const Extent& e = use_oriented ? oriented : aligned;
  // Rounding of the projections (of the queries' too): far below any
  // distance that matters, far above the coordinates' last bits.
  const double pad = 1e-12 * (size + mean.cwiseAbs().maxCoeff()) + 1e-300;
  n.axis = axis;
  n.centre = mean;
  for (int k = 0; k < 3; ++k) {
    n.centre += (0.5 * (e.lo[k] + e.hi[k])) * axis[k];
    n.half[k] = 0.5 * (e.hi[k] - e.lo[k]) + pad;
  }
  if (m <= kLeafSize) {
    n.first = begin, n.count = m;
    return;
  }
  // Split along the axis where the centroids spread most, at their median.
  int split = 0;
  double spread = -1;
  for (int k = 0; k < 3; ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::uint32_t i = begin; i < end; ++i) {
      const double x = centroid[tri_[i]].dot(axis[k]);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    if (hi - lo > spread) spread = hi - lo, split = k;
  }
  const Vec3 dir = axis[split];
  const std::uint32_t mid = begin + m / 2;
  std::nth_element(tri_.begin() + begin, tri_.begin() + mid, tri_.begin() + end, [&](Index x, Index y) {
    const double px = centroid[x].dot(dir), py = centroid[y].dot(dir);
    return px < py || (px == py && x < y);
  });
  n.first = children, n.count = 0;
  const std::uint32_t left_children = children + 2, right_children = left_children + descendants(m / 2);
  auto left_build = [&, children, left_children, begin, mid, depth] {
    build(mesh, centroid, children, left_children, begin, mid, depth + 1);
  };
  auto right_build = [&, children, right_children, mid, end, depth] {
    build(mesh, centroid, children + 1, right_children, mid, end, depth + 1);
  };
  if (m > 8192 && depth < 8) {
#pragma omp task default(shared)
    left_build();
    right_build();
#pragma omp taskwait
  } else {
    left_build();
    right_build();
  }
}

}  // namespace tpdm::detail
