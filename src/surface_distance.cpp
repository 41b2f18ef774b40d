// Hausdorff and RMS distances between surfaces (Metro, MESH).
#include "tpdm/surface_distance.hpp"

#include <algorithm>
#include <cmath>

#include "tpdm/adjacency.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "closest_point.hpp"
#include "counter_random.hpp"
#include "scaling.hpp"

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

// The samples of sample_surface, from a to b, without holding them, each
// triangle's together: their bounds (the exact distance to b's same
// triangle when the meshes share their connectivity, else to the triangles
// that the corners' own searches found), then one range query around the
// triangle for the triangles of b that may be closer, tested exact. With
// shared connectivity the vertices are samples of their first triangle;
// otherwise they are searched first, one by one. Exact: every bound is the
// distance to a triangle of b, and the range holds every triangle within any
// of the triangle's bounds.
OneSidedDistance one_sided(const Mesh& a, const Mesh& b, const SurfaceIndex& ib, const SamplingOptions& o,
                           bool shared) {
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
  const std::size_t nvc = vertices_alone ? (nv + vertex_chunk - 1) / vertex_chunk : 0;
  const std::size_t nfc = k ? (nf + face_chunk - 1) / face_chunk : 0;
  std::vector<Partial> partial(nvc + nfc);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < nvc; ++c) {
    Partial& p = partial[c];
    for (std::size_t v = c * vertex_chunk; v < std::min(nv, (c + 1) * vertex_chunk); ++v) {
      if (!used[v]) continue;
      const double bound = shared ? (a.points[v] - b.points[v]).norm() * (1 + 1e-9) : INFINITY;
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
#pragma omp for schedule(dynamic, 1)
    for (std::size_t c = 0; c < nfc; ++c) {
      Partial& p = partial[nvc + c];
      const std::size_t end = std::min(nf, (c + 1) * face_chunk);
      for (std::size_t first = c * face_chunk, last; first < end; first = last) {
        // This triangle and the next when they share an edge (a quad, in most
        // meshes' order): their samples, each bounded, and their reach.
        last = first + (first + 1 < end && shares_edge(a.triangles[first], a.triangles[first + 1]) ? 2 : 1);
        std::size_t m = 0;
        Vec3 g = Vec3::Zero();
        for (std::size_t f = first; f < last; ++f) {
          const Triangle& t = a.triangles[f];
          const Vec3 &x = a.points[t[0]], &y = a.points[t[1]], &z = a.points[t[2]];
          const double w = face_sample_weight(x, y, z, k);
          const std::size_t from = m;
          for (std::size_t j = 0; j < k; ++j, ++m)  // sample_surface's points
            points[m] = face_sample(seed, f, k, j, x, y, z), weight[m] = w, owner[m] = static_cast<Index>(f);
          if (!vertices_alone)
            for (Index v : t)
              if (vertex_face[v] == f)  // the vertex's first triangle
                points[m] = a.points[v], weight[m] = 0, owner[m++] = static_cast<Index>(f);
          for (std::size_t j = from; j < m; ++j) {
            const Vec3& q = points[j];
            double d2;
            if (shared) {
              d2 = squared_distance(b, static_cast<Index>(f), q);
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
        double reach = 0;
        for (std::size_t j = 0; j < m; ++j) reach = std::max(reach, (points[j] - g).norm() + std::sqrt(best[j]));
        ib.triangles_near(g, reach * (1 + 1e-9), near);
        // Each candidate's bounding sphere (about its centroid): a lower bound
        // on a point's distance to it, tested for all candidates at once
        // with the point's bound; the exact distance for the few that pass.
        const std::size_t nn = near.size();
        cx.resize(nn), cy.resize(nn), cz.resize(nn), radius.resize(nn), gap.resize(nn);
        for (std::size_t i = 0; i < nn; ++i) {
          const Sphere& q = spheres[near[i]];
          cx[i] = q.centre.x(), cy[i] = q.centre.y(), cz[i] = q.centre.z(), radius[i] = q.radius;
        }
        for (std::size_t j = 0; j < m; ++j) {
          double d2 = best[j], d = std::sqrt(d2);
          const double px = points[j].x(), py = points[j].y(), pz = points[j].z();
          const double *x0 = cx.data(), *y0 = cy.data(), *z0 = cz.data(), *r0 = radius.data();
          double* out = gap.data();
#pragma omp simd
          for (std::size_t i = 0; i < nn; ++i) {
            const double ex = px - x0[i], ey = py - y0[i], ez = pz - z0[i], r = r0[i] + d;
            out[i] = ex * ex + ey * ey + ez * ez - r * r;  // > 0: farther than the bound
          }
          for (std::size_t i = 0; i < nn; ++i) {
            if (gap[i] > 0 || (shared && near[i] == owner[j])) continue;  // its own: the bound already
            const double e2 = squared_distance(b, near[i], points[j]);
            if (e2 < d2) d2 = e2;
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

SurfaceDistance surface_distance(const Mesh& a_in, const Mesh& b_in, const SamplingOptions& o) {
  if (o.samples_per_face < 0) throw Error(ErrorCode::usage, "invalid option: samples per face must be >= 0");
  Mesh ca, cb;
  const Mesh& a = surface_of(a_in, ca);
  const Mesh& b = surface_of(b_in, cb);
  // Far from unit size: on copies scaled by 2^-k (exact), lengths scaled back.
  if (const int k = detail::normalising_exponent(a); k != 0) {
    detail::check_relative_size(b, k);
    SurfaceDistance r = surface_distance(detail::scaled(a, k), detail::scaled(b, k), o);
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
  const bool shared = same_connectivity(a, b);
  {
    const SurfaceIndex ib(b);
    r.ab = one_sided(a, b, ib, o, shared);
  }
  {
    const SurfaceIndex ia(a);
    r.ba = one_sided(b, a, ia, o, shared);
  }
  r.hausdorff = std::max(r.ab.hausdorff, r.ba.hausdorff);
  const double wa = r.ab.weight, wb = r.ba.weight;
  r.rms = wa + wb > 0 ? std::sqrt((wa * r.ab.rms * r.ab.rms + wb * r.ba.rms * r.ba.rms) / (wa + wb)) : 0.0;
  r.mrms = std::max(r.ab.rms, r.ba.rms);
  r.diagonal = bounding_box(a).diagonal();
  return r;
}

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
