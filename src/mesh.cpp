#include "tpdm/mesh.hpp"

#include "tpdm/adjacency.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "ordered_sum.hpp"

namespace tpdm {

namespace {

// Box of the points over referenced vertices, in the frame `axes` (columns)
// about `origin`; the sum of two is the box of both.
struct Extent {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  Extent& operator+=(const Extent& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
    return *this;
  }
};

// `frame(p)`: a point's coordinates in the box's frame.
template <class Frame>
Extent extent(const Mesh& mesh, std::span<const std::uint8_t> used, Frame frame) {
  return ordered_sum(mesh.points.size(), Extent{}, [&](Extent& e, std::size_t v) {
    if (!used[v]) return;
    const Vec3 q = frame(mesh.points[v]);
    e.lo = e.lo.cwiseMin(q);
    e.hi = e.hi.cwiseMax(q);
  });
}

// f(v) for every vertex, in parallel.
template <class T, class F>
std::vector<T> per_vertex(const Mesh& mesh, F f) {
  const std::size_t nv = mesh.points.size();
  std::vector<T> out(nv);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t v = 0; v < nv; ++v) out[v] = f(static_cast<Index>(v));
  return out;
}

}  // namespace

BoundingBox bounding_box(const Mesh& mesh) {
  const auto used = referenced_vertices(mesh);
  const Extent e = extent(mesh, used, [](const Vec3& p) { return p; });
  if (!(e.lo[0] <= e.hi[0])) return BoundingBox{};  // no vertex used
  BoundingBox box;
  box.min = e.lo;
  box.max = e.hi;
  return box;
}

namespace {

// Sums of the used vertices' offsets u (in [-1, 1]^3) and of their products
// u_i u_j, each term rounded once to a multiple of 2^-62 and added as
// integers: exact, so the same bits in any vertex order and thread count.
struct Moments {
  __int128 count = 0, first[3] = {0, 0, 0}, second[6] = {0, 0, 0, 0, 0, 0};  // xx yy zz xy xz yz
  Moments& operator+=(const Moments& o) {
    count += o.count;
    for (int k = 0; k < 3; ++k) first[k] += o.first[k];
    for (int k = 0; k < 6; ++k) second[k] += o.second[k];
    return *this;
  }
};

constexpr double kFixed = 4611686018427387904.0;  // 2^62

__int128 fixed(double x) { return static_cast<__int128>(std::llround(x * kFixed)); }
double unfixed(__int128 x) { return static_cast<double>(static_cast<long double>(x) / static_cast<long double>(kFixed)); }

}  // namespace

double box_diagonal(const Mesh& mesh, BoxKind kind) {
  if (kind == BoxKind::axis_aligned) return bounding_box(mesh).diagonal();
  const auto used = referenced_vertices(mesh);
  // The covariance of the used vertices, about the centre of their box in
  // units of a power of two: exactly the same for any order of the vertices
  // (a rounded sum's order would turn the axes of a symmetric shape, whose
  // covariance has equal eigenvalues, and with them the box).
  const Extent box = extent(mesh, used, [](const Vec3& p) { return p; });
  if (!(box.lo[0] <= box.hi[0])) return 0.0;  // no vertex used
  const Vec3 centre = 0.5 * box.lo + 0.5 * box.hi;
  const double half = (0.5 * box.hi - 0.5 * box.lo).maxCoeff();
  if (!(half > 0) || !std::isfinite(half)) return (box.hi - box.lo).norm();
  const double unit = std::ldexp(1.0, std::ilogb(half) + 1), inv = 1 / unit;  // |p - centre| <= unit
  const Moments m = ordered_sum(mesh.points.size(), Moments{}, [&](Moments& s, std::size_t v) {
    if (!used[v]) return;
    const Vec3 u = (mesh.points[v] - centre) * inv;
    s.count += 1;
    for (int k = 0; k < 3; ++k) s.first[k] += fixed(u[k]);
    s.second[0] += fixed(u[0] * u[0]), s.second[1] += fixed(u[1] * u[1]), s.second[2] += fixed(u[2] * u[2]);
    s.second[3] += fixed(u[0] * u[1]), s.second[4] += fixed(u[0] * u[2]), s.second[5] += fixed(u[1] * u[2]);
  });
  const double n = static_cast<double>(m.count);
  const Vec3 mean(unfixed(m.first[0]) / n, unfixed(m.first[1]) / n, unfixed(m.first[2]) / n);
  Eigen::Matrix3d cov;
  cov(0, 0) = unfixed(m.second[0]) / n, cov(1, 1) = unfixed(m.second[1]) / n, cov(2, 2) = unfixed(m.second[2]) / n;
  cov(0, 1) = cov(1, 0) = unfixed(m.second[3]) / n;
  cov(0, 2) = cov(2, 0) = unfixed(m.second[4]) / n;
  cov(1, 2) = cov(2, 1) = unfixed(m.second[5]) / n;
  cov -= mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Matrix3d axes = solver.eigenvectors();
  const Vec3 origin = centre + unit * mean;
  const Extent e = extent(mesh, used, [&](const Vec3& p) -> Vec3 { return axes.transpose() * (p - origin); });
  return (e.hi - e.lo).norm();
}

