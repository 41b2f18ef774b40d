// FMPD, stage 1: each mesh's local roughness, the Laplacian of its Gaussian
// curvature (Wang et al. 2012, Section 3; the authors' MATLAB code).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "ordered_sum.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/error.hpp"
#include "tpdm/fmpd.hpp"

namespace tpdm {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A corner's angle as the MATLAB code takes it: an edge shorter than 1e-10
// is used as it is, not normalised (a zero edge gives a right angle).
double corner_angle(const Vec3& at, const Vec3& p, const Vec3& q) {
  Vec3 u = p - at, v = q - at;
  const double lu = u.norm(), lv = v.norm();
  if (lu >= 1e-10) u /= lu;
  if (lv >= 1e-10) v /= lv;
  return std::acos(std::clamp(u.dot(v), -1.0, 1.0));
}

// Whether v is on the border as the MATLAB code decides it: one of its
// triangles' edges v -> next or prev -> v has no reverse among its triangles.
// Each triangle against each: for a few triangles.
bool on_border(const Mesh& mesh, std::span<const Index> faces, Index v) {
  for (Index f : faces) {
    const Triangle& t = mesh.triangles[f];
    const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
    const Index next = t[(k + 1) % 3], prev = t[(k + 2) % 3];
    bool back_next = false, back_prev = false;
    for (Index g : faces) {
      const Triangle& s = mesh.triangles[g];
      const int j = s[0] == v ? 0 : s[1] == v ? 1 : 2;
      back_next |= s[(j + 2) % 3] == next;  // next -> v
      back_prev |= s[(j + 1) % 3] == prev;  // v -> prev
    }
    if (!back_next || !back_prev) return true;
  }
  return false;
}

// Up to this many triangles around a vertex, on_border; beyond, on_border_sorted
// (a fan of n triangles around one vertex would cost n^2).
constexpr std::size_t kFewFaces = 16;

// The same decision in O(k log k): each neighbour's two directions marked at
// its place in v's sorted ring; a neighbour with one direction alone is a
// border. A neighbour missing from the ring (a triangle that repeats v) falls
// back to on_border.
bool on_border_sorted(const Mesh& mesh, const Adjacency& adj, Index v, std::vector<std::uint8_t>& seen) {
  const auto ring = adj.neighbours(v);
  const auto faces = adj.faces(v);
  seen.assign(ring.size(), 0);
  auto mark = [&](Index x, std::uint8_t bit) {
    const auto it = std::lower_bound(ring.begin(), ring.end(), x);
    if (it == ring.end() || *it != x) return false;
    seen[static_cast<std::size_t>(it - ring.begin())] |= bit;
    return true;
  };
  for (Index f : faces) {
    const Triangle& t = mesh.triangles[f];
    const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
    if (!mark(t[(k + 1) % 3], 1) || !mark(t[(k + 2) % 3], 2)) return on_border(mesh, faces, v);
  }
  for (std::uint8_t s : seen)
    if (s == 1 || s == 2) return true;
  return false;
}

}  // namespace

void validate(const FmpdOptions& o) {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw Error(ErrorCode::usage, std::string("invalid option: ") + what);
  };
  check(std::isfinite(o.cot_min) && o.cot_min > 0 && std::isfinite(o.cot_max) && o.cot_max >= o.cot_min,
        "FMPD cotangent clamp needs 0 < min <= max");
  check(std::isfinite(o.exponent) && o.exponent > 0 && o.exponent <= 1, "FMPD exponent must be in (0, 1]");
  check(std::isfinite(o.slope) && o.slope >= 0, "FMPD slope must be >= 0");
  check(std::isfinite(o.floor) && o.floor > 0, "FMPD floor must be > 0");
  check(std::isfinite(o.ceiling) && o.ceiling > o.floor, "FMPD ceiling must be > its floor");
  check(std::isfinite(o.ceiling_factor) && o.ceiling_factor > 0, "FMPD ceiling factor must be > 0");
  check(std::isfinite(o.scale) && o.scale > 0, "FMPD scale must be > 0");
}

FmpdRoughness fmpd_roughness(const Mesh& mesh, const FmpdOptions& o) {
  return fmpd_roughness(mesh, build_adjacency(mesh), o);
}

FmpdRoughness fmpd_roughness(const Mesh& mesh, const Adjacency& adj, const FmpdOptions& o) {
  const std::size_t n = mesh.points.size(), m = mesh.triangles.size();
  // Per triangle: its corners' angles, the clamped cot/2 of each (the weight
  // of the opposite edge), and its area.
  std::vector<std::array<double, 3>> angle(m), weight(m);
  std::vector<double> area(m);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < m; ++f) {
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const double a = corner_angle(mesh.points[t[k]], mesh.points[t[(k + 1) % 3]], mesh.points[t[(k + 2) % 3]]);
      angle[f][k] = a;
      weight[f][k] = std::clamp(0.5 / std::tan(a), o.cot_min, o.cot_max);
    }
    area[f] = 0.5 * (mesh.points[t[1]] - mesh.points[t[0]]).cross(mesh.points[t[2]] - mesh.points[t[0]]).norm();
  }
  FmpdRoughness r;
  r.gaussian.assign(n, 0.0);
  r.local.assign(n, 0.0);
  r.mass.assign(n, 0.0);
  // Gaussian curvature: 2 pi (pi on the border: a directed edge without its
  // reverse) minus the angles; the lumped mass.
#pragma omp parallel
  {
    std::vector<std::uint8_t> seen;  // per neighbour: bit 0 v -> it, bit 1 it -> v (on_border_sorted)
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < n; ++v) {
      const auto faces = adj.faces(static_cast<Index>(v));
      if (faces.empty()) continue;
      double angles = 0, mass = 0;
      for (Index f : faces) {
        const Triangle& t = mesh.triangles[f];
        const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        angles += angle[f][k];
        mass += area[f] / 3.0;
      }
      const bool border = faces.size() <= kFewFaces ? on_border(mesh, faces, static_cast<Index>(v))
                                                    : on_border_sorted(mesh, adj, static_cast<Index>(v), seen);
      r.gaussian[v] = (border ? kPi : 2 * kPi) - angles;
      r.mass[v] = mass;
    }
  }
  // Local roughness: |(L |K|)_v| / L_vv, L = D - W the cotangent Laplacian.
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v) {
    double diagonal = 0, off = 0;
    for (Index f : adj.faces(static_cast<Index>(v))) {
      const Triangle& t = mesh.triangles[f];
      const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      const int kn = (k + 1) % 3, kp = (k + 2) % 3;
      // edge v-next faces the corner prev, edge v-prev the corner next
      diagonal += weight[f][kp] + weight[f][kn];
      off += weight[f][kp] * std::abs(r.gaussian[t[kn]]) + weight[f][kn] * std::abs(r.gaussian[t[kp]]);
    }
    if (diagonal > 0) r.local[v] = std::abs((diagonal * std::abs(r.gaussian[v]) - off) / diagonal);
  }
  r.area = ordered_sum(n, 0.0, [&](double& s, std::size_t v) { s += r.mass[v]; });
  const double pooled = ordered_sum(n, 0.0, [&](double& s, std::size_t v) { s += r.local[v] * r.mass[v]; });
  r.mean = r.area > 0 ? pooled / r.area : 0.0;
  return r;
}

}  // namespace tpdm
