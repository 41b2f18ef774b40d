// The TPDM pipeline of Fig. 4, stage by stage.
#include "tpdm/compare.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include "tpdm/adjacency.hpp"
#include "tpdm/components.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/error.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/pooling.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/roughness.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/tensor_distance.hpp"
#include "ball_share.hpp"
#include "counted.hpp"
#include "scaling.hpp"
#include "unchanged_balls.hpp"

namespace tpdm {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(ErrorCode::usage, "invalid option: " + what);
}

std::string edge_warning(const char* which, const Adjacency& adj) {
  const EdgeCounts c = count_edges(adj);
  if (c.non_manifold == 0 && c.inconsistent == 0) return {};
  return std::string(which) + " mesh: " + detail::counted(c.non_manifold, "non-manifold edge", "non-manifold edges") +
         " and " + detail::counted(c.inconsistent, "edge", "edges") +
         " between triangles of opposite orientation carry no dihedral angle";
}

}  // namespace

void validate(const CompareOptions& o) {
  auto in = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  require(in(o.radius_ratio, 0, 0.25) && o.radius_ratio > 0, "radius ratio must be in (0, 0.25]");
  require(in(o.epsilon_ratio, 0, 100), "epsilon ratio must be in [0, 100]");
  require(in(o.anisotropy_threshold, 0, 1), "anisotropy threshold must be in [0, 1]");
  require(in(o.weight_min, 0, 1e6) && in(o.weight_max, o.weight_min, 1e6),
          "weights need 0 <= weight min <= weight max <= 1e6");
  require(in(o.low_percentile, 0, 100) && in(o.high_percentile, 0, 100) && o.low_percentile < o.high_percentile,
          "roughness percentiles need 0 <= low < high <= 100");
  require(in(o.minkowski_p, 1, 100), "Minkowski exponent must be in [1, 100]");
  require(in(o.score_a, -1e6, 1e6) && in(o.score_b, -1e6, 1e6), "score parameters must be finite, within +-1e6");
  require(in(o.local_percentile, 0, 100), "local percentile must be in [0, 100]");
}

std::string alignment_warning(const Mesh& reference, const Mesh& distorted) {
  const BoundingBox a = bounding_box(reference);
  const BoundingBox b = bounding_box(distorted);
  const double da = a.diagonal(), db = b.diagonal();
  const double offset = (a.center() - b.center()).norm();
  const bool far = offset > 0.25 * std::max(da, db);
  const bool sized = db < 0.5 * da || db > 2.0 * da;
  if (!far && !sized) return {};
  std::ostringstream s;
  s << "the meshes do not look aligned (bounding-box centres " << offset << " apart, diagonals " << da
    << " and " << db << "): the vertex matching, and so TPDM, is then meaningless";
  return s.str();
}

namespace {

// Meshes made in memory (quantization, for one) may hold degenerate
// triangles, which read_mesh would have dropped: drop them the same way, on
// a copy only when there are any.
const Mesh& cleaned(const Mesh& in, Mesh& copy, const char* which, std::vector<std::string>& warnings) {
  const std::size_t n = count_degenerate_triangles(in);
  if (n == 0) return in;
  copy = in;
  drop_degenerate_triangles(copy);
  warnings.push_back(std::string(which) + " mesh: ignoring " +
                     detail::counted(n, "degenerate triangle", "degenerate triangles") + " (repeated vertex or zero area)");
  return copy;
}

constexpr int kStages = 7;

// Sec. 3.1: projection of the (used) reference vertices onto the distorted surface.
// `index`: of the distorted mesh's triangles, or nullptr (built here);
// `dist_adj`: the distorted mesh's connectivity.
SurfacePoints match_vertices(const Mesh& reference, std::span<const std::uint8_t> used,
                             const Mesh& distorted, const Adjacency& dist_adj, const SurfaceIndex* index);

// `seconds`: the stages already timed (the reference's, the connectivity,
// the matching when `matches` holds it already); `index` as match_vertices'.
CompareResult compare_distorted(const PreparedReference& prepared, const Mesh& distorted, const Adjacency& dist_adj,
                         const std::vector<std::string>& cleaning, const StageSeconds& seconds,
                         Clock::time_point start, SurfacePoints matches, const SurfaceIndex* index);

// What to change where the balls would hold most of a mesh (check_ball_share).
constexpr const char* kSmallerBalls = "leave out what lies far from the rest, or take a smaller --radius-ratio";

void report(const CompareOptions& o, const char* name, int index) {
  if (o.progress) o.progress(name, index, kStages);
}

}  // namespace

