// Hausdorff and RMS distances between surfaces (Metro, MESH).
#include "tpdm/surface_distance.hpp"

#include <algorithm>
#include <cmath>

#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "scaling.hpp"

namespace tpdm {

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
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
    const double w = 0.5 * (b - a).cross(c - a).norm() / static_cast<double>(std::max<std::size_t>(k, 1));
    for (std::size_t j = 0; j < k; ++j) {
      // Uniform in the triangle: reflect the unit square's upper half.
      double u = uniform01(o.seed, 2 * (f * k + j), 0), v = uniform01(o.seed, 2 * (f * k + j) + 1, 0);
      if (u + v > 1) {
        u = 1 - u;
        v = 1 - v;
      }
      s.points.push_back(a + u * (b - a) + v * (c - a));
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

SurfaceDistance surface_distance(const Mesh& a_in, const Mesh& b_in, const SamplingOptions& o) {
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
    }
    for (double* x : {&r.hausdorff, &r.rms, &r.mrms, &r.diagonal}) *x = std::ldexp(*x, k);
    return r;
  }
  SurfaceDistance r;
  const SurfaceSample sa = sample_surface(a, o), sb = sample_surface(b, o);
  {
    const SurfaceIndex ib(b);
    r.ab = one_sided_distance(sa, ib);
  }
  {
    const SurfaceIndex ia(a);
    r.ba = one_sided_distance(sb, ia);
  }
  r.hausdorff = std::max(r.ab.hausdorff, r.ba.hausdorff);
  double wa = 0, wb = 0;
  for (double w : sa.weights) wa += w;
  for (double w : sb.weights) wb += w;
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
