// MSDM2, stages 2 and 3: the matching of one mesh's vertices onto the other,
// and each vertex's local score from the curvature statistics over its
// neighbourhood (MEPP2's matching_multires_update, process_msdm2_per_vertex
// and compute_statistics; docs/metrics.md, MSDM2).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "clones.hpp"
#include "exp_negative.hpp"
#include "msdm2_stages.hpp"
#include "visit_order.hpp"

namespace tpdm::detail {

namespace {

// Heron's formula, 0 for a degenerate triangle.
double heron(double a, double b, double c) {
  const double s = (a + b + c) / 2, q = s * (s - a) * (s - b) * (s - c);
  return q > 0 ? std::sqrt(q) : 0.0;
}

}  // namespace

Msdm2Match msdm2_match(const Mesh& s, const Mesh& t, const SurfaceIndex& index, bool barycentric,
                       const Adjacency* t_adj) {
  const std::size_t n = s.points.size();
  // With as many vertices, a tie goes to the triangles of the same vertex
  // (an identical copy, coincident vertices included, then gives 0), and
  // the distance to that vertex bounds the search (the same closest point:
  // where no triangle lies within it, project_points searches without); a
  // vertex left where it was is matched among its own triangles (t_adj).
  const bool same = s.points.size() == t.points.size();
  std::vector<double> bound(n, std::numeric_limits<double>::infinity());
  if (same) {
#pragma omp parallel for schedule(static)
    for (std::size_t v = 0; v < n; ++v) bound[v] = (s.points[v] - t.points[v]).norm();
  }
  const SurfacePoints sp = project_points(index, s.points, {}, bound, same, t_adj);
  Msdm2Match m;
  m.nearest.resize(n);
  m.face.resize(n);
  m.weight.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v) {
    const SurfacePoint& q = sp[v];
    const Triangle& f = t.triangles[q.face];
    const Vec3 &x1 = t.points[f[0]], &x2 = t.points[f[1]], &x3 = t.points[f[2]];
    m.face[v] = q.face;
    m.nearest[v] = q.bary[0] * x1 + q.bary[1] * x2 + q.bary[2] * x3;
    int at = -1;  // the same vertex, unmoved: its own values, exactly
    for (int k = 0; k < 3; ++k)
      if (same && f[k] == v && t.points[f[k]] == s.points[v]) at = k;
    if (at >= 0) {
      m.nearest[v] = t.points[f[at]];
      m.weight[v] = {0.0, 0.0, 0.0};
      m.weight[v][at] = 1.0;
      continue;
    }
    if (barycentric) {
      m.weight[v] = q.bary;
      continue;
    }
    // MEPP2: the areas of the triangles of each side with the vertex itself (not its projection).
    const Vec3& p = s.points[v];
    const double l1 = (x3 - x2).norm(), l2 = (x1 - x3).norm(), l3 = (x1 - x2).norm();
    const double t1 = (x1 - p).norm(), t2 = (x2 - p).norm(), t3 = (x3 - p).norm();
    const double a1 = heron(l1, t2, t3), a2 = heron(l2, t1, t3), a3 = heron(l3, t1, t2), sum = a1 + a2 + a3;
    m.weight[v] = sum > 0 ? std::array<double, 3>{a1 / sum, a2 / sum, a3 / sum}
                          : std::array<double, 3>{1.0 / 3, 1.0 / 3, 1.0 / 3};
  }
  return m;
}

