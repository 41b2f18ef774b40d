// Hausdorff and RMS distances between surfaces (Metro, MESH).
#include "tpdm/surface_distance.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "tpdm/adjacency.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "clones.hpp"
#include "closest_point.hpp"
#include "counter_random.hpp"
#include "pair_structures.hpp"
#include "scaling.hpp"
#include "visit_order.hpp"

namespace tpdm {

namespace {

// Point j of triangle (x, y, z), the f-th of its mesh, k per triangle:
// uniform in the triangle (the unit square's upper half reflected), from the
// generator's numbers 2 (f k + j) and 2 (f k + j) + 1; seed_hash = splitmix64(seed).
Vec3 face_sample(std::uint64_t seed_hash, std::size_t f, std::size_t k, std::size_t j, const Vec3& x, const Vec3& y,
                 const Vec3& z) {
  double u = detail::uniform01_hashed(seed_hash, 2 * (f * k + j), 0);
  double v = detail::uniform01_hashed(seed_hash, 2 * (f * k + j) + 1, 0);
  if (u + v > 1) u = 1 - u, v = 1 - v;
  return x + u * (y - x) + v * (z - x);
}

// What each of the k points of triangle (x, y, z) weighs: area / k.
double face_sample_weight(const Vec3& x, const Vec3& y, const Vec3& z, std::size_t k) {
  return 0.5 * (y - x).cross(z - x).norm() / static_cast<double>(std::max<std::size_t>(k, 1));
}

}  // namespace

SurfaceSample sample_surface(const Mesh& mesh, const SamplingOptions& o) {
  if (o.samples_per_face < 0) throw Error(ErrorCode::usage, "invalid option: samples per face must be >= 0");
  SurfaceSample s;
  const auto used = referenced_vertices(mesh);
  const std::vector<double> vertex_area = vertex_areas(mesh);
  const std::size_t k = static_cast<std::size_t>(o.samples_per_face);
  s.points.reserve(mesh.points.size() + k * mesh.triangles.size());
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (used[v]) {
      s.points.push_back(mesh.points[v]);
      s.weights.push_back(k == 0 ? vertex_area[v] : 0.0);
    }
  const std::uint64_t seed = detail::splitmix64(o.seed);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
    const double w = face_sample_weight(a, b, c, k);
    for (std::size_t j = 0; j < k; ++j) {
      s.points.push_back(face_sample(seed, f, k, j, a, b, c));
      s.weights.push_back(w);
    }
  }
  return s;
}

OneSidedDistance one_sided_distance(const SurfaceSample& from, const SurfaceIndex& to) {
  const SurfacePoints proj = project_points(to, from.points);
  OneSidedDistance d;
  d.samples = proj.size();
  double sw = 0, s1 = 0, s2 = 0;
  for (std::size_t i = 0; i < proj.size(); ++i) {  // serial: the sums do not depend on threads
    const double x = proj[i].distance;
    d.hausdorff = std::max(d.hausdorff, x);
    sw += from.weights[i];
    s1 += from.weights[i] * x;
    s2 += from.weights[i] * x * x;
  }
  if (sw > 0) {
    d.mean = s1 / sw;
    d.rms = std::sqrt(s2 / sw);
  }
  d.weight = sw;
  return d;
}

namespace {

// Degenerate triangles are not surface (read_mesh drops them, compare too):
// a copy without them when there are any; a mesh left with none is refused.
const Mesh& surface_of(const Mesh& m, Mesh& copy) {
  if (count_degenerate_triangles(m) == 0 && !m.triangles.empty()) return m;
  copy = m;
  drop_degenerate_triangles(copy);
  if (copy.triangles.empty()) throw Error(ErrorCode::bad_input, "cannot measure distances to a mesh without triangles");
  return copy;
}

}  // namespace

