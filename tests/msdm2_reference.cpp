#include "msdm2_reference.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace tpdm::test {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Neighbours of each vertex, and the triangle on the left of each directed edge.
struct Rings {
  std::vector<std::set<Index>> around;
  std::map<std::pair<Index, Index>, std::size_t> left;
  explicit Rings(const Mesh& m) : around(m.points.size()) {
    for (std::size_t f = 0; f < m.triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = m.triangles[f][k], b = m.triangles[f][(k + 1) % 3];
        around[a].insert(b), around[b].insert(a);
        left[{a, b}] = f;
      }
  }
};

Vec3 unit_normal(const Mesh& m, std::size_t f) {
  const Vec3 &a = m.points[m.triangles[f][0]], &b = m.points[m.triangles[f][1]], &c = m.points[m.triangles[f][2]];
  const Vec3 n = (b - a).cross(c - a);
  return n / n.norm();
}

// The curvature walk's clip of the edge vector e from p (inside the ball of
// radius r around o): false when its end is inside (a zero edge included),
// else true with e cut to the sphere (left whole where the quadratic misses).
bool clip_for_curvature(const Vec3& o, double r, const Vec3& p, Vec3& e) {
  const double a = e.dot(e);
  if (a == 0) return false;
  const double b = 2 * e.dot(p - o), c = (p - o).dot(p - o) - r * r, delta = b * b - 4 * a * c;
  if (delta < 0) return true;
  const double t = (-b + std::sqrt(delta)) / (2 * a);
  if (t >= 1) return false;
  e *= t;
  return true;
}

// The statistics walk's clip: a zero edge, a miss or a negative root leave
// the edge whole but count as cut; a root below 1e-16 becomes 0.01.
bool clip_for_statistics(const Vec3& o, double r, const Vec3& p, Vec3& e) {
  const double a = e.dot(e), b = 2 * e.dot(p - o), c = (p - o).dot(p - o) - r * r, delta = b * b - 4 * a * c;
  if (a == 0 || delta < 0) return true;
  double t = (-b + std::sqrt(delta)) / (2 * a);
  if (t < 0) return true;
  if (t >= 1) return false;
  if (t < 1e-16) t = 0.01;
  e *= t;
  return true;
}

// MEPP2's walk from c: depth first, from c along every edge, from any other
// vertex reached along the edges that lead away from c. edge(v, w, p, e)
// sees each such edge (p the point of v, e = w - p, which it may clip) and
// returns whether w is inside; reached(w) is called once per vertex reached.
template <class Edge, class Reached>
void walk_outward(const Mesh& m, const Rings& rings, Index c, Edge edge, Reached reached) {
  const Vec3 o = m.points[c];
  std::set<Index> seen{c};
  std::vector<Index> stack{c};
  while (!stack.empty()) {
    const Index v = stack.back();
    stack.pop_back();
    const Vec3 p = m.points[v];
    for (const Index w : rings.around[v]) {
      Vec3 e = m.points[w] - p;
      if (v != c && !(e.dot(p - o) > 0)) continue;
      if (edge(v, w, p, e) && seen.insert(w).second) stack.push_back(w), reached(w);
    }
  }
}

// (|k1| + |k2|) / 2 x unit at every vertex, the ball of radius r.
std::vector<double> curvature(const Mesh& m, const Rings& rings, double r, double unit) {
  std::vector<double> out(m.points.size(), 0.0);
  for (Index c = 0; c < m.points.size(); ++c) {
    if (rings.around[c].empty()) continue;
    const Vec3 o = m.points[c];
    Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
    auto edge = [&](Index v, Index w, const Vec3& p, Vec3& e) {
      const bool cut = clip_for_curvature(o, r, p, e);
      const auto f1 = rings.left.find({w, v}), f2 = rings.left.find({v, w});
      const double length = e.norm();
      if (f1 != rings.left.end() && f2 != rings.left.end() && length > 0) {
        const double sine = unit_normal(m, f1->second).cross(unit_normal(m, f2->second)).dot(e) / length;
        const double beta = std::asin(std::clamp(sine, -1.0, 1.0));
        tensor += (beta / length) * (e * e.transpose());
      }
      return !cut;
    };
    walk_outward(m, rings, c, edge, [](Index) {});
    tensor /= kPi * r * r;
    Eigen::Vector3d k = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor, Eigen::EigenvaluesOnly).eigenvalues();
    std::sort(k.data(), k.data() + 3, [](double x, double y) { return std::abs(x) > std::abs(y); });
    out[c] = (std::abs(k[0]) + std::abs(k[1])) / 2 * unit;
  }
  return out;
}

