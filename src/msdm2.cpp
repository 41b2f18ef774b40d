// MSDM2 over its scales, pooled (Lavoue 2011, eq. 8 to 10; MEPP2's
// process_msdm2_multires), in one direction and in both.
#include "tpdm/msdm2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "ball_share.hpp"
#include "msdm2_stages.hpp"
#include "ordered_sum.hpp"
#include "pair_structures.hpp"
#include "unchanged_balls.hpp"
#include "tpdm/error.hpp"

namespace tpdm {

void validate(const Msdm2Options& o) {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw Error(ErrorCode::usage, std::string("invalid option: ") + what);
  };
  check(o.scales >= 1 && o.scales <= 100, "MSDM2 scales must be 1 to 100");
  check(std::isfinite(o.radius_first) && o.radius_first > 0 && o.radius_first <= 1, "MSDM2 first radius must be in (0, 1]");
  check(std::isfinite(o.radius_step) && o.radius_step >= 0 && o.radius_step <= 1, "MSDM2 radius step must be in [0, 1]");
  check(std::isfinite(o.neighbourhood_factor) && o.neighbourhood_factor > 0 && o.neighbourhood_factor <= 100,
        "MSDM2 neighbourhood factor must be in (0, 100]");
  check(std::isfinite(o.structure_weight) && o.structure_weight >= 0, "MSDM2 structure weight must be >= 0");
  check(std::isfinite(o.pooling_exponent) && o.pooling_exponent >= 1, "MSDM2 pooling exponent must be >= 1");
}

namespace {

double largest_side(const Mesh& m) {
  const BoundingBox b = bounding_box(m);
  return (b.max - b.min).maxCoeff();
}

// What a mesh needs, computed once: its connectivity and triangle index
// (from the pair's structures, shared with the other mesh and the other
// metrics), and its curvatures at each set of radii asked for.
struct Prepared {
  const Mesh& mesh;
  detail::PairStructures& structures;
  std::vector<std::uint8_t> used;
  using Radii = std::pair<std::vector<double>, double>;  // the radii and the unit
  std::map<Radii, std::vector<std::vector<double>>> curvature;
  Prepared(const Mesh& m, detail::PairStructures& s) : mesh(m), structures(s), used(referenced_vertices(m)) {}
  const Adjacency& adjacency() { return *structures.adjacency(mesh); }
  const SurfaceIndex& index() { return *structures.index(mesh); }  // only a direction's target needs it
  // known and unchanged: as msdm2_curvature's (the other mesh's values where the balls are the same).
  const std::vector<std::vector<double>>& curvature_at(const std::vector<double>& radii, double unit,
                                                       const std::vector<std::vector<double>>* known = nullptr,
                                                       std::span<const std::uint8_t> unchanged = {}) {
    auto it = curvature.find({radii, unit});
    if (it == curvature.end())
      it = curvature
               .emplace(Radii{radii, unit}, detail::msdm2_curvature(mesh, adjacency(), radii, unit, known, unchanged))
               .first;
    return it->second;
  }
  bool has_curvature_at(const std::vector<double>& radii, double unit) const {
    return curvature.count({radii, unit}) > 0;
  }
};

// The radii of the sampled mesh's scales: the curvature's, and the statistics' (neighbourhoods).
struct Scales {
  double largest_side;
  std::vector<double> curvature_radii, radii;
};

Scales scales_of(const Mesh& mesh, const Msdm2Options& o) {
  Scales r;
  r.largest_side = largest_side(mesh);
  if (!(r.largest_side > 0)) throw Error(ErrorCode::bad_input, "MSDM2: the mesh is flat along every axis (no extent)");
  for (int i = 0; i < o.scales; ++i) {
    r.curvature_radii.push_back((o.radius_first + o.radius_step * i) * r.largest_side);
    r.radii.push_back(o.neighbourhood_factor * r.curvature_radii.back());
  }
  return r;
}

// Neighbourhoods that hold most of the sampled mesh: a warning, or an error
// before any work where their walks would take hours (ball_share.hpp).
std::string check_neighbourhoods(Prepared& s, const Msdm2Options& o, const char* which) {
  return detail::check_ball_share(s.mesh, s.adjacency(), scales_of(s.mesh, o).radii.back(),
                                  std::string("MSDM2: a neighbourhood of the ") + which + " mesh",
                                  "leave out what lies far from the rest, or take a smaller --msdm2-radius");
}

Msdm2Direction direction(Prepared& s, Prepared& t, const Msdm2Options& o) {
  const std::size_t n = s.mesh.points.size();
  Msdm2Direction d;
  const Scales scales = scales_of(s.mesh, o);
  d.largest_side = scales.largest_side;
  const std::vector<double>&curvature_radii = scales.curvature_radii, &radii = scales.radii;
  const detail::Msdm2Match match = detail::msdm2_match(s.mesh, t.mesh, t.index(), o.barycentric, &t.adjacency());
  d.local.assign(n, 0.0);
  // Of the same triangles, a ball that no moved vertex reaches is the same
  // on both meshes (src/unchanged_balls.hpp): the sampled mesh takes the
  // target's curvature there.
  const detail::MovedVertices moved = s.structures.same_triangles()
                                          ? detail::moved_vertices(s.mesh, s.adjacency(), t.mesh)
                                          : detail::MovedVertices{};
  const auto& ct = t.curvature_at(curvature_radii, d.largest_side);
  const std::vector<std::uint8_t> same_balls =
      s.has_curvature_at(curvature_radii, d.largest_side)
          ? std::vector<std::uint8_t>{}
          : detail::unchanged_balls(s.mesh, moved, curvature_radii.back());
  const auto& cs = s.curvature_at(curvature_radii, d.largest_side, &ct, same_balls);
  // Per vertex: its curvature at each scale, then the target's at its match,
  // interpolated over the matched triangle.
  const std::size_t stride = 2 * static_cast<std::size_t>(o.scales);
  std::vector<double> values(n * stride);
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v) {
    const Triangle& f = t.mesh.triangles[match.face[v]];
    const auto& w = match.weight[v];
    for (int i = 0; i < o.scales; ++i) {
      values[v * stride + i] = cs[i][v];
      values[v * stride + o.scales + i] = w[0] * ct[i][f[0]] + w[1] * ct[i][f[1]] + w[2] * ct[i][f[2]];
    }
  }
  // A centre whose neighbourhood and its samples' curvature balls no moved
  // vertex reaches compares identical samples (each vertex matched to
  // itself): its score is 0, not computed (docs/metrics.md, MSDM2, "Speed").
  std::vector<std::uint8_t> centres = s.used;
  const double reach = radii.back() + curvature_radii.back() + moved.longest_edge;
  const std::vector<std::uint8_t> quiet = detail::unchanged_balls(s.mesh, moved, reach);
  for (std::size_t v = 0; v < quiet.size(); ++v) centres[v] &= !quiet[v];
  detail::msdm2_add_scales(s.mesh, s.adjacency(), centres, values, match, radii, o.structure_weight, d.local);
  for (double& x : d.local) x /= o.scales;
  const double p = o.pooling_exponent;
  const std::size_t count = ordered_sum(n, std::size_t{0}, [&](std::size_t& c, std::size_t v) { c += s.used[v]; });
  const double sum = ordered_sum(n, 0.0, [&](double& a, std::size_t v) {
    if (s.used[v]) a += std::pow(d.local[v], p);
  });
  d.msdm2 = count ? std::pow(sum / double(count), 1 / p) : 0.0;
  return d;
}