std::vector<std::uint8_t> referenced_vertices(const Mesh& mesh) {
  std::vector<std::uint8_t> used(mesh.points.size(), 0);
  const std::size_t nf = mesh.triangles.size();
  // Parallel stores of the same value (relaxed atomics: no order needed).
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f)
    for (Index v : mesh.triangles[f]) std::atomic_ref<std::uint8_t>(used[v]).store(1, std::memory_order_relaxed);
  return used;
}

bool is_degenerate(const Mesh& mesh, const Triangle& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3& a = mesh.points[t[0]];
  const Vec3& b = mesh.points[t[1]];
  const Vec3& c = mesh.points[t[2]];
  Vec3 u = b - a, v = c - a, w = c - b;
  // Scale-free: the test compares the area with the squared longest edge, so
  // the edges may be scaled by any power of two (exactly); they are when
  // their squares would underflow or overflow (or their differences do).
  const double s = std::max({u.cwiseAbs().maxCoeff(), v.cwiseAbs().maxCoeff(), w.cwiseAbs().maxCoeff()});
  if (!(s > 0x1p-250 && s < 0x1p250)) {
    if (!std::isfinite(s)) {  // differences overflow: halve first
      u = 0.5 * b - 0.5 * a;
      v = 0.5 * c - 0.5 * a;
      w = 0.5 * c - 0.5 * b;
    }
    const double m = std::max({u.cwiseAbs().maxCoeff(), v.cwiseAbs().maxCoeff(), w.cwiseAbs().maxCoeff()});
    if (!(m > 0) || !std::isfinite(m)) return true;
    const double scale = std::ldexp(1.0, -std::ilogb(m));
    u *= scale;
    v *= scale;
    w *= scale;
  }
  const double longest = std::max({u.squaredNorm(), w.squaredNorm(), v.squaredNorm()});
  return !(u.cross(v).norm() > 1e-12 * longest);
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
  return per_vertex<Vec3>(mesh, [&](Index v) { return vertex_normal(mesh, adj, v); });
}

Vec3 vertex_normal(const Mesh& mesh, const Adjacency& adj, Index v) {
  Vec3 n = Vec3::Zero();
  for (Index f : adj.faces(v)) n += area_vector(mesh, mesh.triangles[f]);
  return unit_or_zero(n);
}

double vertex_area(const Mesh& mesh, const Adjacency& adj, Index v) {
  double s = 0;
  for (Index f : adj.faces(v)) s += 0.5 * area_vector(mesh, mesh.triangles[f]).norm() / 3.0;
  return s;
}

std::vector<double> vertex_areas(const Mesh& mesh, const Adjacency& adj) {
  return per_vertex<double>(mesh, [&](Index v) { return vertex_area(mesh, adj, v); });
}

std::vector<double> vertex_areas(const Mesh& mesh) {
  const auto area = triangle_areas(mesh);
  std::vector<double> s(mesh.points.size(), 0.0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (Index v : mesh.triangles[f]) s[v] += area[f] / 3.0;
  return s;
}

}  // namespace tpdm