PreparedReference::PreparedReference(const Mesh& reference, const CompareOptions& options) : options(options) {
  validate(options);
  const Mesh* m = &reference;
  if (options.weld) {
    WeldedMesh w = weld_vertices(reference);
    welded_ = std::move(w.mesh);
    weld_map = std::move(w.map);
    welded = w.merged;
    m = &welded_;
  }
  // Far from unit size: computed on a copy scaled by a power of two (exact).
  scale_exponent = detail::normalising_exponent(*m);
  if (scale_exponent != 0) {
    scaled_ = detail::scaled(*m, scale_exponent);
    m = &scaled_;
  }
  source_ = &cleaned(*m, cleaned_, "reference", warnings);
  if (source_->triangles.empty()) throw Error(ErrorCode::bad_input, "cannot compare an empty mesh");
  report(options, "connectivity", 0);
  const auto t = Clock::now();
  adjacency = build_adjacency(*source_);
  seconds.adjacency = since(t);
  finish();
}

PreparedReference::PreparedReference(const Mesh& clean_reference, Adjacency adjacency_in, const CompareOptions& options)
    : options(options), adjacency(std::move(adjacency_in)), source_(&clean_reference) {
  validate(options);
  finish();
}

// Everything of the reference after its connectivity.
void PreparedReference::finish() {
  const Mesh& reference = *source_;
  const CompareOptions& o = options;
  if (auto w = edge_warning("reference", adjacency); !w.empty()) warnings.push_back(w);
  used = referenced_vertices(reference);

  // Eq. 1, with the radius of the reference (Sec. 3.2).
  radius = o.radius_ratio * box_diagonal(reference, o.box);
  if (auto w = detail::check_ball_share(reference, adjacency, radius, "reference mesh: a curvature ball",
                                        kSmallerBalls);
      !w.empty())
    warnings.push_back(w);
  report(o, "curvature of the reference", 2);
  auto t = Clock::now();
  field = curvature_tensors(reference, adjacency, radius, CurvatureOptions{o.compensate_borders});
  seconds.curvature_reference = since(t);

  // eps: a fraction of the average mean curvature of the reference (eq. 3, 5).
  epsilon = o.epsilon_ratio * average_mean_curvature(field, used);
  std::size_t ballsum = 0, nused = 0;
  const std::size_t nv = reference.points.size();
#pragma omp parallel for schedule(static) reduction(+ : ballsum, nused)
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) {
      ballsum += field.ball_size[v];
      ++nused;
    }
  mean_ball_vertices = static_cast<double>(ballsum) / static_cast<double>(nused);

  // Sec. 3.3: masking weights on the reference.
  report(o, "roughness", 3);
  t = Clock::now();
  RoughnessOptions ro;
  ro.epsilon = epsilon;
  ro.anisotropy_threshold = o.anisotropy_threshold;
  ro.weight_min = o.weight_min;
  ro.weight_max = o.weight_max;
  ro.low_percentile = o.low_percentile;
  ro.high_percentile = o.high_percentile;
  RoughnessWeights rw = roughness_weights(reference, adjacency, field, ro);
  weight = rw.weight();
  if (o.details) {
    rw_gamma = std::move(rw.rw_gamma);
    rw_kappa = std::move(rw.rw_kappa);
  }
  seconds.roughness = since(t);

  // Sec. 4.1: vertices that a self-comparison already projects onto another
  // component (none when there is one component).
  if (o.fix_components && component_count(adjacency, used) > 1) {
    report(o, "touching components", 4);
    t = Clock::now();
    const SurfaceIndex self(reference);
    const SurfacePoints self_matches = project_points(self, reference.points, used, 0.0);
    const std::vector<double> self_ltpdm =
        local_perceptual_distances(reference, field, field, self_matches, weight, epsilon, used);
    misprojected = misprojected_vertices(self_ltpdm);
    seconds.components = since(t);
  }
  vertex_area = vertex_areas(reference, adjacency);
}

