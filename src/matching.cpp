// Section 3.1: closest-point projection of the reference vertices.
#include "tpdm/matching.hpp"

#include <embree3/rtcore.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "box_tree.hpp"
#include "closest_point.hpp"
#include "visit_order.hpp"
#include "tpdm/error.hpp"

namespace tpdm {

double closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                 std::array<double, 3>& bary) {
  return detail::closest_point(p, a, b, c, bary);
}

struct SurfaceIndex::Impl {
  const Mesh* mesh = nullptr;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // The BVH holds (p - origin) * inv_scale in float (inv_scale a power of
  // two: the box's coordinates within [-1, 1]), so that float neither
  // underflows nor overflows, and keeps its precision far from the origin.
  Vec3 origin = Vec3::Zero();
  double inv_scale = 1;
  double scale = 0;  // largest |scaled coordinate|, for the float padding
  // The BVH's primitives: consecutive triangles that share an edge, paired
  // (half the boxes); primitive q holds triangles first[q] .. first[q + 1) - 1.
  std::vector<Index> first;
  std::vector<Index> keys;  // ranks for ties (empty: the indices)
  std::unique_ptr<detail::BoxTree> tree;  // oriented boxes (SearchBoxes), instead of the BVH

  // A query's state (QueryState, below) before any candidate: point p, its
  // tie preference, the squared distance to beat; the padding is the caller's.
  template <class State>
  void start(State& s, const Vec3& p, Index prefer, double best_d2) const {
    s.prefer = prefer;
    s.best_has = false;
    s.mesh = mesh;
    s.first = first.data();
    s.keys = keys.empty() ? nullptr : keys.data();
    s.p = p;
    s.inv_scale = inv_scale;
    s.pad = 0;
    s.best_d2 = best_d2;
    s.best.face = std::numeric_limits<Index>::max();
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

struct QueryState {
  const Mesh* mesh;
  const Index* first;
  const Index* keys;  // nullptr: the indices
  Vec3 p;
  double inv_scale;  // of the BVH's frame
  double pad;        // in the BVH's frame
  double best_d2;
  SurfacePoint best;
  Index prefer;     // a tie goes first to a triangle with this vertex (kNoVertex: none)
  bool best_has;    // best holds `prefer`
};

// Triangle f as a candidate: exact distance in double; a tie goes to a
// triangle that holds `prefer`, then to the smaller index.
inline bool consider(QueryState& s, Index f) {
  const Triangle& t = s.mesh->triangles[f];
  std::array<double, 3> bary;
  const double d2 = closest_point_on_triangle(s.p, s.mesh->points[t[0]], s.mesh->points[t[1]], s.mesh->points[t[2]], bary);
  if (!(d2 <= s.best_d2)) return false;  // NaN (a degenerate triangle) never wins
  const bool has = t[0] == s.prefer || t[1] == s.prefer || t[2] == s.prefer;
  if (d2 < s.best_d2 || has > s.best_has ||
      (has == s.best_has && (s.best.face == std::numeric_limits<Index>::max() ||
                             (s.keys ? s.keys[f] < s.keys[s.best.face] : f < s.best.face)))) {
    s.best_d2 = d2;
    s.best.face = f;
    s.best.bary = bary;
    s.best_has = has;
    return true;
  }
  return false;
}

bool query_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState*>(args->userPtr);
  bool improved = false;
  for (Index f = s->first[args->primID]; f < s->first[args->primID + 1]; ++f) improved |= consider(*s, f);
  if (!improved) return false;
  // Shrink the search, padded for the float boxes and float query point so
  // that no candidate at the same exact distance is culled.
  const float r = static_cast<float>(std::sqrt(s->best_d2) * s->inv_scale * (1 + 1e-6) + s->pad);
  if (!(r < args->query->radius)) return false;
  args->query->radius = r;
  return true;
}

// The corners of b that a lacks: how many, and one of them (a[2] when none).
// With at most one (b shares an edge with a, or worse), a's corners and
// that one bound both triangles.
int corners_lacking(const Triangle& a, const Triangle& b, Index& corner) {
  int missing = 0;
  corner = a[2];
  for (Index x : b)
    if (x != a[0] && x != a[1] && x != a[2]) {
      corner = x;
      ++missing;
    }
  return missing;
}

void check_device(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE)
    throw Error(ErrorCode::internal, std::string("Embree failed while ") + what + " (error " +
                                         std::to_string(static_cast<int>(err)) + ")");
}


}  // namespace

