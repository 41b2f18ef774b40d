// MSDM2, stage 1: curvature from the normal cycle over a ball, as MEPP2's
// geodes_principal_curvature_per_vert walks it (docs/metrics.md, MSDM2).
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "angle.hpp"
#include "clones.hpp"
#include "msdm2_stages.hpp"
#include "visit_order.hpp"

namespace tpdm::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A symmetric 3x3 tensor: xx, yy, zz, xy, xz, yz.
using Sym3 = std::array<double, 6>;

void add_outer(Sym3& t, double c, const Vec3& e) {
  t[0] += c * e.x() * e.x(), t[1] += c * e.y() * e.y(), t[2] += c * e.z() * e.z();
  t[3] += c * e.x() * e.y(), t[4] += c * e.x() * e.z(), t[5] += c * e.y() * e.z();
}

// cos and sin on [0, pi/3]: Taylor series in z = x^2 to x^20 and x^21
// (truncation below 3e-21), Horner's scheme; operations that vectorise.
inline double cos_third(double x) {
  const double z = x * x;
  return 1 + z * (-1.0 / 2 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 +
         z * (1.0 / 479001600 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0 +
         z * (-1.0 / 6402373705728000.0 + z * (1.0 / 2432902008176640000.0))))))))));
}
inline double sin_third(double x) {
  const double z = x * x;
  return x + (x * z) * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (-1.0 / 39916800 +
         z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0 +
         z * (-1.0 / 121645100408832000.0 + z * (1.0 / 51090942171709440000.0))))))))));
}

// Tensors waiting for msdm2_mean_of_largest_two, and where each result goes.
struct TensorBatch {
  static constexpr std::size_t kSize = 256;
  double t[6][kSize];
  double* to[kSize];
  std::size_t count = 0;
  const double unit;
  explicit TensorBatch(double u) : unit(u) {}
  void add(const Sym3& s, double* where) {
    for (int j = 0; j < 6; ++j) t[j][count] = s[j];
    to[count++] = where;
    if (count == kSize) flush();
  }
  void flush() {
    const double* columns[6] = {t[0], t[1], t[2], t[3], t[4], t[5]};
    double result[kSize];
    msdm2_mean_of_largest_two(columns, count, unit, result);
    for (std::size_t i = 0; i < count; ++i) *to[i] = result[i];
    count = 0;
  }
};

// An edge of the walk: from a vertex inside to its neighbour, and its id.
struct Edge {
  Index from, to, id;
};

}  // namespace

TPDM_CLONES void msdm2_mean_of_largest_two(const double* const* t, std::size_t n, double unit, double* __restrict out) {
  const double inv3 = 1.0 / 3, sqrt3 = 1.7320508075688772;  // sqrt(3)
  const double *__restrict t0 = t[0], *__restrict t1 = t[1], *__restrict t2 = t[2];
  const double *__restrict t3 = t[3], *__restrict t4 = t[4], *__restrict t5 = t[5];
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double xx = t0[i], yy = t1[i], zz = t2[i], xy = t3[i], xz = t4[i], yz = t5[i];
    const double shift = ((xx + yy) + zz) / 3;
    double a = xx - shift, b = yy - shift, c = zz - shift, d = xy, e = xz, f = yz;
    auto larger = [](double m, double v) { return std::abs(v) > m ? std::abs(v) : m; };
    const double scale = larger(larger(larger(larger(larger(std::abs(a), b), c), d), e), f);
    const double divide = scale > 0 ? scale : 1.0;
    a /= divide, b /= divide, c /= divide, d /= divide, e /= divide, f /= divide;
    const double c0 = a * b * c + 2 * d * e * f - a * f * f - b * e * e - c * d * d;
    const double c1 = a * b - d * d + a * c - e * e + b * c - f * f;
    const double c2 = a + b + c;
    const double c2_over_3 = c2 * inv3;
    double a_over_3 = (c2 * c2_over_3 - c1) * inv3;
    a_over_3 = a_over_3 > 0 ? a_over_3 : 0.0;
    const double half_b = 0.5 * (c0 + c2_over_3 * (2 * c2_over_3 * c2_over_3 - c1));
    double q = a_over_3 * a_over_3 * a_over_3 - half_b * half_b;
    q = q > 0 ? q : 0.0;
    const double rho = std::sqrt(a_over_3);
    const double theta = polynomial_atan2_upper(std::sqrt(q), half_b) * inv3;
    const double cos_theta = cos_third(theta), sin_theta = sin_third(theta);
    const double r0 = c2_over_3 - rho * (cos_theta + sqrt3 * sin_theta);
    const double r1 = c2_over_3 - rho * (cos_theta - sqrt3 * sin_theta);
    const double r2 = c2_over_3 + 2 * rho * cos_theta;
    const bool diagonal = xy == 0 && xz == 0 && yz == 0;
    const double l0 = diagonal ? xx : r0 * scale + shift, l1 = diagonal ? yy : r1 * scale + shift,
                 l2 = diagonal ? zz : r2 * scale + shift;
    const double x = std::abs(l0), y = std::abs(l1), z = std::abs(l2);
    const double hi = x > y ? x : y, lo = x > y ? y : x;
    const double largest = hi > z ? hi : z, middle = hi > z ? (lo > z ? lo : z) : hi;
    out[i] = unit * ((largest + middle) / 2);
  }
}

namespace {

// msdm2_curvature in the mesh's own order.
std::vector<std::vector<double>> curvature_walks(const Mesh& mesh, const Adjacency& adj, std::span<const double> radii,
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
    auto batch = std::make_unique<TensorBatch>(unit);
#pragma omp for schedule(dynamic, 256) nowait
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
        batch->add(t, &out[s][c]);
      }
    }
    batch->flush();
  }
  return out;
}

}  // namespace

std::vector<std::vector<double>> msdm2_curvature(const Mesh& mesh, const Adjacency& adj, std::span<const double> radii,
                                                 double unit, const std::vector<std::vector<double>>* known,
                                                 std::span<const std::uint8_t> unchanged) {
  if (vertex_order_is_local(mesh)) return curvature_walks(mesh, adj, radii, unit, known, unchanged);
  // Vertices listed in no local order: the walk on a renumbered copy (visit_order.hpp).
  const bool reuse = known && known->size() == radii.size() && unchanged.size() == mesh.points.size();
  const Renumbered r = renumbered(mesh, breadth_first_order(adj));
  std::vector<std::vector<double>> k;
  std::vector<std::uint8_t> u;
  if (reuse) {
    for (const auto& x : *known) k.push_back(in_new_order(std::span(x), r.order));
    u = in_new_order(unchanged, r.order);
  }
  std::vector<std::vector<double>> out = curvature_walks(r.mesh, r.adjacency, radii, unit, reuse ? &k : nullptr, u);
  for (auto& x : out) x = in_input_order(x, r.order);
  return out;
}

}  // namespace tpdm::detail
