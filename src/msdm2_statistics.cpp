// MSDM2, stages 2 and 3: the matching of one mesh's vertices onto the other,
// and each vertex's local score from the curvature statistics over its
// neighbourhood (MEPP2's matching_multires_update, process_msdm2_per_vertex
// and compute_statistics; docs/metrics.md, MSDM2).
#include <algorithm>
#include <cmath>

#include "msdm2_stages.hpp"

namespace tpdm::detail {

namespace {

// MEPP2's clip of the statistics walk (sphere_clip_vector_msdm2), unlike the
// curvature's: a zero v, a miss or a negative t count as clipped and leave v
// as it is; a t below 1e-16 becomes 0.01.
bool clip_to_sphere(const Vec3& o, double r, const Vec3& p, Vec3& v) {
  const Vec3 w = p - o;
  const double a = v.squaredNorm(), b = 2 * v.dot(w), c = w.squaredNorm() - r * r;
  const double delta = b * b - 4 * a * c;
  if (a == 0 || delta < 0) return true;
  double t = (-b + std::sqrt(delta)) / (2 * a);
  if (t < 0) return true;
  if (t >= 1) return false;
  if (t < 1e-16) t = 0.01;
  v *= t;
  return true;
}

// Heron's formula, 0 for a degenerate triangle.
double heron(double a, double b, double c) {
  const double s = (a + b + c) / 2, q = s * (s - a) * (s - b) * (s - c);
  return q > 0 ? std::sqrt(q) : 0.0;
}

struct Sample {
  double c1, c2;  // curvature on the sampled mesh, and on the target at the matched point
  Vec3 p1, p2;    // where: on the sampled mesh, and its match on the target
};

}  // namespace

Msdm2Match msdm2_match(const Mesh& s, const Mesh& t, const SurfaceIndex& index, bool barycentric) {
  const std::size_t n = s.points.size();
  const SurfacePoints sp = project_points(index, s.points);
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

void msdm2_add_scale(const Mesh& mesh, const Adjacency& adj, std::span<const std::uint8_t> used,
                     std::span<const double> curv, const Msdm2Match& match, std::span<const double> matched,
                     double radius, double structure_weight, std::vector<double>& local) {
  const std::size_t n = mesh.points.size();
  const double sigma = radius / 2, inv_two_var = 1 / (2 * sigma * sigma);
#pragma omp parallel
  {
    std::vector<std::uint32_t> stamp(n, 0);
    std::vector<Index> stack;
    std::vector<Sample> samples;
    std::vector<double> w1, w2;
    std::uint32_t mark = 0;
#pragma omp for schedule(dynamic, 256)
    for (std::size_t c = 0; c < n; ++c) {
      if (!used[c]) continue;
      if (++mark == 0) std::fill(stamp.begin(), stamp.end(), 0), mark = 1;
      const Vec3& o = mesh.points[c];
      samples.assign(1, Sample{curv[c], matched[c], o, match.nearest[c]});
      stack.assign(1, static_cast<Index>(c));
      stamp[c] = mark;
      while (!stack.empty()) {
        const Index v = stack.back();
        stack.pop_back();
        const Vec3& p = mesh.points[v];
        for (Index w : adj.neighbours(v)) {
          Vec3 vec = mesh.points[w] - p;
          if (v != c && !(vec.dot(p - o) > 0)) continue;
          const double len_old = vec.norm();
          const bool clipped = clip_to_sphere(o, radius, p, vec);
          if (!clipped) {
            if (stamp[w] == mark) continue;  // already a sample
            stamp[w] = mark;
            stack.push_back(w);
          }
          if (clipped && len_old != 0) {
            // where the edge leaves the ball, both values interpolated along it
            const double s = vec.norm() / len_old;
            samples.push_back({(1 - s) * curv[v] + s * curv[w], (1 - s) * matched[v] + s * matched[w], p + vec,
                               match.nearest[v] + s * (match.nearest[w] - match.nearest[v])});
          } else {
            samples.push_back({curv[w], matched[w], mesh.points[w], match.nearest[w]});
          }
        }
      }
      // Gaussian weights of the distances to the vertex, and to its match.
      double sw1 = 0, sw2 = 0, m1 = 0, m2 = 0;
      w1.resize(samples.size());
      w2.resize(samples.size());
      for (std::size_t i = 0; i < samples.size(); ++i) {
        w1[i] = std::exp(-(samples[i].p1 - o).squaredNorm() * inv_two_var);
        w2[i] = std::exp(-(samples[i].p2 - match.nearest[c]).squaredNorm() * inv_two_var);
        sw1 += w1[i], sw2 += w2[i];
        m1 += samples[i].c1 * w1[i], m2 += samples[i].c2 * w2[i];
      }
      m1 /= sw1, m2 /= sw2;
      double v1 = 0, v2 = 0, cov = 0;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const double d1 = samples[i].c1 - m1, d2 = samples[i].c2 - m2;
        v1 += w1[i] * d1 * d1;
        v2 += w2[i] * d2 * d2;
        cov += w2[i] * d1 * d2;  // MEPP2: the second weights, over the first's sum
      }
      const double s1 = std::sqrt(v1 / sw1), s2 = std::sqrt(v2 / sw2);
      cov /= sw1;
      const double f1 = std::abs(m1 - m2) / (std::max(m1, m2) + 1);
      const double f2 = std::abs(s1 - s2) / (std::max(s1, s2) + 1);
      const double f3 = std::abs(s1 * s2 - cov) / (s1 * s2 + 1);
      local[c] += (f1 + f2 + structure_weight * f3) / (2 + structure_weight);
    }
  }
}

}  // namespace tpdm::detail