SurfaceIndex::SurfaceIndex(const Mesh& mesh, std::span<const Index> tie_keys, SearchBoxes boxes)
    : impl_(std::make_unique<Impl>()) {
  impl_->mesh = &mesh;
  if (!tie_keys.empty() && tie_keys.size() != mesh.triangles.size())
    throw Error(ErrorCode::internal, "surface index: tie keys do not match the triangles");
  impl_->keys.assign(tie_keys.begin(), tie_keys.end());
  if (boxes == SearchBoxes::oriented) {
    impl_->tree = std::make_unique<detail::BoxTree>(mesh);
    return;
  }
  const std::string config = "threads=" + std::to_string(std::max(1, omp_get_max_threads()));
  impl_->device = rtcNewDevice(config.c_str());
  if (!impl_->device) throw Error(ErrorCode::internal, "cannot create an Embree device");
  // Pairs of consecutive triangles across an edge (most meshes store a
  // quad's two triangles together), as quads whose box bounds both; the
  // others alone, as quads with a repeated corner. Only the boxes matter:
  // the callback tests the triangles themselves.
  const std::size_t nf = mesh.triangles.size();
  impl_->first.reserve(nf / 2 + 2);
  for (std::size_t f = 0; f < nf;) {
    impl_->first.push_back(static_cast<Index>(f));
    Index corner;
    f += f + 1 < nf && corners_lacking(mesh.triangles[f], mesh.triangles[f + 1], corner) <= 1 ? 2 : 1;
  }
  const std::size_t nq = impl_->first.size();
  impl_->first.push_back(static_cast<Index>(nf));
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_QUAD);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), mesh.points.size()));
  auto* qb = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                                                            4 * sizeof(unsigned), nq));
  check_device(impl_->device, "allocating buffers");
  const Index* first = impl_->first.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < static_cast<std::ptrdiff_t>(nq); ++q) {
    const Triangle& a = mesh.triangles[first[q]];
    unsigned* out = qb + 4 * q;
    out[0] = a[0], out[1] = a[1], out[2] = a[2], out[3] = a[2];
    if (first[q + 1] - first[q] == 2) corners_lacking(a, mesh.triangles[first[q] + 1], out[3]);
  }
  const std::ptrdiff_t nv = static_cast<std::ptrdiff_t>(mesh.points.size());
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : mesh.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double half = nv > 0 ? (0.5 * hi - 0.5 * lo).maxCoeff() : 0.0;
  impl_->origin = nv > 0 ? Vec3(0.5 * lo + 0.5 * hi) : Vec3::Zero();
  impl_->inv_scale = half > 0 && std::isfinite(half) ? std::ldexp(1.0, -std::ilogb(half) - 1) : 1.0;
  const Vec3 origin = impl_->origin;
  const double inv = impl_->inv_scale;
  double scale = 0;
#pragma omp parallel for schedule(static) reduction(max : scale)
  for (std::ptrdiff_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      const double x = (mesh.points[static_cast<std::size_t>(v)][k] - origin[k]) * inv;
      vb[3 * v + k] = static_cast<float>(x);
      scale = std::max(scale, std::abs(x));
    }
  }
  impl_->scale = scale;
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_LOW);
  rtcCommitGeometry(geom);
  impl_->scene = rtcNewScene(impl_->device);
  // Compact leaves (indices, not copies of the triangles: the callback reads
  // the mesh itself): ~90 MB less at 2M triangles, queries as fast. The
  // Morton builder: several times faster to build, queries barely slower.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_COMPACT);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_LOW);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  check_device(impl_->device, "building the BVH");
  if (boxes == SearchBoxes::automatic && boxes_at_surface_points() > kOrientedBoxesPast) {
    rtcReleaseScene(impl_->scene), impl_->scene = nullptr;
    rtcReleaseDevice(impl_->device), impl_->device = nullptr;
    impl_->first = {};
    impl_->tree = std::make_unique<detail::BoxTree>(mesh);
  }
}

