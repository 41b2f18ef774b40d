#include "tpdm/mesh.hpp"

#include "tpdm/adjacency.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>

namespace tpdm {

BoundingBox bounding_box(const Mesh& mesh) {
  const auto used = referenced_vertices(mesh);
  BoundingBox box;
  box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
  box.max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (!used[v]) continue;
    box.min = box.min.cwiseMin(mesh.points[v]);
    box.max = box.max.cwiseMax(mesh.points[v]);
    any = true;
  }
  if (!any) box = BoundingBox{};
  return box;
}

double box_diagonal(const Mesh& mesh, BoxKind kind) {
  if (kind == BoxKind::axis_aligned) return bounding_box(mesh).diagonal();
  const auto used = referenced_vertices(mesh);
  Vec3 mean = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (used[v]) {
      mean += mesh.points[v];
      ++n;
    }
  if (n == 0) return 0.0;
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (used[v]) {
      const Vec3 d = mesh.points[v] - mean;
      cov += d * d.transpose();
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Matrix3d axes = solver.eigenvectors();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (used[v]) {
      const Vec3 q = axes.transpose() * (mesh.points[v] - mean);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  return (hi - lo).norm();
}

std::vector<std::uint8_t> referenced_vertices(const Mesh& mesh) {
  std::vector<std::uint8_t> used(mesh.points.size(), 0);
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) used[v] = 1;
  return used;
}

bool is_degenerate(const Mesh& mesh, const Triangle& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3& a = mesh.points[t[0]];
  const Vec3& b = mesh.points[t[1]];
  const Vec3& c = mesh.points[t[2]];
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !((b - a).cross(c - a).norm() > 1e-12 * longest);
}

std::size_t drop_degenerate_triangles(Mesh& mesh) {
  std::size_t kept = 0;
  for (const Triangle& t : mesh.triangles)
    if (!is_degenerate(mesh, t)) mesh.triangles[kept++] = t;
  const std::size_t dropped = mesh.triangles.size() - kept;
  mesh.triangles.resize(kept);
  return dropped;
}

std::size_t count_degenerate_triangles(const Mesh& mesh) {
  std::size_t n = 0;
  const std::size_t nf = mesh.triangles.size();
#pragma omp parallel for schedule(static) reduction(+ : n)
  for (std::size_t f = 0; f < nf; ++f) n += is_degenerate(mesh, mesh.triangles[f]);
  return n;
}

std::vector<double> triangle_areas(const Mesh& mesh) {
  std::vector<double> area(mesh.triangles.size());
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    area[f] = 0.5 * area_vector(mesh, mesh.triangles[f]).norm();
  }
  return area;
}

namespace {
Vec3 unit_or_zero(const Vec3& n) {
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : n;
}
}  // namespace

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> normal(mesh.points.size(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vec3 n = area_vector(mesh, t);
    for (Index v : t) normal[v] += n;
  }
  for (Vec3& n : normal) n = unit_or_zero(n);
  return normal;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh, const Adjacency& adj) {
  const std::size_t nv = mesh.points.size();
  std::vector<Vec3> normal(nv);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t v = 0; v < nv; ++v) {
    Vec3 n = Vec3::Zero();
    for (Index f : adj.faces(static_cast<Index>(v))) n += area_vector(mesh, mesh.triangles[f]);
    normal[v] = unit_or_zero(n);
  }
  return normal;
}

double vertex_area(const Mesh& mesh, const Adjacency& adj, Index v) {
  double s = 0;
  for (Index f : adj.faces(v)) s += 0.5 * area_vector(mesh, mesh.triangles[f]).norm() / 3.0;
  return s;
}

std::vector<double> vertex_areas(const Mesh& mesh, const Adjacency& adj) {
  const std::size_t nv = mesh.points.size();
  std::vector<double> s(nv);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t v = 0; v < nv; ++v) s[v] = vertex_area(mesh, adj, static_cast<Index>(v));
  return s;
}

std::vector<double> vertex_areas(const Mesh& mesh) {
  const auto area = triangle_areas(mesh);
  std::vector<double> s(mesh.points.size(), 0.0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (Index v : mesh.triangles[f]) s[v] += area[f] / 3.0;
  return s;
}

}  // namespace tpdm