namespace {

// The samples of one vertex's balls, from one walk: MEPP2's walk at radius R
// takes the centre, each vertex it reaches (through edges that lead away from
// the centre and end inside the ball) once, and the point where each such edge
// leaves the ball. The balls are nested, so the walk at each larger radius
// goes on from the edges that left the smaller one; the vertices and the
// crossings come out in the order of the scales.
struct Walk {
  std::vector<std::uint32_t> stamp;
  std::uint32_t mark = 0;
  // The buffers below only grow (room()); the walk keeps its counts.
  std::vector<Index> vertex;                  // the vertices reached, in the order of the walk (its queue)
  std::vector<double> d1, d2;                 // their squared distances to the centre, and their matches' to its match
  std::vector<std::size_t> vertex_end;        // per scale, the end of its vertices (they are a prefix)
  std::vector<std::array<Index, 2>> crossing; // per scale, the edges that leave its ball
  std::vector<std::size_t> crossing_end;
  std::vector<double> qa, qb, qc, s;          // per crossing, its quadratic (t^2, t, 1) and where it crosses
  std::vector<double> w1, w2, c1, c2;         // per scale and sample, the weights and the values
};

void walk_balls(const Mesh& mesh, const Adjacency& adj, const Msdm2Match& match, std::span<const double> radii,
                Index c, Walk& k) {
  if (++k.mark == 0) std::fill(k.stamp.begin(), k.stamp.end(), 0), k.mark = 1;
  const std::uint32_t mark = k.mark;
  std::uint32_t* const stamp = k.stamp.data();
  const Vec3* const points = mesh.points.data();
  const Index* const ring_vertex = adj.ring_vertex.data();
  const Index* const ring_offset = adj.ring_offset.data();
  const Vec3 o = points[c];
  room(k.vertex, 0, 1), room(k.d1, 0, 1);
  k.vertex[0] = c, k.d1[0] = 0.0;
  std::size_t nv = 1, nc = 0;  // the vertices and crossings so far
  k.vertex_end.clear();
  k.crossing_end.clear();
  stamp[c] = mark;
  std::size_t left = 0, left_end = 0;  // the crossings of the last scale
  for (std::size_t scale = 0; scale < radii.size(); ++scale) {
    const double r2 = radii[scale] * radii[scale];
    // The queue: the vertices that this scale reaches (the centre at the first).
    std::size_t head = scale == 0 ? 0 : nv;
    Index* vertex = nullptr;
    double* d1 = nullptr;
    std::array<Index, 2>* crossing = nullptr;
    double *qa = nullptr, *qb = nullptr, *qc = nullptr;
    // Room in every buffer for `more` entries of each, and the pointers to them.
    auto grow = [&](std::size_t more) {
      room(k.vertex, nv, more), room(k.d1, nv, more), room(k.crossing, nc, more);
      room(k.qa, nc, more), room(k.qb, nc, more), room(k.qc, nc, more);
      vertex = k.vertex.data(), d1 = k.d1.data(), crossing = k.crossing.data();
      qa = k.qa.data(), qb = k.qb.data(), qc = k.qc.data();
    };
    grow(left_end - left);
    // The edge v -> w: a sample if w is inside the ball, else a crossing (and
    // an edge of zero length, as MEPP2) with its clip's quadratic in t,
    // |p + t e - o|^2 = r^2: e = w - v, eu = e.(v - o), uu = |v - o|^2 - r^2.
    auto edge = [&](Index v, Index w, const Vec3& p, const Vec3& e, double eu, double uu) __attribute__((always_inline)) {
      const Vec3& q = points[w];
      const double dw = (q - o).squaredNorm();
      if (dw < r2 && q != p) {
        stamp[w] = mark;
        vertex[nv] = w, d1[nv++] = dw;
      } else {
        qa[nc] = e.squaredNorm(), qb[nc] = 2 * eu, qc[nc] = uu;
        crossing[nc++] = {v, w};
      }
    };
    for (std::size_t j = left; j < left_end; ++j) {
      const auto x = crossing[j];  // an edge that left the smaller ball
      if (stamp[x[1]] != mark) {
        const Vec3& p = points[x[0]];
        const Vec3 e = points[x[1]] - p, u = p - o;
        edge(x[0], x[1], p, e, e.dot(u), u.squaredNorm() - r2);
      }
    }
    // Breadth first, so that the rings of the vertices next in the queue can
    // be fetched while this one's are tested. MEPP2 goes depth first, in its
    // own ring order: the samples are the same (the vertices reached do not
    // depend on the order), only the sums take them in another order; where
    // two vertices coincide, an edge of zero length is a crossing only while
    // its far end is not yet reached, which does depend on the order.
    while (head < nv) {
      const Index v = vertex[head++];
      if (head + 3 < nv) __builtin_prefetch(ring_vertex + ring_offset[vertex[head + 3]]);
      if (head + 7 < nv) __builtin_prefetch(ring_offset + vertex[head + 7]);
      const Index* w = ring_vertex + ring_offset[v];
      const Index* const w_end = ring_vertex + ring_offset[v + 1];
      const std::size_t degree = w_end - w;
      if (nv + degree > k.vertex.size() || nc + degree > k.crossing.size()) [[unlikely]]
        grow(degree);
      const Vec3 p = points[v];
      const Vec3 u = p - o;
      const double uu = u.squaredNorm() - r2;
      for (; w < w_end; ++w) {
        if (stamp[*w] == mark) continue;  // already a sample (and inside: its edges give none)
        const Vec3 e = points[*w] - p;
        const double eu = e.dot(u);
        if (v != c && !(eu > 0)) continue;  // leads back towards the centre
        edge(v, *w, p, e, eu, uu);
      }
    }
    left = left_end, left_end = nc;
    k.vertex_end.push_back(nv);
    k.crossing_end.push_back(nc);
  }
  // The matches' squared distances, once the vertices are known.
  room(k.d2, 0, nv);
  const Vec3 oc = match.nearest[c];
  const Vec3* const nearest = match.nearest.data();
  for (std::size_t j = 0; j < nv; ++j) k.d2[j] = (nearest[k.vertex[j]] - oc).squaredNorm();
}

// Where each crossing leaves its ball: the root t of |p + t e - o| = r (the
// quadratic qa t^2 + qb t + qc, from the walk), as MEPP2's clip of the
// statistics walk (sphere_clip_vector_msdm2): a zero edge, a miss or a
// negative t leave the edge whole (1); a t below 1e-16 is 0.01. In vector
// registers (clones.hpp: the same bits in every clone, square roots and
// divisions being exact to the last bit).
TPDM_CLONES void crossing_roots(const double* qa, const double* qb, const double* qc, double* s, std::size_t m) {
#pragma omp simd
  for (std::size_t j = 0; j < m; ++j) {
    const double a = qa[j], b = qb[j], delta = b * b - 4 * a * qc[j];
    const double t = (-b + std::sqrt(delta >= 0 ? delta : 0.0)) / (a != 0 ? 2 * a : 1.0);
    const double clipped = t < 1e-16 ? 0.01 : (t < 1 ? t : 1.0);  // 1: the end lies on the sphere
    s[j] = (a == 0 || delta < 0 || t < 0) ? 1.0 : clipped;
  }
}

// One scale's m vertex samples: their squared distances times g (their
// weights' exponents) and their values, from each vertex's row of `stride`
// values (value1 and value2 point at the scale's two columns). Apart from
// the crossings, so that the loops vectorise (the values gathered).
TPDM_CLONES void vertex_samples(std::size_t m, const Index* vertex, const double* d1, const double* d2, double g,
                                const double* value1, const double* value2, std::size_t stride, double* w1,
                                double* w2, double* c1, double* c2) {
  for (std::size_t j = 0; j < m; ++j) w1[j] = d1[j] * g, w2[j] = d2[j] * g;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t row = std::size_t(vertex[j]) * stride;
    c1[j] = value1[row], c2[j] = value2[row];
  }
}

