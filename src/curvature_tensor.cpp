// The principal curvatures of Section 2.3 from eq. 1's tensors, for every vertex.
#include "tpdm/curvature_tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ball_share.hpp"
#include "ball_walk.hpp"
#include "clones.hpp"
#include "ordered_sum.hpp"
#include "scaling.hpp"
#include "tpdm/error.hpp"
#include "unchanged_balls.hpp"
#include "visit_order.hpp"

namespace tpdm {

namespace {

// Tensors eigen-decomposed together: the Jacobi rotations of one tensor
// form a chain of square roots and divisions; kLanes independent chains
// overlap (and vectorise).
constexpr int kLanes = 16;

// B = VᵀTV in a frame V of the vertex normal, then V's columns, in lanes.
struct JacobiLanes {
  double d0[kLanes], d1[kLanes], d2[kLanes], o01[kLanes], o02[kLanes], o12[kLanes];
  double v[3][3][kLanes];  // v[column][row]
  bool active[kLanes];     // not converged yet
};

// One Jacobi rotation in every lane still active: zeroes o = B(p, q) (opr =
// B(p, r), oqr = B(q, r)), turning the eigenvector estimates vp, vq with it.
// Rutishauser's form (|t| <= 1). Where theta^2 + 1 rounds to theta^2,
// t = o / h directly; where 1 + t^2 rounds to 1, c = 1 (no square roots in
// the last sweeps). Selections, not branches: each lane gets the numbers of
// the same rotation done alone.
inline void jacobi_rotate(int n, const bool* active, double* dp, double* dq, double* o, double* opr, double* oqr,
                          double (*vp)[kLanes], double (*vq)[kLanes]) {
  for (int l = 0; l < n; ++l) {
    const double ol = o[l];
    const bool on = active[l] & (ol != 0);
    const double h = dq[l] - dp[l];
    const double theta = 0.5 * h / ol;
    const double tr = 1 / (std::abs(theta) + std::sqrt(theta * theta + 1));
    const double t = std::abs(ol) < 1e-20 * std::abs(h) ? ol / h : theta < 0 ? -tr : tr;
    const bool small = std::abs(t) < 1e-8;
    const double cr = 1 / std::sqrt(t * t + 1);
    const double c = small ? 1.0 : cr;
    const double s = small ? t : t * cr;
    dp[l] = on ? dp[l] - t * ol : dp[l];
    dq[l] = on ? dq[l] + t * ol : dq[l];
    o[l] = on ? 0.0 : ol;
    const double a = opr[l], b = oqr[l];
    opr[l] = on ? c * a - s * b : a;
    oqr[l] = on ? s * a + c * b : b;
    for (int i = 0; i < 3; ++i) {
      const double x = vp[i][l], y = vq[i][l];
      vp[i][l] = on ? c * x - s * y : x;
      vq[i][l] = on ? s * x + c * y : y;
    }
  }
}

// Cyclic Jacobi sweeps until every lane's off-diagonal part vanishes to
// rounding (2-3 sweeps from the normal's frame).
TPDM_CLONES
void jacobi_sweeps(int n, JacobiLanes& J) {
  for (int sweep = 0; sweep < 16; ++sweep) {
    bool any = false;
    for (int l = 0; l < n; ++l) {
      const double off = J.o01[l] * J.o01[l] + J.o02[l] * J.o02[l] + J.o12[l] * J.o12[l];
      J.active[l] &= off > 1e-36 * (J.d0[l] * J.d0[l] + J.d1[l] * J.d1[l] + J.d2[l] * J.d2[l]);
      any |= J.active[l];
    }
    if (!any) break;
    jacobi_rotate(n, J.active, J.d0, J.d1, J.o01, J.o02, J.o12, J.v[0], J.v[1]);
    jacobi_rotate(n, J.active, J.d0, J.d2, J.o02, J.o01, J.o12, J.v[0], J.v[2]);
    jacobi_rotate(n, J.active, J.d1, J.d2, J.o12, J.o01, J.o02, J.v[1], J.v[2]);
  }
}

// Lane l of J from T: the frame (t1, t2, n) of the vertex normal (Duff et
// al. 2017), where T is nearly diagonal already. Backward stable; where two
// eigenvalues coincide (a cylinder's normal and axis), the frame's axes stay.
void load_lane(JacobiLanes& J, int l, const Mat3& T, const Vec3& normal) {
  const double len = normal.norm();
  const Vec3 n = len > 0 && std::isfinite(len) ? Vec3(normal / len) : Vec3::UnitZ();
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1.0 / (sign + n[2]);
  const double b = n[0] * n[1] * a;
  Mat3 V;
  V.col(0) = Vec3(1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]);
  V.col(1) = Vec3(b, sign + n[1] * n[1] * a, -n[1]);
  V.col(2) = n;
  const Mat3 B = V.transpose() * T * V;
  J.d0[l] = B(0, 0), J.d1[l] = B(1, 1), J.d2[l] = B(2, 2);
  J.o01[l] = B(0, 1), J.o02[l] = B(0, 2), J.o12[l] = B(1, 2);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) J.v[c][r][l] = V(r, c);
  J.active[l] = true;
}