namespace {

// A result in the input's terms: lengths scaled back by 2^k (the meshes
// were scaled by 2^-k), per-vertex arrays through the weld map (when welded).
CompareResult to_input(CompareResult r, int k, const std::vector<Index>& weld_map) {
  if (k != 0) {
    r.radius = std::ldexp(r.radius, k);
    r.epsilon = std::ldexp(r.epsilon, -k);
    for (double& x : r.distance) x = std::ldexp(x, k);
  }
  if (!weld_map.empty()) {
    for (std::vector<double>* a : {&r.ltpdm, &r.ltd, &r.rw_gamma, &r.rw_kappa, &r.distance}) {
      if (a->empty()) continue;
      std::vector<double> out(weld_map.size());
      for (std::size_t v = 0; v < weld_map.size(); ++v) out[v] = (*a)[weld_map[v]];
      a->swap(out);
    }
  }
  return r;
}

}  // namespace

CompareResult compare(const PreparedReference& prepared, const Mesh& distorted_in, const SurfaceIndex* distorted_index) {
  const int k = prepared.scale_exponent;
  const Mesh* input = &distorted_in;
  WeldedMesh welded;
  if (prepared.options.weld) {
    welded = weld_vertices(distorted_in);
    input = &welded.mesh;
  }
  detail::check_relative_size(*input, k);
  Mesh scaled_distorted;
  if (k != 0) scaled_distorted = detail::scaled(*input, k);
  const Mesh& distorted = k != 0 ? scaled_distorted : *input;
  const auto start = Clock::now();
  std::vector<std::string> cleaning;
  Mesh copy;
  const Mesh& dist = cleaned(distorted, copy, "distorted", cleaning);
  if (dist.triangles.empty()) throw Error(ErrorCode::bad_input, "cannot compare an empty mesh");
  const SurfaceIndex* index = &dist == &distorted_in ? distorted_index : nullptr;  // of the mesh as given
  // Only the stages run by this call: the reference's were timed when it was prepared.
  StageSeconds seconds;
  CompareResult r;
  if (same_connectivity(prepared.mesh(), dist)) {
    r = compare_distorted(prepared, dist, prepared.adjacency, cleaning, seconds, start, {}, index);
  } else {
    const auto t = Clock::now();
    const Adjacency adj = build_adjacency(dist);
    seconds.adjacency = since(t);
    r = compare_distorted(prepared, dist, adj, cleaning, seconds, start, {}, index);
  }
  r.welded_reference = prepared.welded;
  r.welded_distorted = welded.merged;
  return to_input(std::move(r), k, prepared.weld_map);
}

