// MSDM2, stage 1: curvature from the normal cycle over a ball, as MEPP2's
// geodes_principal_curvature_per_vert walks it (docs/metrics.md, MSDM2).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "msdm2_stages.hpp"

namespace tpdm::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A symmetric 3x3 tensor: xx, yy, zz, xy, xz, yz.
using Sym3 = std::array<double, 6>;

void add_outer(Sym3& t, double c, const Vec3& e) {
  t[0] += c * e.x() * e.x(), t[1] += c * e.y() * e.y(), t[2] += c * e.z() * e.z();
  t[3] += c * e.x() * e.y(), t[4] += c * e.x() * e.z(), t[5] += c * e.y() * e.z();
}

// The mean of the two largest eigenvalues of t in absolute value.
double mean_of_largest_two(const Sym3& s) {
  Eigen::Vector3d lambda;
  if (s[3] == 0 && s[4] == 0 && s[5] == 0) {
    lambda = {s[0], s[1], s[2]};
  } else {
    Eigen::Matrix3d t;
    t << s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(t, Eigen::EigenvaluesOnly);  // closed form (3x3)
    lambda = solver.eigenvalues();
  }
  std::array<double, 3> a = {std::abs(lambda[0]), std::abs(lambda[1]), std::abs(lambda[2])};
  std::sort(a.begin(), a.end());
  return (a[2] + a[1]) / 2;
}

// An edge of the walk: from a vertex inside to its neighbour, and its id.
struct Edge {
  Index from, to, id;
};

// Room for `more` entries after the first `used` of v (the buffers only grow).
template <class T>
inline void room(std::vector<T>& v, std::size_t used, std::size_t more) {
  if (used + more > v.size()) [[unlikely]] v.resize(2 * (used + more));
}

}  // namespace

std::vector<std::vector<double>> msdm2_curvature(const Mesh& mesh, const Adjacency& adj, std::span<const double> radii,
                                                 double unit, const std::vector<std::vector<double>>* known,
                                                 std::span<const std::uint8_t> unchanged) {
  const std::size_t n = mesh.points.size(), ne = adj.edge_count(), scales = radii.size();
  const bool reuse = known && known->size() == scales && unchanged.size() == n;
  // Each interior edge's signed dihedral angle beta = asin((n_a x n_b) . e),
  // e from the larger vertex to the smaller, n_a the unit normal of the
  // triangle that runs from the smaller to the larger; kept as beta / |e|,
  // since the edge e, clipped to t e, adds (beta / |t e|) (t e)(t e)^T = t (beta / |e|) e e^T.
  std::vector<double> kappa(ne, 0.0);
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
    kappa[e] = std::asin(std::clamp(na.cross(nb).dot(d) / l, -1.0, 1.0)) / l;
  }
  std::vector<std::vector<double>> out(scales, std::vector<double>(n, 0.0));
  const Vec3* const points = mesh.points.data();
  const Index* const ring_vertex = adj.ring_vertex.data();
  const Index* const ring_edge = adj.ring_edge.data();
  const Index* const ring_offset = adj.ring_offset.data();
  const double* const beta = kappa.data();
#pragma omp parallel
  {
    std::vector<std::uint32_t> stamp(n, 0);
    std::uint32_t mark = 0;
    // The buffers only grow (room()); the walk keeps its counts.
    std::vector<Index> stack;
    std::vector<Edge> pending, next;  // the edges that left the last ball, and this one
    std::vector<double> num, den;     // per edge of next, its clip t = num / den
    std::vector<Sym3> inside(scales), clipped(scales);
#pragma omp for schedule(dynamic, 256)
    for (std::size_t c = 0; c < n; ++c) {
      if (ring_offset[c] == ring_offset[c + 1]) continue;
      if (reuse && unchanged[c]) {  // the same ball on both meshes: the same bits
        for (std::size_t s = 0; s < scales; ++s) out[s][c] = (*known)[s][c];
        continue;
      }
      if (++mark == 0) std::fill(stamp.begin(), stamp.end(), 0), mark = 1;
      const Vec3 o = points[c];
      std::fill(inside.begin(), inside.end(), Sym3{});
      std::fill(clipped.begin(), clipped.end(), Sym3{});
      stamp[c] = mark;
      room(stack, 0, 1);
      stack[0] = static_cast<Index>(c);
      std::size_t sp = 1, np = 0;  // the stack's and pending's counts
      for (std::size_t s = 0; s < scales; ++s) {
        const double r = radii[s];
        Sym3& in_sum = inside[s];
        std::size_t nn = 0;  // next's count
        // The edge v -> w at scale s: inside the ball, it counts whole at s and
        // every larger scale; leaving it, clipped at s (t from the quadratic,
        // divided after the walk), and again at s + 1. MEPP2's clip: a zero
        // edge or a miss (rounding, v on the sphere) is not cut.
        auto examine = [&](const Edge& x, const Vec3& p) __attribute__((always_inline)) {
          const Vec3& q = points[x.to];
          const Vec3 e = q - p;
          const double a = e.squaredNorm();
          bool in = a == 0 || (q - o).squaredNorm() < r * r;
          double top = 1, bottom = 1;
          if (!in) {
            const Vec3 u = p - o;
            const double b = 2 * e.dot(u), delta = b * b - 4 * a * (u.squaredNorm() - r * r);
            if (delta >= 0) {
              top = -b + std::sqrt(delta), bottom = 2 * a;
              if (top >= bottom) in = true;  // t >= 1, exactly (bottom > 0, division correctly rounded)
            }
          }
          if (in) {
            add_outer(in_sum, beta[x.id], e);
            if (stamp[x.to] != mark) stamp[x.to] = mark, stack[sp++] = x.to;
          } else {
            next[nn] = x, num[nn] = top, den[nn] = bottom, ++nn;
          }
        };
        room(next, 0, np), room(num, 0, np), room(den, 0, np), room(stack, sp, np);
        for (std::size_t j = 0; j < np; ++j) examine(pending[j], points[pending[j].from]);
        while (sp > 0) {
          const Index v = stack[--sp];
          const Vec3 p = points[v];
          const std::size_t begin = ring_offset[v], end = ring_offset[v + 1], degree = end - begin;
          room(next, nn, degree), room(num, nn, degree), room(den, nn, degree), room(stack, sp, degree);
          for (std::size_t k = begin; k < end; ++k) {
            // From the centre every edge; further on, the edges that lead away from it.
            if (v != c && !((points[ring_vertex[k]] - p).dot(p - o) > 0)) continue;
            examine({v, ring_vertex[k], ring_edge[k]}, p);
          }
        }
        // The clipped edges, in the walk's order: t = num / den (1 for a miss).
        Sym3& out_sum = clipped[s];
        for (std::size_t j = 0; j < nn; ++j) {
          const double t = num[j] / den[j];
          add_outer(out_sum, t * beta[next[j].id], points[next[j].to] - points[next[j].from]);
        }
        std::swap(pending, next);
        np = nn;
      }
      Sym3 whole{};
      for (std::size_t s = 0; s < scales; ++s) {
        Sym3 t = clipped[s];
        for (int j = 0; j < 6; ++j) whole[j] += inside[s][j], t[j] += whole[j];
        const double area = kPi * radii[s] * radii[s];
        for (double& x : t) x /= area;
        out[s][c] = unit * mean_of_largest_two(t);
      }
    }
  }
  return out;
}

}  // namespace tpdm::detail