namespace {

// Partial sums of one chunk of samples, added in the chunks' order: the
// same bits for any number of threads.
struct Partial {
  double max = 0, weight = 0, sum = 0, squares = 0;
  void add(double w, double d2) {
    const double d = std::sqrt(d2);
    max = std::max(max, d), weight += w, sum += w * d, squares += w * d2;
  }
  void add(const Partial& p) {
    max = std::max(max, p.max), weight += p.weight, sum += p.sum, squares += p.squares;
  }
};

// Whether two triangles share an edge (two corners).
bool shares_edge(const Triangle& s, const Triangle& t) {
  int common = 0;
  for (Index x : s) common += x == t[0] || x == t[1] || x == t[2];
  return common >= 2;
}

double squared_distance(const Mesh& m, Index f, const Vec3& p) {
  const Triangle& t = m.triangles[f];
  std::array<double, 3> bary;
  return detail::closest_point(p, m.points[t[0]], m.points[t[1]], m.points[t[2]], bary);
}

// out[i] > 0 where p lies farther than d from sphere i (centre x0, y0, z0,
// radius r0). Clones for AVX-512, AVX2 and the baseline: the same bits.
TPDM_CLONES
void sphere_gaps(std::size_t n, const double* __restrict x0, const double* __restrict y0, const double* __restrict z0,
                 const double* __restrict r0, double px, double py, double pz, double d, double* __restrict out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double ex = px - x0[i], ey = py - y0[i], ez = pz - z0[i], r = r0[i] + d;
    out[i] = ex * ex + ey * ey + ez * ez - r * r;
  }
}

// A lower bound on the distance from p to a triangle, tighter than its
// bounding sphere for the neighbours of the triangle a sample lies on: with n
// the unit normal and m_k the unit outward normals of the edges in the plane,
// |p - q|^2 >= (n.(p - a))^2 + max(0, max_k m_k.(p - x_k))^2 for every q of
// the triangle. Made for a candidate the first time a sample needs it; a
// triangle far from equilateral (|cross| < 1e-3 of the longest edge squared)
// gets none. A candidate is skipped only when the bound exceeds the sample's
// bound d by far more than both computations' rounding (1e-10 of d and the
// longest edge; the sample is within d + 2 edges of the triangle), so that
// its exact distance could not have been smaller.
class PrismBounds {
 public:
  void reset(std::size_t n) {
    state_.assign(n, 0);
    if (bound_.size() < n) bound_.resize(n);
  }
  // Whether triangle f (candidate i) lies farther than d from p, for sure.
  bool farther(std::size_t i, const Mesh& m, Index f, const Vec3& p, double d) {
    if (state_[i] == 0) state_[i] = make(bound_[i], m, f) ? 1 : 2;
    if (state_[i] == 2) return false;
    const Bound& b = bound_[i];
    const double h = b.n.dot(p - b.x[0]);
    double out = 0;
    for (int k = 0; k < 3; ++k) out = std::max(out, b.m[k].dot(p - b.x[k]));
    const double reach = d + 1e-10 * (d + b.size);  // |p - x_0| <= d + 2 size past the sphere test
    return h * h + out * out > reach * reach;
  }

 private:
  struct Bound {
    Vec3 x[3], n, m[3];
    double size;  // the longest edge
  };
  static bool make(Bound& b, const Mesh& m, Index f) {
    const Triangle& t = m.triangles[f];
    for (int k = 0; k < 3; ++k) b.x[k] = m.points[t[k]];
    const Vec3 cross = (b.x[1] - b.x[0]).cross(b.x[2] - b.x[0]);
    double longest2 = 0;
    for (int k = 0; k < 3; ++k) longest2 = std::max(longest2, (b.x[(k + 1) % 3] - b.x[k]).squaredNorm());
    const double len = cross.norm();
    if (!(len >= 1e-3 * longest2) || !std::isfinite(len)) return false;
    b.n = cross / len;
    for (int k = 0; k < 3; ++k) b.m[k] = (b.x[(k + 1) % 3] - b.x[k]).cross(b.n).normalized();
    b.size = std::sqrt(longest2);
    return true;
  }
  std::vector<std::uint8_t> state_;  // 0: not made yet, 1: made, 2: none
  std::vector<Bound> bound_;
};