CompareResult compare(const Mesh& reference_in, const Mesh& distorted_in, const CompareOptions& o,
                      const SurfaceIndex* distorted_index) {
  validate(o);
  if (o.weld) {  // both welded, then the per-vertex values back on the input's vertices
    const WeldedMesh a = weld_vertices(reference_in), b = weld_vertices(distorted_in);
    CompareOptions plain = o;
    plain.weld = false;
    CompareResult r = to_input(compare(a.mesh, b.mesh, plain), 0, a.map);
    r.welded_reference = a.merged;
    r.welded_distorted = b.merged;
    return r;
  }
  // Far from unit size: the pair is computed scaled by a power of two (exact).
  const int k = detail::normalising_exponent(reference_in);
  detail::check_relative_size(distorted_in, k);
  if (k != 0) return to_input(compare(detail::scaled(reference_in, k), detail::scaled(distorted_in, k), o), k, {});
  const auto start = Clock::now();
  std::vector<std::string> cleaning;
  Mesh ref_copy, dist_copy;
  const Mesh& reference = cleaned(reference_in, ref_copy, "reference", cleaning);
  const Mesh& distorted = cleaned(distorted_in, dist_copy, "distorted", cleaning);
  if (reference.triangles.empty() || distorted.triangles.empty())
    throw Error(ErrorCode::bad_input, "cannot compare an empty mesh");
  report(o, "connectivity", 0);
  const auto t = Clock::now();
  // One adjacency for both when the connectivity is the same, else one after
  // the other (each build uses every thread).
  const bool shared = same_connectivity(reference, distorted);
  Adjacency ref_adj = build_adjacency(reference), dist_adj;
  if (!shared) dist_adj = build_adjacency(distorted);
  const double adjacency_seconds = since(t);
  // Balls that hold most of either mesh, where their walks would take hours:
  // refused before the matching (ball_share.hpp; the warnings come later).
  const double radius = o.radius_ratio * box_diagonal(reference, o.box);
  detail::check_ball_share(reference, ref_adj, radius, "reference mesh: a curvature ball", kSmallerBalls);
  detail::check_ball_share(distorted, shared ? ref_adj : dist_adj, radius, "distorted mesh: a curvature ball",
                           kSmallerBalls);
  // The matching first, while little else is held: its search index is the
  // largest of the temporary arrays (~230 MB at 2M triangles).
  report(o, "matching", 1);
  const auto tm = Clock::now();
  SurfacePoints matches = match_vertices(reference, referenced_vertices(reference), distorted,
                                         shared ? ref_adj : dist_adj,
                                         &distorted == &distorted_in ? distorted_index : nullptr);
  const double matching_seconds = since(tm);
  const PreparedReference prepared(reference, std::move(ref_adj), o);
  StageSeconds seconds = prepared.seconds;
  seconds.adjacency = adjacency_seconds;
  seconds.matching = matching_seconds;
  return compare_distorted(prepared, distorted, shared ? prepared.adjacency : dist_adj, cleaning, seconds, start,
                           std::move(matches), nullptr);
}

namespace {

SurfacePoints match_vertices(const Mesh& reference, std::span<const std::uint8_t> used,
                             const Mesh& distorted, const Adjacency& dist_adj, const SurfaceIndex* given) {
  std::optional<SurfaceIndex> own;
  const SurfaceIndex& index = given ? *given : own.emplace(distorted);
  // The distorted vertex of the same index, when there is one, bounds the
  // distance (often tightly: most distortions keep the connectivity).
  const std::vector<std::uint8_t> dist_used = referenced_vertices(distorted);
  const std::size_t n = reference.points.size(), shared = std::min(n, distorted.points.size());
  FirstTouchVector<double> bound(n);
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v)
    bound[v] = v < shared && dist_used[v] ? (reference.points[v] - distorted.points[v]).norm()
                                          : std::numeric_limits<double>::infinity();
  // A tie goes to the distorted vertex of the same index's triangles: an
  // identical copy gives 0, also with coincident vertices. A vertex left
  // where it was is matched among its own triangles, without a search.
  return project_points(index, reference.points, used, bound, /*prefer_same_index=*/true, &dist_adj);
}