// Principal curvatures from lane l's eigenvalues and eigenvectors.
Principal principal_from_lane(const JacobiLanes& J, int l, const Vec3& normal) {
  const Vec3 lambda(J.d0[l], J.d1[l], J.d2[l]);
  Mat3 vec;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) vec(r, c) = J.v[c][r][l];
  int in = 0;
  double best = -1;
  for (int k = 0; k < 3; ++k) {
    const double a = std::abs(vec.col(k).dot(normal));
    if (a > best) {
      best = a;
      in = k;
    }
  }
  const int i = (in + 1) % 3;
  const int j = (in + 2) % 3;
  // Larger |eigenvalue| -> minimum curvature direction.
  const bool i_larger = std::abs(lambda[i]) >= std::abs(lambda[j]);
  const int big = i_larger ? i : j;
  const int small = i_larger ? j : i;
  Principal p;
  p.kmin = std::abs(lambda[small]);
  p.kmax = std::abs(lambda[big]);
  p.dmin = vec.col(big);
  p.dmax = vec.col(small);
  return p;
}

}  // namespace

void principal_curvatures(std::size_t n, const Mat3* tensors, const Vec3* normals, Principal* out) {
  JacobiLanes J;
  for (std::size_t first = 0; first < n; first += kLanes) {
    const int m = static_cast<int>(std::min<std::size_t>(kLanes, n - first));
    for (int l = 0; l < m; ++l) load_lane(J, l, tensors[first + l], normals[first + l]);
    jacobi_sweeps(m, J);
    for (int l = 0; l < m; ++l) out[first + l] = principal_from_lane(J, l, normals[first + l]);
  }
}

Principal principal_curvatures(const Mat3& tensor, const Vec3& normal) {
  Principal p;
  principal_curvatures(1, &tensor, &normal, &p);
  return p;
}