// The samples of sample_surface, from a to b, without holding them, each
// triangle's together: their bounds (the exact distance to b's same
// triangle when the meshes share their connectivity, else to the triangles
// that the corners' own searches found), then one range query around the
// triangle for the triangles of b that may be closer, tested exact. With
// shared connectivity the vertices are samples of their first triangle;
// otherwise they are searched first, one by one. Exact: every bound is the
// distance to a triangle of b, and the range holds every triangle within any
// of the triangle's bounds. A sample of a triangle that b has unmoved (same
// connectivity, the same three corners) is at distance 0, not searched.
OneSidedDistance one_sided(const Mesh& a, const Mesh& b, const SurfaceIndex& ib, const SamplingOptions& o,
                           bool shared, std::span<const Index> keys) {
  const std::size_t nv = a.points.size(), nf = a.triangles.size(), k = static_cast<std::size_t>(o.samples_per_face);
  const std::vector<std::uint8_t> used = referenced_vertices(a);
  const std::vector<double> vertex_area = k == 0 ? vertex_areas(a) : std::vector<double>{};  // k > 0: they weigh 0
  const bool vertices_alone = !shared || k == 0;
  const std::uint64_t seed = detail::splitmix64(o.seed);
  // Each vertex's first triangle (shared), or the triangle of b its search found.
  std::vector<Index> vertex_face(nv, kNoVertex);
  if (!vertices_alone)
    for (std::size_t f = nf; f-- > 0;)
      for (Index v : a.triangles[f]) vertex_face[v] = static_cast<Index>(f);
  constexpr std::size_t vertex_chunk = 4096, face_chunk = 1024;
  // Past this many triangles in a pair's range, a search per sample: the
  // spheres and prisms below reject a sliver's candidates (slivers, where the
  // index holds oriented boxes) far less well than well-shaped ones.
  const std::size_t pair_candidates = ib.oriented() ? 256 : 1024;
  constexpr double kFarApart = 64;  // every bound past this many times a pair's spread: a search per sample
  const std::size_t nvc = vertices_alone ? (nv + vertex_chunk - 1) / vertex_chunk : 0;
  const std::size_t nfc = k ? (nf + face_chunk - 1) / face_chunk : 0;
  std::vector<Partial> partial(nvc + nfc);
  // A file's order that is not local (visit_order.hpp): the vertices, and
  // the triangles, visited in space order instead (each sample's distance
  // is its own; only the partial sums' grouping changes).
  const std::vector<Index> vertex_order =
      nvc > 0 && !detail::vertex_order_is_local(a) ? detail::morton_order(a.points) : std::vector<Index>{};
  const std::vector<Index> face_order =
      nfc > 0 && !detail::triangle_order_is_local(a) ? detail::triangle_space_order(a) : std::vector<Index>{};
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < nvc; ++c) {
    Partial& p = partial[c];
    for (std::size_t i = c * vertex_chunk; i < std::min(nv, (c + 1) * vertex_chunk); ++i) {
      const std::size_t v = vertex_order.empty() ? i : vertex_order[i];
      if (!used[v]) continue;
      const double bound = shared ? (a.points[v] - b.points[v]).norm() * (1 + 1e-9) : INFINITY;
      if (bound == 0) {  // b's own vertex: at distance 0, exactly
        p.add(k == 0 ? vertex_area[v] : 0.0, 0.0);
        continue;
      }
      SurfacePoint sp = ib.closest(a.points[v], bound);
      if (!std::isfinite(sp.distance)) sp = ib.closest(a.points[v]);
      vertex_face[v] = sp.face;
      p.add(k == 0 ? vertex_area[v] : 0.0, sp.distance * sp.distance);
    }
  }
  // Each triangle of b's bounding sphere about its centroid.
  struct Sphere {
    Vec3 centre;
    double radius;
  };
  std::vector<Sphere> spheres(k ? b.triangles.size() : 0);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < spheres.size(); ++f) {
    const Triangle& s = b.triangles[f];
    const Vec3 &x0 = b.points[s[0]], &x1 = b.points[s[1]], &x2 = b.points[s[2]];
    const Vec3 c = (x0 + x1 + x2) / 3;
    spheres[f] = {c, std::sqrt(std::max({(x0 - c).squaredNorm(), (x1 - c).squaredNorm(), (x2 - c).squaredNorm()})) *
                         (1 + 1e-12)};
  }
