// Section 3.3: roughness-based weights RW_gamma and RW_kappa, eq. 4 and 5.
#include "tpdm/roughness.hpp"

#include <algorithm>
#include <cmath>

#include "tpdm/statistics.hpp"
#include "scaling.hpp"

namespace tpdm {

std::vector<double> RoughnessWeights::weight() const {
  std::vector<double> w(rw_gamma.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = rw_gamma[i] * rw_kappa[i];
  return w;
}

double anisotropy(double kmin, double kmax, double epsilon) {
  const double denom = kmax + kmin + epsilon;
  return denom > 0 ? (kmax - kmin) / denom : 0.0;
}

double axial_circular_std(double sum_cos2, double sum_sin2, std::size_t n) {
  if (n == 0) return 0.0;
  // Mean resultant length of the doubled angles; the std of the doubled
  // angles is sqrt(-2 ln R), halved to come back to lines.
  const double R = std::clamp(std::hypot(sum_cos2, sum_sin2) / static_cast<double>(n), 1e-12, 1.0);
  return 0.5 * std::sqrt(-2.0 * std::log(R));
}

std::vector<double> cotangent_weights(const Mesh& mesh, const Adjacency& adj) {
  const std::size_t ne = adj.edge_count();
  std::vector<double> w(ne, 0.0);
  // cot of the angle at c opposite edge a-b in triangle f, halved; 0 when f is none.
  auto half_cot = [&](Index f, Index a, Index b) {
    const Triangle& t = mesh.triangles[f];
    Index c = a;
    for (Index x : t)
      if (x != a && x != b) c = x;
    const Vec3 u = mesh.points[a] - mesh.points[c];
    const Vec3 v = mesh.points[b] - mesh.points[c];
    const double cross = u.cross(v).norm();
    return cross > 0 ? 0.5 * u.dot(v) / cross : 0.0;
  };
#pragma omp parallel for schedule(static)
  for (std::size_t e = 0; e < ne; ++e) {
    const auto [a, b] = adj.edge_vertices[e];
    double sum = 0;
    const EdgeKind kind = adj.edge_kind[e];
    if (kind == EdgeKind::interior || kind == EdgeKind::border) {
      // Its (one or two) triangles are known: no scan of a vertex's
      // triangles, which is quadratic around a vertex of high valence.
      for (Index f : adj.edge_faces[e])
        if (f != kNoFace) sum += half_cot(f, a, b);
    } else {
      // Non-manifold or inconsistent: the triangles of the end with fewer
      // that hold the other end (in triangle order, as from either end).
      const bool from_a = adj.faces(a).size() <= adj.faces(b).size();
      const Index from = from_a ? a : b, other = from_a ? b : a;
      for (Index f : adj.faces(from)) {
        const Triangle& t = mesh.triangles[f];
        if (t[0] == other || t[1] == other || t[2] == other) sum += half_cot(f, a, b);
      }
    }
    w[e] = std::max(sum, 0.0);
  }
  return w;
}

std::vector<double> direction_roughness(const Adjacency& adj, const CurvatureField& field,
                                        std::span<const Vec3> normal) {
  const std::size_t nv = field.size();
  std::vector<double> out(nv, 0.0);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3& n = normal[i];
    if (n.squaredNorm() == 0) continue;
    // Orthonormal basis (t1, t2) of the tangent plane.
    const Vec3 helper = std::abs(n[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 t1 = n.cross(helper).normalized();
    const Vec3 t2 = n.cross(t1);
    double sc[2] = {0, 0}, ss[2] = {0, 0};
    std::size_t cnt[2] = {0, 0};
    for (Index j : adj.neighbours(static_cast<Index>(i))) {
      const Vec3* dirs[2] = {&field.dmin[j], &field.dmax[j]};
      for (int k = 0; k < 2; ++k) {
        const double x = dirs[k]->dot(t1);
        const double y = dirs[k]->dot(t2);
        const double r2 = x * x + y * y;
        if (!(r2 > 1e-24)) continue;  // direction along the normal: no tangent angle
        // cos 2phi and sin 2phi without trigonometry.
        sc[k] += (x * x - y * y) / r2;
        ss[k] += 2 * x * y / r2;
        ++cnt[k];
      }
    }
    out[i] = axial_circular_std(sc[0], ss[0], cnt[0]) + axial_circular_std(sc[1], ss[1], cnt[1]);
  }
  return out;
}

std::vector<double> curvature_roughness(const Adjacency& adj, const CurvatureField& field,
                                        const std::vector<double>& cot_weights, double epsilon) {
  const std::size_t nv = field.size();
  std::vector<double> out(nv, 0.0);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t i = 0; i < nv; ++i) {
    const auto ring = adj.neighbours(static_cast<Index>(i));
    if (ring.empty()) continue;
    const auto edges = adj.neighbour_edges(static_cast<Index>(i));
    double wsum = 0, hsum = 0;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Index j = ring[k];
      const double w = cot_weights[edges[k]];
      wsum += w;
      hsum += w * 0.5 * (field.kmin[j] + field.kmax[j]);
    }
    if (!(wsum > 0)) {  // every cotangent weight clamped: fall back to uniform weights
      wsum = static_cast<double>(ring.size());
      hsum = 0;
      for (Index j : ring) hsum += 0.5 * (field.kmin[j] + field.kmax[j]);
    }
    const double h = 0.5 * (field.kmin[i] + field.kmax[i]);
    const double denom = h + epsilon;
    out[i] = denom > 0 ? std::abs(h - hsum / wsum) / denom : 0.0;
  }
  return out;
}

std::vector<double> roughness_to_weight(std::span<const double> roughness, std::span<const std::uint8_t> mask,
                                        const RoughnessOptions& o) {
  const double lo = percentile(roughness, o.low_percentile, mask);
  const double hi = percentile(roughness, o.high_percentile, mask);
  std::vector<double> w(roughness.size(), o.weight_max);
  if (!(hi > lo)) return w;  // degenerate range
  const std::size_t n = roughness.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double t = std::clamp((roughness[i] - lo) / (hi - lo), 0.0, 1.0);
    w[i] = std::clamp(o.weight_max - t * (o.weight_max - o.weight_min), o.weight_min, o.weight_max);
  }
  return w;
}