namespace {

// A field's entries moved: out[k] = in[order[k]] (to_new) or out[order[k]] = in[k].
CurvatureField permuted(const CurvatureField& in, std::span<const Index> order, bool to_new) {
  auto move = [&](const auto& a) {
    return to_new ? detail::in_new_order(std::span(a), order) : detail::in_input_order(a, order);
  };
  return {move(in.kmin), move(in.kmax), move(in.dmin), move(in.dmax), move(in.ball_size)};
}

// Every vertex's curvatures, or known's where unchanged[v] (when given).
CurvatureField field_of(const Mesh& mesh, const Adjacency& adj, double radius, const CurvatureOptions& options,
                        const CurvatureField* known, std::span<const std::uint8_t> unchanged,
                        bool renumber = true) {
  // Far from unit size: on a copy scaled by 2^-k (exact), curvatures scaled back.
  if (const int k = detail::normalising_exponent(mesh); k != 0) {
    CurvatureField f = field_of(detail::scaled(mesh, k), adj, std::ldexp(radius, -k), options, nullptr, {}, renumber);
    for (double& x : f.kmin) x = std::ldexp(x, -k);
    for (double& x : f.kmax) x = std::ldexp(x, -k);
    return f;
  }
  const std::size_t nv = mesh.points.size();
  if (nv >= (std::size_t{1} << 31)) throw Error(ErrorCode::bad_input, "meshes of 2^31 vertices or more are not supported");
  const bool reuse = known && unchanged.size() == nv && known->size() == nv;
  if (reuse && std::all_of(unchanged.begin(), unchanged.end(), [](std::uint8_t u) { return u != 0; })) return *known;
  // Balls that hold most of the mesh, where their walks would take hours: refused (ball_share.hpp).
  if (renumber)
    detail::check_ball_share(mesh, adj, radius, "a curvature ball",
                             "leave out what lies far from the rest, or take a smaller radius (--radius-ratio)");
  // Vertices listed in no local order: the walks on a renumbered copy (visit_order.hpp).
  if (renumber && !detail::vertex_order_is_local(mesh)) {
    const detail::Renumbered r = detail::renumbered(mesh, detail::breadth_first_order(adj));
    CurvatureField k;
    std::vector<std::uint8_t> u;
    if (reuse) k = permuted(*known, r.order, true), u = detail::in_new_order(unchanged, r.order);
    const CurvatureField f = field_of(r.mesh, r.adjacency, radius, options, reuse ? &k : nullptr, u, false);
    return permuted(f, r.order, false);
  }
  const BallData data = ball_data(mesh, adj);
  CurvatureField field;
  field.kmin.assign(nv, 0.0);
  field.kmax.assign(nv, 0.0);
  field.dmin.resize(nv);  // Vec3's constructor writes nothing: the loop below touches them first
  field.dmax.resize(nv);
  field.ball_size.assign(nv, 0);
#pragma omp parallel
  {
    BallWorkspace ws(nv);
    // Blocks of vertices: their tensors, then their eigen-decompositions together.
    constexpr std::size_t kBlock = 64;
    Mat3 tensor[kBlock];
    Vec3 normal[kBlock];
    Index vertex[kBlock];
    Principal principal[kBlock];
    const std::size_t blocks = (nv + kBlock - 1) / kBlock;
#pragma omp for schedule(dynamic, 8)
    for (std::size_t block = 0; block < blocks; ++block) {
      std::size_t n = 0;
      for (std::size_t v = block * kBlock; v < std::min(nv, (block + 1) * kBlock); ++v) {
        if (reuse && unchanged[v]) {  // the same ball on both meshes: the same bits
          field.kmin[v] = known->kmin[v];
          field.kmax[v] = known->kmax[v];
          field.dmin[v] = known->dmin[v];
          field.dmax[v] = known->dmax[v];
          field.ball_size[v] = known->ball_size[v];
          continue;
        }
        if (adj.face_offset[v] == adj.face_offset[v + 1]) {  // unreferenced
          field.dmin[v] = Vec3::UnitX();
          field.dmax[v] = Vec3::UnitY();
          continue;
        }
        const BallTensor b = curvature_tensor_at(mesh, adj, data, static_cast<Index>(v), radius, ws,
                                                 options.compensate_borders);
        field.ball_size[v] = static_cast<std::uint32_t>(b.vertices);
        tensor[n] = b.tensor;
        normal[n] = vertex_normal(mesh, adj, static_cast<Index>(v));  // not kept: 24 MB at 1M
        vertex[n++] = static_cast<Index>(v);
      }
      principal_curvatures(n, tensor, normal, principal);
      for (std::size_t i = 0; i < n; ++i) {
        const Index v = vertex[i];
        field.kmin[v] = principal[i].kmin;
        field.kmax[v] = principal[i].kmax;
        field.dmin[v] = principal[i].dmin;
        field.dmax[v] = principal[i].dmax;
      }
    }
  }
  return field;
}

}  // namespace

CurvatureField curvature_tensors(const Mesh& mesh, const Adjacency& adj, double radius,
                                 const CurvatureOptions& options) {
  return field_of(mesh, adj, radius, options, nullptr, {});
}

CurvatureField detail::curvature_tensors(const Mesh& mesh, const Adjacency& adj, double radius,
                                         const CurvatureOptions& options, const CurvatureField& known,
                                         std::span<const std::uint8_t> unchanged) {
  return field_of(mesh, adj, radius, options, &known, unchanged);
}

double average_mean_curvature(const CurvatureField& field, std::span<const std::uint8_t> used) {
  // x: sum of the mean curvatures, y: their count.
  const Eigen::Vector2d s = ordered_sum(field.size(), Eigen::Vector2d(0, 0), [&](Eigen::Vector2d& a, std::size_t v) {
    if (used[v]) a += Eigen::Vector2d(0.5 * (field.kmin[v] + field.kmax[v]), 1.0);
  });
  return s[1] > 0 ? s[0] / s[1] : 0.0;
}

CurvatureField curvature_tensors(const Mesh& mesh, double radius, const CurvatureOptions& options) {
  return curvature_tensors(mesh, build_adjacency(mesh), radius, options);
}

}  // namespace tpdm