#pragma omp parallel
  {
    std::vector<Index> near;
    std::vector<Vec3> points(2 * (k + 3));
    std::vector<double> best(points.size()), weight(points.size()), cx, cy, cz, radius, gap;
    std::vector<Index> owner(points.size());
    PrismBounds slabs;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t c = 0; c < nfc; ++c) {
      Partial& p = partial[nvc + c];
      const std::size_t end = std::min(nf, (c + 1) * face_chunk);
      Index last_found = kNoFace;  // nearest to the last sample that a search or the range found nearer than its bound
      auto face_at = [&](std::size_t i) { return face_order.empty() ? i : std::size_t(face_order[i]); };
      for (std::size_t first = c * face_chunk, last; first < end; first = last) {
        // This triangle and the next when they share an edge (a quad, in most
        // meshes' order): their samples, each bounded, and their reach.
        last = first +
               (first + 1 < end && shares_edge(a.triangles[face_at(first)], a.triangles[face_at(first + 1)]) ? 2 : 1);
        std::size_t m = 0;
        Vec3 g = Vec3::Zero();
        for (std::size_t i = first; i < last; ++i) {
          const std::size_t f = face_at(i);
          const Triangle& t = a.triangles[f];
          const Vec3 &x = a.points[t[0]], &y = a.points[t[1]], &z = a.points[t[2]];
          // b's same triangle, unmoved: each sample lies on it (distance 0; the
          // search would find its coordinates' rounding, on a sliver more).
          const bool unmoved = shared && x == b.points[t[0]] && y == b.points[t[1]] && z == b.points[t[2]];
          const double w = face_sample_weight(x, y, z, k);
          const std::size_t from = m;
          for (std::size_t j = 0; j < k; ++j, ++m)  // sample_surface's points
            points[m] = face_sample(seed, keys.empty() ? f : keys[f], k, j, x, y, z), weight[m] = w,
            owner[m] = static_cast<Index>(f);
          if (!vertices_alone)
            for (Index v : t)
              if (vertex_face[v] == f)  // the vertex's first triangle
                points[m] = a.points[v], weight[m] = 0, owner[m++] = static_cast<Index>(f);
          for (std::size_t j = from; j < m; ++j) {
            const Vec3& q = points[j];
            double d2;
            if (shared) {
              d2 = unmoved ? 0.0 : squared_distance(b, static_cast<Index>(f), q);
            } else {
              d2 = squared_distance(b, vertex_face[t[0]], q);
              if (vertex_face[t[1]] != vertex_face[t[0]]) d2 = std::min(d2, squared_distance(b, vertex_face[t[1]], q));
              if (vertex_face[t[2]] != vertex_face[t[0]] && vertex_face[t[2]] != vertex_face[t[1]])
                d2 = std::min(d2, squared_distance(b, vertex_face[t[2]], q));
            }
            best[j] = d2;
          }
          g += (x + y + z) / 3;
        }
        g /= static_cast<double>(last - first);
        // Every sample on b already: none is searched (nothing is nearer than 0).
        if (std::all_of(best.begin(), best.begin() + m, [](double x) { return x == 0; })) {
          for (std::size_t j = 0; j < m; ++j) p.add(weight[j], 0.0);
          continue;
        }
        double size2 = 0, reach = 0;  // the samples' squared spread about g, and how far the range must go
        for (std::size_t j = 0; j < m; ++j) size2 = std::max(size2, (points[j] - g).squaredNorm());
        if (last_found != kNoFace && std::any_of(best.begin(), best.begin() + m, [&](double x) { return x > size2; }))
          // Bounds long against the triangles (b moved or shifted as a whole):
          // the triangle nearest to the last sample is most often as near as
          // any, and shortens the range.
          for (std::size_t j = 0; j < m; ++j)
            if (best[j] > 0) best[j] = std::min(best[j], squared_distance(b, last_found, points[j]));
        for (std::size_t j = 0; j < m; ++j) reach = std::max(reach, (points[j] - g).norm() + std::sqrt(best[j]));
        // Every bound past kFarApart times the samples' spread: the range would
        // hold triangles all at about the same distance, which neither the
        // spheres nor the prisms below tell apart.
        const bool far_apart =
            std::all_of(best.begin(), best.begin() + m, [&](double x) { return x > kFarApart * kFarApart * size2; });
        if (!far_apart) ib.triangles_near(g, reach * (1 + 1e-9), near, pair_candidates);
        if (far_apart || near.size() > pair_candidates) {
          // Surfaces far apart (bounds large against the triangles), or a
          // range that holds too many: each sample is searched alone (the
          // same exact minimum), bounded also by the triangle the last one
          // found, most often as near as its own.
          for (std::size_t j = 0; j < m; ++j) {
            double d2 = best[j];
            if (d2 == 0) {
              p.add(weight[j], 0.0);
              continue;
            }
            if (last_found != kNoFace) d2 = std::min(d2, squared_distance(b, last_found, points[j]));
            p.add(weight[j], std::min(d2, ib.closest_squared_distance(points[j], std::sqrt(d2) * (1 + 1e-9), &last_found)));
          }
          continue;
        }
        // Each candidate's bounding sphere (about its centroid), then its
        // prism (PrismBounds): lower bounds on a point's distance to it; the
        // exact distance for the few that pass both.
        const std::size_t nn = near.size();
        cx.resize(nn), cy.resize(nn), cz.resize(nn), radius.resize(nn), gap.resize(nn);
        slabs.reset(nn);
        for (std::size_t i = 0; i < nn; ++i) {
          const Sphere& q = spheres[near[i]];
          cx[i] = q.centre.x(), cy[i] = q.centre.y(), cz[i] = q.centre.z(), radius[i] = q.radius;
        }
        for (std::size_t j = 0; j < m; ++j) {
          double d2 = best[j], d = std::sqrt(d2);
          if (d2 == 0) {
            p.add(weight[j], 0.0);
            continue;
          }
          sphere_gaps(nn, cx.data(), cy.data(), cz.data(), radius.data(), points[j].x(), points[j].y(), points[j].z(),
                      d, gap.data());
          for (std::size_t i = 0; i < nn; ++i) {
            if (gap[i] > 0 || (shared && near[i] == owner[j])) continue;  // its own: the bound already
            if (slabs.farther(i, b, near[i], points[j], d)) continue;
            const double e2 = squared_distance(b, near[i], points[j]);
            if (e2 < d2) d2 = e2, d = std::sqrt(d2), last_found = near[i];
          }
          p.add(weight[j], d2);
        }
      }
    }
  }
  Partial total;
  for (const Partial& p : partial) total.add(p);
  OneSidedDistance d;
  d.samples = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1)) + k * nf;
  d.hausdorff = total.max;
  if (total.weight > 0) {
    d.mean = total.sum / total.weight;
    d.rms = std::sqrt(total.squares / total.weight);
  }
  d.weight = total.weight;
  return d;
}

}  // namespace

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SamplingOptions& o) {
  return detail::surface_distance(a, b, o, nullptr);
}

