// MSDM2, stage 1: curvature from the normal cycle over a ball, as MEPP2's
// geodes_principal_curvature_per_vert walks it (docs/metrics.md, MSDM2).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "msdm2_stages.hpp"

namespace tpdm::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Clips v, from p inside the sphere (o, r), to the sphere; whether it was
// clipped. A zero v is not (MEPP2: below an absolute 2.2e-16).
bool clip_to_sphere(const Vec3& o, double r, const Vec3& p, Vec3& v) {
  const Vec3 w = p - o;
  const double a = v.squaredNorm();
  if (a == 0) return false;
  const double b = 2 * v.dot(w), c = w.squaredNorm() - r * r;
  const double delta = b * b - 4 * a * c;
  if (delta < 0) return true;  // rounding: p on the sphere
  const double t = (-b + std::sqrt(delta)) / (2 * a);
  if (t >= 1) return false;
  v *= t;
  return true;
}

}  // namespace

std::vector<double> msdm2_curvature(const Mesh& mesh, const Adjacency& adj, double radius, double unit) {
  const std::size_t n = mesh.points.size(), ne = adj.edge_count();
  // Each interior edge's signed dihedral angle beta = asin((n_a x n_b) . e),
  // e from the larger vertex to the smaller, n_a the unit normal of the
  // triangle that runs from the smaller to the larger.
  std::vector<double> beta(ne, 0.0);
  std::vector<std::uint8_t> interior(ne, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t e = 0; e < ne; ++e) {
    if (adj.edge_kind[e] != EdgeKind::interior) continue;
    auto normal = [&](Index f) {
      const Vec3 a = area_vector(mesh, mesh.triangles[f]);
      const double l = a.norm();
      return l > 0 ? Vec3(a / l) : Vec3::Zero();
    };
    const Vec3 na = normal(adj.edge_faces[e][0]), nb = normal(adj.edge_faces[e][1]);
    const Vec3 d = mesh.points[adj.edge_vertices[e][0]] - mesh.points[adj.edge_vertices[e][1]];
    const double l = d.norm();
    if (l == 0) continue;
    beta[e] = std::asin(std::clamp(na.cross(nb).dot(d) / l, -1.0, 1.0));
    interior[e] = 1;
  }
  std::vector<double> out(n, 0.0);
#pragma omp parallel
  {
    std::vector<std::uint32_t> stamp(n, 0);
    std::vector<Index> stack;
    std::uint32_t mark = 0;
#pragma omp for schedule(dynamic, 256)
    for (std::size_t c = 0; c < n; ++c) {
      if (adj.ring_offset[c] == adj.ring_offset[c + 1]) continue;
      if (++mark == 0) std::fill(stamp.begin(), stamp.end(), 0), mark = 1;
      const Vec3& o = mesh.points[c];
      Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
      stack.assign(1, static_cast<Index>(c));
      stamp[c] = mark;
      while (!stack.empty()) {
        const Index v = stack.back();
        stack.pop_back();
        const Vec3& p = mesh.points[v];
        const auto ring = adj.neighbours(v);
        const auto edges = adj.neighbour_edges(v);
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const Index w = ring[k];
          Vec3 vec = mesh.points[w] - p;
          // From the centre every edge; further on, the edges that lead away from it.
          if (v != c && !(vec.dot(p - o) > 0)) continue;
          const bool clipped = clip_to_sphere(o, radius, p, vec);
          const double len = vec.norm();
          if (interior[edges[k]] && len > 0) t += (beta[edges[k]] / len) * (vec * vec.transpose());
          if (!clipped && stamp[w] != mark) {
            stamp[w] = mark;
            stack.push_back(w);
          }
        }
      }
      t /= kPi * radius * radius;
      Eigen::Vector3d lambda;
      if (t(0, 1) == 0 && t(0, 2) == 0 && t(1, 2) == 0) {
        lambda = t.diagonal();
      } else {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(t, Eigen::EigenvaluesOnly);
        lambda = solver.eigenvalues();
      }
      std::array<double, 3> a = {std::abs(lambda[0]), std::abs(lambda[1]), std::abs(lambda[2])};
      std::sort(a.begin(), a.end());
      out[c] = unit * (a[2] + a[1]) / 2;
    }
  }
  return out;
}

}  // namespace tpdm::detail