// The Gaussian-weighted statistics of one scale's m samples (MEPP2's
// compute_statistics): the weights' sums, the weighted means, the weighted
// squared deviations and the deviations' products with the second weights.
struct Moments {
  double sw1, sw2, m1, m2, v1, v2, cov;
};

// Each sum in kParts partial sums, sample j in part j mod kParts, then the
// parts added in a fixed tree: the same bits in every clone (clones.hpp) and
// for any thread count; identical samples still give v1 = v2 = cov exactly.
constexpr std::size_t kParts = 8;
using Parts = double __attribute__((vector_size(kParts * sizeof(double))));

__attribute__((always_inline)) inline double sum_of_parts(const Parts& p) {
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}

TPDM_CLONES Moments weighted_moments(const double* w1, const double* w2, const double* c1, const double* c2,
                                     std::size_t m) {
  Parts sw1{}, sw2{}, m1{}, m2{};
  std::size_t j = 0;
  for (; j + kParts <= m; j += kParts) {
    Parts a, b, x, y;
    std::memcpy(&a, w1 + j, sizeof a), std::memcpy(&b, w2 + j, sizeof b);
    std::memcpy(&x, c1 + j, sizeof x), std::memcpy(&y, c2 + j, sizeof y);
    sw1 += a, sw2 += b;
    m1 += x * a, m2 += y * b;
  }
  for (std::size_t l = 0; j + l < m; ++l) {
    sw1[l] += w1[j + l], sw2[l] += w2[j + l];
    m1[l] += c1[j + l] * w1[j + l], m2[l] += c2[j + l] * w2[j + l];
  }
  Moments r{};
  r.sw1 = sum_of_parts(sw1), r.sw2 = sum_of_parts(sw2);
  r.m1 = sum_of_parts(m1) / r.sw1, r.m2 = sum_of_parts(m2) / r.sw2;
  Parts v1{}, v2{}, cov{};
  const Parts mean1 = Parts{} + r.m1, mean2 = Parts{} + r.m2;
  for (j = 0; j + kParts <= m; j += kParts) {
    Parts a, b, x, y;
    std::memcpy(&a, w1 + j, sizeof a), std::memcpy(&b, w2 + j, sizeof b);
    std::memcpy(&x, c1 + j, sizeof x), std::memcpy(&y, c2 + j, sizeof y);
    const Parts d1 = x - mean1, d2 = y - mean2;
    v1 += a * d1 * d1;
    v2 += b * d2 * d2;
    cov += b * d1 * d2;  // MEPP2: the second weights, over the first's sum
  }
  for (std::size_t l = 0; j + l < m; ++l) {
    const double d1 = c1[j + l] - r.m1, d2 = c2[j + l] - r.m2;
    v1[l] += w1[j + l] * d1 * d1;
    v2[l] += w2[j + l] * d2 * d2;
    cov[l] += w2[j + l] * d1 * d2;
  }
  r.v1 = sum_of_parts(v1), r.v2 = sum_of_parts(v2), r.cov = sum_of_parts(cov);
  return r;
}