RoughnessWeights roughness_weights(const Mesh& mesh, const Adjacency& adj, const CurvatureField& field,
                                   const RoughnessOptions& o) {
  // Far from unit size: on a copy scaled by 2^-k (exact); roughness is dimensionless.
  if (const int k = detail::normalising_exponent(mesh); k != 0) {
    CurvatureField f = field;
    for (double& x : f.kmin) x = std::ldexp(x, k);
    for (double& x : f.kmax) x = std::ldexp(x, k);
    RoughnessOptions so = o;
    so.epsilon = std::ldexp(o.epsilon, k);
    return roughness_weights(detail::scaled(mesh, k), adj, f, so);
  }
  const std::size_t nv = field.size();
  RoughnessWeights r;
  r.anisotropy.resize(nv);
  std::vector<std::uint8_t> used(nv), anisotropic(nv);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nv; ++i) {
    r.anisotropy[i] = anisotropy(field.kmin[i], field.kmax[i], o.epsilon);
    used[i] = adj.face_offset[i] != adj.face_offset[i + 1];
    anisotropic[i] = used[i] && r.anisotropy[i] >= o.anisotropy_threshold;
  }
  r.direction_roughness = direction_roughness(adj, field, vertex_normals(mesh, adj));
  r.curvature_roughness = curvature_roughness(adj, field, cotangent_weights(mesh, adj), o.epsilon);
  // The direction map is fitted on the anisotropic vertices only: elsewhere
  // directions are unreliable and RW_gamma is 1 anyway (docs/choices.md).
  r.rw_gamma = roughness_to_weight(r.direction_roughness, anisotropic, o);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nv; ++i)
    if (!anisotropic[i]) r.rw_gamma[i] = 1.0;
  r.rw_kappa = roughness_to_weight(r.curvature_roughness, used, o);
  return r;
}

}  // namespace tpdm