double SurfaceIndex::boxes_at_surface_points() const {
  // At the centroids of kSurfaceProbes triangles spread over the mesh (each count capped: past the threshold
  // the answer is known).
  const std::size_t nf = impl_->mesh->triangles.size();
  if (nf == 0) return 0;
  std::vector<Index> out;
  double total = 0;
  for (std::size_t k = 0; k < kSurfaceProbes; ++k) {
    const Triangle& t = impl_->mesh->triangles[k * nf / kSurfaceProbes];
    const auto& x = impl_->mesh->points;
    triangles_near((x[t[0]] + x[t[1]] + x[t[2]]) / 3, 0, out, 1024);
    total += static_cast<double>(out.size());
  }
  return total / kSurfaceProbes;
}

SurfaceIndex::~SurfaceIndex() = default;

SurfacePoint SurfaceIndex::closest(const Vec3& p, double max_distance, Index prefer) const {
  SurfacePoint out;
  const double d2 = search(p, max_distance, prefer, out);
  if (!(d2 < std::numeric_limits<double>::infinity())) return kNotProjected;
  out.distance = std::sqrt(d2);
  return out;
}

double SurfaceIndex::closest_squared_distance(const Vec3& p, double max_distance, Index* face) const {
  SurfacePoint out;
  const double d2 = search(p, max_distance, kNoVertex, out);
  if (face && d2 < std::numeric_limits<double>::infinity()) *face = out.face;
  return d2;
}

double SurfaceIndex::search(const Vec3& p, double max_distance, Index prefer, SurfacePoint& out) const {
  QueryState s;
  impl_->start(s, p, prefer,
               std::isfinite(max_distance) ? max_distance * max_distance : std::numeric_limits<double>::infinity());
  const Vec3 q = (p - impl_->origin) * impl_->inv_scale;  // in the BVH's frame
  // float rounding of the boxes and of the query point: a few ulps of the coordinates
  s.pad = 1e-6 * (impl_->scale + q.cwiseAbs().maxCoeff()) + 1e-30;
  if (impl_->tree) {
    impl_->tree->nearest(p, s.best_d2, [&](Index f) { consider(s, f); });
  } else if (!(q.cwiseAbs().maxCoeff() < 1e30)) {
    // Beyond float's range from the surface: every triangle, in order.
    for (Index f = 0; f < s.mesh->triangles.size(); ++f) consider(s, f);
  } else {
    RTCPointQuery query;
    query.x = static_cast<float>(q[0]);
    query.y = static_cast<float>(q[1]);
    query.z = static_cast<float>(q[2]);
    query.time = 0;
    query.radius = std::isfinite(max_distance)
                       ? static_cast<float>(max_distance * impl_->inv_scale * (1 + 1e-6) + s.pad)
                       : std::numeric_limits<float>::infinity();
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(impl_->scene, &query, &context, query_callback, &s);
  }
  if (s.best.face == std::numeric_limits<Index>::max()) return std::numeric_limits<double>::infinity();
  out = s.best;
  return s.best_d2;
}

SurfacePoint SurfaceIndex::closest_among(const Vec3& p, std::span<const Index> faces, Index prefer) const {
  QueryState s;
  impl_->start(s, p, prefer, std::numeric_limits<double>::infinity());
  for (Index f : faces) consider(s, f);
  if (s.best.face == std::numeric_limits<Index>::max()) return kNotProjected;
  SurfacePoint out = s.best;
  out.distance = std::sqrt(s.best_d2);
  return out;
}

namespace {

struct Collect {
  const Index* first;
  std::vector<Index>* out;
  std::size_t limit;
};

bool collect_callback(RTCPointQueryFunctionArguments* args) {
  const auto* c = static_cast<const Collect*>(args->userPtr);
  if (c->out->size() > c->limit) return false;
  for (Index f = c->first[args->primID]; f < c->first[args->primID + 1]; ++f) c->out->push_back(f);
  if (c->out->size() <= c->limit) return false;  // the radius stays
  args->query->radius = 0;  // enough: only the boxes that hold the point are left to visit
  return true;
}

}  // namespace