// The distorted mesh's side, with its connectivity; `matches` empty: not made yet.
CompareResult compare_distorted(const PreparedReference& prepared, const Mesh& distorted, const Adjacency& dist_adj,
                         const std::vector<std::string>& cleaning, const StageSeconds& seconds,
                         Clock::time_point start, SurfacePoints matches, const SurfaceIndex* index) {
  const Mesh& reference = prepared.mesh();
  const CompareOptions& o = prepared.options;
  CompareResult res;
  res.warnings = cleaning;
  res.warnings.insert(res.warnings.end(), prepared.warnings.begin(), prepared.warnings.end());
  if (auto w = alignment_warning(reference, distorted); !w.empty()) res.warnings.push_back(w);
  if (auto w = edge_warning("distorted", dist_adj); !w.empty()) res.warnings.push_back(w);
  if (auto w = detail::check_ball_share(distorted, dist_adj, prepared.radius, "distorted mesh: a curvature ball",
                                        kSmallerBalls);
      !w.empty())
    res.warnings.push_back(w);
  res.seconds = seconds;
  res.radius = prepared.radius;
  res.epsilon = prepared.epsilon;
  res.mean_ball_vertices = prepared.mean_ball_vertices;

  // Sec. 3.1, before the curvature: the search index is then freed before
  // the distorted field is made.
  auto t = Clock::now();
  if (matches.empty()) {
    report(o, "matching", 5);  // after the prepared reference: the distorted side's stage
    matches = match_vertices(reference, prepared.used, distorted, dist_adj, index);
    res.seconds.matching = since(t);
  }

  // Eq. 1 on the distorted mesh, with the radius of the reference (Sec. 3.2);
  // of the same triangles, its balls that no moved vertex reaches are the
  // reference's (src/unchanged_balls.hpp).
  report(o, "curvature of the distorted mesh", 5);
  t = Clock::now();
  const CurvatureOptions curvature_options{o.compensate_borders};
  const std::vector<std::uint8_t> unchanged =
      &dist_adj == &prepared.adjacency
          ? detail::unchanged_balls(reference, prepared.adjacency, distorted, prepared.radius)
          : std::vector<std::uint8_t>{};
  const CurvatureField dist_field =
      unchanged.empty()
          ? curvature_tensors(distorted, dist_adj, prepared.radius, curvature_options)
          : detail::curvature_tensors(distorted, dist_adj, prepared.radius, curvature_options, prepared.field,
                                      unchanged);
  res.seconds.curvature_distorted = since(t);

  // Eq. 2-4.
  t = Clock::now();
  res.ltpdm = local_perceptual_distances(distorted, prepared.field, dist_field, matches, prepared.weight,
                                         prepared.epsilon, prepared.used, o.details ? &res.ltd : nullptr);
  if (o.details) {
    res.rw_gamma = prepared.rw_gamma;
    res.rw_kappa = prepared.rw_kappa;
    res.distance.resize(matches.size());
    for (std::size_t i = 0; i < matches.size(); ++i)
      res.distance[i] = std::isfinite(matches[i].distance) ? matches[i].distance : 0.0;
  }
  res.seconds.distance = since(t);

  // Sec. 4.1: the vertices the self-comparison found take their neighbours' median.
  if (!prepared.misprojected.empty()) {
    res.misprojected = static_cast<std::size_t>(
        std::accumulate(prepared.misprojected.begin(), prepared.misprojected.end(), std::size_t{0}));
    if (res.misprojected > 0) {
      res.ltpdm = median_fill(res.ltpdm, prepared.misprojected, prepared.adjacency);
      if (!res.ltd.empty()) res.ltd = median_fill(res.ltd, prepared.misprojected, prepared.adjacency);
    }
  }

  // Eq. 6 and 7.
  report(o, "pooling", 6);
  t = Clock::now();
  res.tpdm = minkowski_pooling(res.ltpdm, prepared.vertex_area, o.minkowski_p);
  res.score = psychometric_score(res.tpdm, o.score_a, o.score_b);
  res.ltpdm_p95 = percentile(res.ltpdm, o.local_percentile, prepared.used);
  double top = 0;
  const std::size_t nl = res.ltpdm.size();
#pragma omp parallel for schedule(static) reduction(max : top)
  for (std::size_t i = 0; i < nl; ++i) top = std::max(top, res.ltpdm[i]);
  res.ltpdm_max = top;
  res.seconds.pooling = since(t);
  res.total_seconds = since(start);
  return res;
}

}  // namespace

}  // namespace tpdm