// msdm2_add_scales in the mesh's own order.
void add_scales(const Mesh& mesh, const Adjacency& adj, std::span<const std::uint8_t> used,
                std::span<const double> values, const Msdm2Match& match, std::span<const double> radii,
                double structure_weight, std::vector<double>& local) {
  const std::size_t n = mesh.points.size();
  const std::size_t scales = radii.size(), stride = 2 * scales;
  const double* val = values.data();
#pragma omp parallel
  {
    Walk k;
    k.stamp.assign(n, 0);
#pragma omp for schedule(dynamic, 256)
    for (std::size_t c = 0; c < n; ++c) {
      if (!used[c]) continue;
      walk_balls(mesh, adj, match, radii, static_cast<Index>(c), k);
      k.s.resize(k.crossing_end.back());
      crossing_roots(k.qa.data(), k.qb.data(), k.qc.data(), k.s.data(), k.s.size());
      const Vec3& o = mesh.points[c];
      const Vec3& oc = match.nearest[c];
      // Every scale's samples side by side: the vertices of every ball up to
      // it, then its own crossings; the squared distances times 1 / 2 sigma^2
      // become the weights in one call.
      std::size_t total = 0;
      for (std::size_t i = 0; i < scales; ++i)
        total += k.vertex_end[i] + k.crossing_end[i] - (i ? k.crossing_end[i - 1] : 0);
      k.w1.resize(total), k.w2.resize(total), k.c1.resize(total), k.c2.resize(total);
      for (std::size_t i = 0, at = 0; i < scales; ++i) {
        const double sigma = radii[i] / 2, g = 1 / (2 * sigma * sigma);
        vertex_samples(k.vertex_end[i], k.vertex.data(), k.d1.data(), k.d2.data(), g, val + i, val + scales + i,
                       stride, k.w1.data() + at, k.w2.data() + at, k.c1.data() + at, k.c2.data() + at);
        at += k.vertex_end[i];
        for (std::size_t j = i ? k.crossing_end[i - 1] : 0; j < k.crossing_end[i]; ++j, ++at) {
          const Index from = k.crossing[j][0], to = k.crossing[j][1];
          const double s = k.s[j];
          const Vec3 p1 = mesh.points[from] + s * (mesh.points[to] - mesh.points[from]);
          const Vec3 p2 = match.nearest[from] + s * (match.nearest[to] - match.nearest[from]);
          const double *x = val + std::size_t(from) * stride, *y = val + std::size_t(to) * stride;
          k.w1[at] = (p1 - o).squaredNorm() * g, k.w2[at] = (p2 - oc).squaredNorm() * g;
          k.c1[at] = (1 - s) * x[i] + s * y[i], k.c2[at] = (1 - s) * x[scales + i] + s * y[scales + i];
        }
      }
      exp_negative(k.w1.data(), total);
      exp_negative(k.w2.data(), total);
      double score = 0;
      for (std::size_t i = 0, begin = 0; i < scales; ++i) {
        const std::size_t end = begin + k.vertex_end[i] + k.crossing_end[i] - (i ? k.crossing_end[i - 1] : 0);
        const Moments m = weighted_moments(k.w1.data() + begin, k.w2.data() + begin, k.c1.data() + begin,
                                           k.c2.data() + begin, end - begin);
        begin = end;
        const double m1 = m.m1, m2 = m.m2, sw1 = m.sw1, sw2 = m.sw2;
        const double s1 = std::sqrt(m.v1 / sw1), s2 = std::sqrt(m.v2 / sw2);
        const double s12 = std::sqrt((m.v1 / sw1) * (m.v2 / sw2));  // s1 s2, exactly cov for identical samples
        const double cov = m.cov / sw1;
        const double f1 = std::abs(m1 - m2) / (std::max(m1, m2) + 1);
        const double f2 = std::abs(s1 - s2) / (std::max(s1, s2) + 1);
        const double f3 = std::abs(s12 - cov) / (s12 + 1);
        score += (f1 + f2 + structure_weight * f3) / (2 + structure_weight);
      }
      local[c] += score;
    }
  }
}

}  // namespace

void msdm2_add_scales(const Mesh& mesh, const Adjacency& adj, std::span<const std::uint8_t> used,
                      std::span<const double> values, const Msdm2Match& match, std::span<const double> radii,
                      double structure_weight, std::vector<double>& local) {
  if (vertex_order_is_local(mesh)) return add_scales(mesh, adj, used, values, match, radii, structure_weight, local);
  // Vertices listed in no local order: the walk on a renumbered copy (visit_order.hpp).
  const std::size_t n = mesh.points.size(), stride = 2 * radii.size();
  const Renumbered r = renumbered(mesh, breadth_first_order(adj));
  std::vector<double> v(values.size());
  for (std::size_t k = 0; k < n; ++k)
    std::copy_n(values.data() + std::size_t(r.order[k]) * stride, stride, v.data() + k * stride);
  Msdm2Match m;  // the walk reads the matched points alone
  m.nearest = in_new_order(std::span(match.nearest), r.order);
  std::vector<double> out(n, 0.0);
  add_scales(r.mesh, r.adjacency, in_new_order(used, r.order), v, m, radii, structure_weight, out);
  for (std::size_t k = 0; k < n; ++k) local[r.order[k]] += out[k];
}

}  // namespace tpdm::detail