// The closest point of triangle (a, b, c) to p: the projection when it falls
// inside, else the closest point of the three sides.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  if (p == a || p == b || p == c) return p;
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0) {
    const Vec3 q = p - (n.dot(p - a) / nn) * n;
    const double u = (c - b).cross(q - b).dot(n), v = (a - c).cross(q - c).dot(n), w = (b - a).cross(q - a).dot(n);
    if (u >= 0 && v >= 0 && w >= 0) return q;
  }
  Vec3 best = a;
  for (const auto& [s, t] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const Vec3 e = t - s;
    const double len2 = e.squaredNorm();
    const double x = len2 > 0 ? (p - s).dot(e) / len2 : 0.0;
    const Vec3 q = x <= 0 ? s : x >= 1 ? t : Vec3(s + x * e);  // a corner exactly
    if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
  }
  return best;
}

double heron(double a, double b, double c) {
  const double s = (a + b + c) / 2, q = s * (s - a) * (s - b) * (s - c);
  return q > 0 ? std::sqrt(q) : 0.0;
}

struct Match {
  Vec3 nearest;
  std::size_t face;
  std::array<double, 3> weight;  // of the face's three vertices' values
};

// Each triangle's centroid and the radius of the sphere there that holds it:
// |p - centre| - radius bounds the distance from below.
struct Spheres {
  std::vector<Vec3> centre;
  std::vector<double> radius;
  double floor;  // the rounding of a squared distance near 0: (1e-14 x the coordinates' size)^2
  explicit Spheres(const Mesh& t) {
    const BoundingBox box = bounding_box(t);
    const double size = std::max(box.max.cwiseAbs().maxCoeff(), box.min.cwiseAbs().maxCoeff());
    floor = (1e-14 * size) * (1e-14 * size);
    for (const Triangle& x : t.triangles) {
      const Vec3 c = (t.points[x[0]] + t.points[x[1]] + t.points[x[2]]) / 3;
      double r = 0;
      for (const Index k : x) r = std::max(r, (t.points[k] - c).norm());
      centre.push_back(c), radius.push_back(r * (1 + 1e-9));
    }
  }
};

Match match(const Mesh& s, const Mesh& t, const Spheres& spheres, Index v, const std::vector<Index>* faces) {
  const Vec3 p = s.points[v];
  auto below = [&](std::size_t f) {  // a lower bound of the distance to triangle f, squared
    const double d = (p - spheres.centre[f]).norm() - spheres.radius[f];
    return d > 0 ? d * d : 0.0;
  };
  auto distance = [&](std::size_t f) {
    const Triangle& x = t.triangles[f];
    return (closest_on_triangle(p, t.points[x[0]], t.points[x[1]], t.points[x[2]]) - p).squaredNorm();
  };
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < t.triangles.size(); ++f)
    if (below(f) <= least) least = std::min(least, distance(f));
  // The closest triangles, to rounding (another implementation's rounding
  // decides between them): `faces`' choice if given, else one that holds
  // vertex v (when the meshes have as many vertices), else the first.
  const double tied = least * (1 + 1e-9) + spheres.floor;
  const bool same = s.points.size() == t.points.size();
  std::vector<std::size_t> closest;
  for (std::size_t f = 0; f < t.triangles.size(); ++f)
    if (below(f) <= tied && distance(f) <= tied) closest.push_back(f);
  std::size_t face = closest.front();
  for (const std::size_t f : closest) {
    const Triangle& x = t.triangles[f];
    if (same && (x[0] == v || x[1] == v || x[2] == v)) {
      face = f;
      break;
    }
  }
  if (faces && closest.size() > 1) {
    if (std::find(closest.begin(), closest.end(), std::size_t((*faces)[v])) == closest.end())
      throw std::runtime_error("msdm2_reference_local: the given triangle of vertex " + std::to_string(v) +
                               " is not one of its closest");
    face = (*faces)[v];
  }
  const Triangle& x = t.triangles[face];
  const Vec3 &x1 = t.points[x[0]], &x2 = t.points[x[1]], &x3 = t.points[x[2]];
  Match m{closest_on_triangle(p, x1, x2, x3), face, {}};
  // The areas of the triangles that each side makes with the vertex itself.
  const double a1 = heron((x3 - x2).norm(), (x2 - p).norm(), (x3 - p).norm());
  const double a2 = heron((x1 - x3).norm(), (x1 - p).norm(), (x3 - p).norm());
  const double a3 = heron((x1 - x2).norm(), (x1 - p).norm(), (x2 - p).norm());
  const double sum = a1 + a2 + a3;
  m.weight = sum > 0 ? std::array<double, 3>{a1 / sum, a2 / sum, a3 / sum} : std::array<double, 3>{1.0 / 3, 1.0 / 3, 1.0 / 3};
  return m;
}

}  // namespace