bool SurfaceIndex::oriented() const { return impl_->tree != nullptr; }

void SurfaceIndex::triangles_near(const Vec3& p, double radius, std::vector<Index>& out, std::size_t limit) const {
  out.clear();
  if (impl_->tree) {
    impl_->tree->within(p, radius, [&](Index f) {
      out.push_back(f);
      return out.size() <= limit;
    });
    return;
  }
  const Vec3 q = (p - impl_->origin) * impl_->inv_scale;
  if (!(q.cwiseAbs().maxCoeff() < 1e30) || !(radius * impl_->inv_scale < 1e30)) {
    for (Index f = 0; f < impl_->mesh->triangles.size(); ++f) out.push_back(f);
    return;
  }
  const double pad = 1e-6 * (impl_->scale + q.cwiseAbs().maxCoeff()) + 1e-30;  // as closest()
  RTCPointQuery query;
  query.x = static_cast<float>(q[0]);
  query.y = static_cast<float>(q[1]);
  query.z = static_cast<float>(q[2]);
  query.time = 0;
  query.radius = static_cast<float>(radius * impl_->inv_scale * (1 + 1e-6) + pad);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  Collect c{impl_->first.data(), &out, limit};
  rtcPointQuery(impl_->scene, &query, &context, collect_callback, &c);
}

namespace {

// Below this many points, all of them and the index stay in the caches in any order.
constexpr std::size_t kSpaceOrderMin = 1 << 16;

// closest(k, last) for every active point k, in parallel; kNotProjected for
// the others. last: the answer for the point before k in its chunk (in space
// order), a neighbour (nullptr for a chunk's first).
template <class Closest>
SurfacePoints project_each(std::span<const Vec3> points, std::span<const std::uint8_t> active, Closest closest) {
  SurfacePoints out(points.size());
  const std::size_t n = points.size(), chunk = 1024;
  // In space order (visit_order.hpp): each query answers alone, so only the time changes.
  const std::vector<Index> order = points.size() >= kSpaceOrderMin ? detail::morton_order(points) : std::vector<Index>{};
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < (n + chunk - 1) / chunk; ++c) {
    const SurfacePoint* last = nullptr;
    for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
      const std::size_t k = order.empty() ? i : order[i];
      if (!active.empty() && !active[k]) {
        out[k] = kNotProjected;
        continue;
      }
      out[k] = closest(k, last);
      if (std::isfinite(out[k].distance)) last = &out[k];
    }
  }
  return out;
}

}  // namespace

SurfacePoints project_points(const SurfaceIndex& index, std::span<const Vec3> points,
                             std::span<const std::uint8_t> active, std::span<const double> bounds,
                             bool prefer_same_index, const Adjacency* target) {
  return project_each(points, active, [&](std::size_t k, const SurfacePoint* last) {
    const Index prefer = prefer_same_index ? static_cast<Index>(k) : kNoVertex;
    if (target && prefer_same_index && bounds[k] == 0 && k + 1 < target->face_offset.size()) {
      const SurfacePoint sp = index.closest_among(points[k], target->faces(prefer), prefer);
      if (sp.distance == 0) return sp;
    }
    // A bound long against the neighbour's distance (a surface moved as a
    // whole): the neighbour's triangle, most often about as near, is one too.
    // The answer is the same (ties do not depend on the bound), the search shorter.
    double bound = bounds[k];
    if (last && bound > 2 * last->distance)
      bound = std::min(bound, index.closest_among(points[k], std::span(&last->face, 1)).distance);
    // A little above the bound: the candidate that gave it must not be lost to rounding.
    const SurfacePoint sp = index.closest(points[k], bound * (1 + 1e-9), prefer);
    return std::isfinite(sp.distance) ? sp : index.closest(points[k], std::numeric_limits<double>::infinity(), prefer);
  });
}

SurfacePoints project_points(const SurfaceIndex& index, std::span<const Vec3> points,
                             std::span<const std::uint8_t> active, double max_distance) {
  return project_each(points, active, [&](std::size_t k, const SurfacePoint*) { return index.closest(points[k], max_distance); });
}

}  // namespace tpdm