void check_meshes(const Mesh& a, const Mesh& b) {
  for (const Mesh* m : {&a, &b})
    if (m->triangles.empty()) throw Error(ErrorCode::bad_input, "MSDM2: a mesh has no triangle");
}

}  // namespace

Msdm2Direction msdm2_direction(const Mesh& sampled, const Mesh& target, const Msdm2Options& o) {
  validate(o);
  check_meshes(sampled, target);
  detail::PairStructures structures(sampled, target);
  Prepared s(sampled, structures), t(target, structures);
  const std::string warning = check_neighbourhoods(s, o, "sampled");
  Msdm2Direction d = direction(s, t, o);
  if (!warning.empty()) d.warnings.push_back(warning);
  return d;
}

Msdm2Result msdm2(const Mesh& reference, const Mesh& distorted, const Msdm2Options& o) {
  return detail::msdm2(reference, distorted, o, nullptr);
}

namespace detail {

Msdm2Result msdm2(const Mesh& reference, const Mesh& distorted, const Msdm2Options& o, PairStructures* shared) {
  validate(o);
  check_meshes(reference, distorted);
  std::unique_ptr<PairStructures> own;
  if (!shared || !shared->holds(reference) || !shared->holds(distorted))
    own = std::make_unique<PairStructures>(reference, distorted), shared = own.get();
  Prepared r(reference, *shared), d(distorted, *shared);
  Msdm2Result out;
  for (const std::string& w : {check_neighbourhoods(d, o, "distorted"),
                               o.both_directions ? check_neighbourhoods(r, o, "reference") : std::string()})
    if (!w.empty()) out.warnings.push_back(w);
  Msdm2Direction forward = direction(d, r, o);
  out.msdm2 = forward.msdm2;
  out.local = std::move(forward.local);
  if (!o.both_directions) {
    out.reverse = out.symmetric = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  Msdm2Direction back = direction(r, d, o);
  out.reverse = back.msdm2;
  out.symmetric = (forward.msdm2 + back.msdm2) / 2;
  out.local_reverse = std::move(back.local);
  return out;
}

}  // namespace detail

}  // namespace tpdm