std::vector<double> msdm2_reference_local(const Mesh& s, const Mesh& t, const Msdm2Options& o,
                                          const std::vector<Index>* faces) {
  const BoundingBox box = bounding_box(s);
  const double unit = (box.max - box.min).maxCoeff();
  const Rings rs(s), rt(t);
  const std::size_t n = s.points.size();
  const Spheres spheres(t);
  std::vector<Match> matches;
  for (Index v = 0; v < n; ++v) matches.push_back(match(s, t, spheres, v, faces));
  std::vector<double> local(n, 0.0);
  for (int i = 0; i < o.scales; ++i) {
    const double r = (o.radius_first + o.radius_step * i) * unit, big = o.neighbourhood_factor * r;
    const std::vector<double> c1 = curvature(s, rs, r, unit), ct = curvature(t, rt, r, unit);
    std::vector<double> c2(n);  // the target's curvature at each vertex's match
    for (Index v = 0; v < n; ++v) {
      const Triangle& x = t.triangles[matches[v].face];
      c2[v] = matches[v].weight[0] * ct[x[0]] + matches[v].weight[1] * ct[x[1]] + matches[v].weight[2] * ct[x[2]];
    }
    for (Index c = 0; c < n; ++c) {
      if (rs.around[c].empty()) continue;
      // The samples: (curvature, point) on the sampled mesh and on the target.
      struct Sample {
        double k1, k2;
        Vec3 p1, p2;
      };
      const Vec3 o1 = s.points[c], o2 = matches[c].nearest;
      std::vector<Sample> samples{{c1[c], c2[c], o1, o2}};
      auto edge = [&](Index v, Index w, const Vec3& p, Vec3& e) {
        const double whole = e.norm();
        if (!clip_for_statistics(o1, big, p, e)) return true;
        if (whole > 0) {
          const double x = e.norm() / whole;
          samples.push_back({(1 - x) * c1[v] + x * c1[w], (1 - x) * c2[v] + x * c2[w], p + e,
                             matches[v].nearest + x * (matches[w].nearest - matches[v].nearest)});
        } else {
          samples.push_back({c1[w], c2[w], s.points[w], matches[w].nearest});
        }
        return false;
      };
      walk_outward(s, rs, c, edge, [&](Index w) { samples.push_back({c1[w], c2[w], s.points[w], matches[w].nearest}); });
      const double sigma = big / 2;
      auto weight = [&](const Vec3& a, const Vec3& b) {
        return std::exp(-(a - b).squaredNorm() / (2 * sigma * sigma)) / (sigma * std::sqrt(2 * kPi));
      };
      std::vector<std::array<double, 2>> w(samples.size());  // each sample's weights on both sides
      double sw1 = 0, sw2 = 0, m1 = 0, m2 = 0;
      for (std::size_t j = 0; j < samples.size(); ++j) {
        const Sample& x = samples[j];
        w[j] = {weight(x.p1, o1), weight(x.p2, o2)};
        sw1 += w[j][0], sw2 += w[j][1], m1 += w[j][0] * x.k1, m2 += w[j][1] * x.k2;
      }
      m1 /= sw1, m2 /= sw2;
      double v1 = 0, v2 = 0, cov = 0;
      for (std::size_t j = 0; j < samples.size(); ++j) {
        const Sample& x = samples[j];
        v1 += w[j][0] * (x.k1 - m1) * (x.k1 - m1);
        v2 += w[j][1] * (x.k2 - m2) * (x.k2 - m2);
        cov += w[j][1] * (x.k1 - m1) * (x.k2 - m2);
      }
      const double s1 = std::sqrt(v1 / sw1), s2 = std::sqrt(v2 / sw2);
      cov /= sw1;
      const double f1 = std::abs(m1 - m2) / (std::max(m1, m2) + 1);
      const double f2 = std::abs(s1 - s2) / (std::max(s1, s2) + 1);
      const double f3 = std::abs(s1 * s2 - cov) / (s1 * s2 + 1);
      local[c] += (f1 + f2 + o.structure_weight * f3) / (2 + o.structure_weight);
    }
  }
  for (double& x : local) x /= o.scales;
  return local;
}

}  // namespace tpdm::test