namespace detail {

namespace {

// surface_distance with the triangles' sample keys (triangle_keys).
SurfaceDistance keyed_distance(const Mesh& a_in, const Mesh& b_in, const SamplingOptions& o,
                               PairStructures* structures, std::span<const Index> keys_a,
                               std::span<const Index> keys_b) {
  if (o.samples_per_face < 0) throw Error(ErrorCode::usage, "invalid option: samples per face must be >= 0");
  Mesh ca, cb;
  const Mesh& a = surface_of(a_in, ca);
  const Mesh& b = surface_of(b_in, cb);
  // Keys are of the triangles as given; a mesh that loses its degenerate ones is not given keys.
  if ((!keys_a.empty() && keys_a.size() != a.triangles.size()) || (!keys_b.empty() && keys_b.size() != b.triangles.size()))
    throw Error(ErrorCode::internal, "surface distance: sample keys do not match the triangles");
  // Far from unit size: on copies scaled by 2^-k (exact), lengths scaled back.
  if (const int k = detail::normalising_exponent(a); k != 0) {
    detail::check_relative_size(b, k);
    SurfaceDistance r = keyed_distance(scaled(a, k), scaled(b, k), o, nullptr, keys_a, keys_b);
    for (OneSidedDistance* d : {&r.ab, &r.ba}) {
      d->hausdorff = std::ldexp(d->hausdorff, k);
      d->rms = std::ldexp(d->rms, k);
      d->mean = std::ldexp(d->mean, k);
      d->weight = std::ldexp(d->weight, 2 * k);
    }
    for (double* x : {&r.hausdorff, &r.rms, &r.mrms, &r.diagonal}) *x = std::ldexp(*x, k);
    return r;
  }
  SurfaceDistance r;
  const bool same = same_connectivity(a, b);
  // Each index from the pair's structures, else built for its side alone
  // (one at a time: they are the largest arrays).
  auto side = [&](const Mesh& from, const Mesh& to, std::span<const Index> keys) {
    const SurfaceIndex* given = structures ? structures->index(to) : nullptr;
    std::optional<SurfaceIndex> own;
    return one_sided(from, to, given ? *given : own.emplace(to), o, same, keys);
  };
  r.ab = side(a, b, keys_a);
  r.ba = side(b, a, keys_b);
  r.hausdorff = std::max(r.ab.hausdorff, r.ba.hausdorff);
  const double wa = r.ab.weight, wb = r.ba.weight;
  r.rms = wa + wb > 0 ? std::sqrt((wa * r.ab.rms * r.ab.rms + wb * r.ba.rms * r.ba.rms) / (wa + wb)) : 0.0;
  r.mrms = std::max(r.ab.rms, r.ba.rms);
  r.diagonal = bounding_box(a).diagonal();
  return r;
}

}  // namespace

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SamplingOptions& o, PairStructures* structures) {
  return structures ? keyed_distance(a, b, o, structures, structures->triangle_keys(a), structures->triangle_keys(b))
                    : keyed_distance(a, b, o, nullptr, {}, {});
}

}  // namespace detail

std::vector<double> vertex_distances(const Mesh& from, const Mesh& to_in) {
  Mesh copy;
  const Mesh& to = surface_of(to_in, copy);
  if (const int k = detail::normalising_exponent(from); k != 0) {
    detail::check_relative_size(to, k);
    std::vector<double> d = vertex_distances(detail::scaled(from, k), detail::scaled(to, k));
    for (double& x : d) x = std::ldexp(x, k);
    return d;
  }
  const SurfaceIndex index(to);
  const std::vector<std::uint8_t> used = referenced_vertices(from);
  const SurfacePoints p = project_points(index, from.points, used);
  std::vector<double> d(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) d[i] = used[i] && std::isfinite(p[i].distance) ? p[i].distance : 0.0;
  return d;
}

}  // namespace tpdm
