// Eq. 1 (Cohen-Steiner and Morvan) and the principal curvatures of Section 2.3.
#include "tpdm/curvature_tensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include "tpdm/angle.hpp"
#include "tpdm/error.hpp"
#include "ordered_sum.hpp"
#include "scaling.hpp"

namespace tpdm {

namespace {

// Edges whose dihedral angles are computed together: their corners are
// gathered coordinate by coordinate, then one loop without branches does the
// angles (the atan2 included: angle.hpp).
constexpr std::size_t kEdgeBlock = 128;
struct EdgeCorners {
  double p[4][3][kEdgeBlock];  // a, b, c1, c2 of dihedral_angle, per coordinate
  void set(std::size_t m, const Vec3& a, const Vec3& b, const Vec3& c1, const Vec3& c2) {
    const Vec3* q[4] = {&a, &b, &c1, &c2};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) p[k][i][m] = (*q[k])[i];
  }
};

// beta[m] = the dihedral angle at edge m, length[m] = |b - a|. Clones for
// AVX-512, AVX2 and the baseline, the same bits in each (no FMA).
__attribute__((target_clones("avx512f", "avx2", "default")))
void dihedral_kernel(std::size_t n, const EdgeCorners& E, double* __restrict beta, double* __restrict length) {
  const auto& [A, B, C1, C2] = E.p;
  for (std::size_t m = 0; m < n; ++m) {
    const double ex = B[0][m] - A[0][m], ey = B[1][m] - A[1][m], ez = B[2][m] - A[2][m];
    // n1 = e x (c1 - a), normal of (a, b, c1); n2 = (a - b) x (c2 - b), normal of (b, a, c2).
    const double ux = C1[0][m] - A[0][m], uy = C1[1][m] - A[1][m], uz = C1[2][m] - A[2][m];
    const double wx = C2[0][m] - B[0][m], wy = C2[1][m] - B[1][m], wz = C2[2][m] - B[2][m];
    const double n1x = ey * uz - ez * uy, n1y = ez * ux - ex * uz, n1z = ex * uy - ey * ux;
    const double n2x = ez * wy - ey * wz, n2y = ex * wz - ez * wx, n2z = ey * wx - ex * wy;
    const double cx = n1y * n2z - n1z * n2y, cy = n1z * n2x - n1x * n2z, cz = n1x * n2y - n1y * n2x;
    const double len = std::sqrt(ex * ex + ey * ey + ez * ez);
    // sin and cos of beta, both scaled by |n1| |n2|.
    beta[m] = polynomial_atan2((ex * cx + ey * cy + ez * cz) / len, n1x * n2x + n1y * n2y + n1z * n2z);
    length[m] = len;
  }
}

// beta(e) and |e| of edges first .. first + n (n <= kEdgeBlock): 0 for an
// edge that is not interior.
void edge_block(const Mesh& mesh, const Adjacency& adj, std::size_t first, std::size_t n, EdgeCorners& E,
                double* beta, double* length) {
  const Vec3* points = mesh.points.data();
  for (std::size_t m = 0; m < n; ++m) {
    const std::size_t e = first + m;
    const auto [ia, ib] = adj.edge_vertices[e];
    Index c1 = ia, c2 = ia;  // no angle: beta is set to 0 below
    if (adj.edge_kind[e] == EdgeKind::interior) {
      // edge_faces[e][0] runs a->b, edge_faces[e][1] runs b->a.
      auto opposite = [&](Index f) {
        const Triangle& t = mesh.triangles[f];
        for (Index v : t)
          if (v != ia && v != ib) return v;
        return t[0];
      };
      c1 = opposite(adj.edge_faces[e][0]);
      c2 = opposite(adj.edge_faces[e][1]);
    }
    E.set(m, points[ia], points[ib], points[c1], points[c2]);
  }
  dihedral_kernel(n, E, beta, length);
  for (std::size_t m = 0; m < n; ++m)
    if (adj.edge_kind[first + m] != EdgeKind::interior) beta[m] = 0;
}

// f(e, beta, length) for every edge, in parallel blocks.
template <class F>
void for_each_edge_angle(const Mesh& mesh, const Adjacency& adj, F&& f) {
  const std::size_t ne = adj.edge_count();
  const std::size_t blocks = (ne + kEdgeBlock - 1) / kEdgeBlock;
#pragma omp parallel
  {
    EdgeCorners E;
    double beta[kEdgeBlock], length[kEdgeBlock];
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * kEdgeBlock, n = std::min(kEdgeBlock, ne - first);
      edge_block(mesh, adj, first, n, E, beta, length);
      for (std::size_t m = 0; m < n; ++m) f(first + m, beta[m], length[m]);
    }
  }
}

}  // namespace

double dihedral_angle(const Vec3& a, const Vec3& b, const Vec3& c1, const Vec3& c2) {
  EdgeCorners E;
  E.set(0, a, b, c1, c2);
  double beta, length;
  dihedral_kernel(1, E, &beta, &length);
  return beta;
}

std::vector<double> dihedral_angles(const Mesh& mesh, const Adjacency& adj) {
  std::vector<double> beta(adj.edge_count());
  for_each_edge_angle(mesh, adj, [&](std::size_t e, double b, double) { beta[e] = b; });
  return beta;
}

BallData ball_data(const Mesh& mesh, const Adjacency& adj) {
  BallData d;
  const std::size_t ne = adj.edge_count();
  d.edge_weight.resize(ne);
  for_each_edge_angle(mesh, adj, [&](std::size_t e, double beta, double length) {
    d.edge_weight[e] = length > 0 ? beta / length : 0.0;
  });
  const std::size_t nv = mesh.points.size();
  d.stars.resize(nv);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t v = 0; v < nv; ++v) {
    VertexStar& st = d.stars[v];
    for (double& x : st.tensor) x = 0;
    st.on_border = false;
    st.regular = true;
    const auto ring = adj.neighbours(static_cast<Index>(v));
    const auto ring_edges = adj.neighbour_edges(static_cast<Index>(v));
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Index e = ring_edges[k];
      st.on_border |= adj.edge_kind[e] == EdgeKind::border;
      st.regular &= adj.edge_kind[e] == EdgeKind::interior || adj.edge_kind[e] == EdgeKind::border;
      const double s = 0.5 * d.edge_weight[e];
      const Vec3 u = mesh.points[ring[k]] - mesh.points[v];
      st.tensor[0] += s * u[0] * u[0];
      st.tensor[1] += s * u[1] * u[1];
      st.tensor[2] += s * u[2] * u[2];
      st.tensor[3] += s * u[0] * u[1];
      st.tensor[4] += s * u[0] * u[2];
      st.tensor[5] += s * u[1] * u[2];
    }
    st.area = vertex_area(mesh, adj, static_cast<Index>(v));
  }
  return d;
}

namespace {
constexpr int kNext[3] = {1, 2, 0};
}  // namespace

BallWorkspace::BallWorkspace(std::size_t vertices)
    : stamp(static_cast<std::uint32_t*>(std::calloc(std::max<std::size_t>(vertices, 1), sizeof(std::uint32_t)))),
      first_crossing(new Index[std::max<std::size_t>(vertices, 1)]),
      queue(256),
      crossing(256),
      cut(256),
      vertices(vertices) {
  if (!stamp) throw std::bad_alloc();
}

BallTensor curvature_tensor_at(const Mesh& mesh, const Adjacency& adj, const BallData& data, Index v,
                               double radius, BallWorkspace& ws, bool compensate_borders) {
  const Vec3& c = mesh.points[v];
  const Vec3* points = mesh.points.data();
  const double r2 = radius * radius;
  std::uint32_t* stamp = ws.stamp.get();
  if (ws.mark > std::numeric_limits<std::uint32_t>::max() - 4) {
    std::fill_n(stamp, ws.vertices, 0u);
    ws.mark = 0;
  }
  ws.mark += 2;
  const std::uint32_t in_mark = ws.mark, out_mark = in_mark + 1;
  // Area inside the ball of a triangle with a vertex inside (border strips):
  // the same numbers as the walk's own clipping.
  auto face_area = [&](Index f) {
    const Triangle& tri = mesh.triangles[f];
    return cut_triangle_ball_area(points[tri[0]], points[tri[1]], points[tri[2]], c, radius);
  };
  // Symmetric accumulator: xx, yy, zz, xy, xz, yz.
  double t[6] = {0, 0, 0, 0, 0, 0};
  double area = 0;
  std::size_t inside_count = 0, crossing_count = 0, cut_count = 0;
  ws.border.clear();
  ws.queue[inside_count++] = v;
  stamp[v] = in_mark;
  for (std::size_t qi = 0; qi < inside_count; ++qi) {
    const Index u = ws.queue[qi];
    // Every vertex inside brings its star: half of each edge, a third of each triangle.
    const VertexStar& st = data.stars[u];
    for (int k = 0; k < 6; ++k) t[k] += st.tensor[k];
    area += st.area;
    const Index ring_begin = adj.ring_offset[u], ring_end = adj.ring_offset[u + 1];
    const std::size_t degree = ring_end - ring_begin;
    if (inside_count + degree > ws.queue.size()) ws.queue.resize(2 * (inside_count + degree));
    if (crossing_count + degree > ws.crossing.size()) ws.crossing.resize(2 * (crossing_count + degree));
    Index* queue = ws.queue.data();
    BallWorkspace::Crossing* crossing = ws.crossing.data();
    const Index regular = st.regular;
    ws.first_crossing[u] = static_cast<Index>(crossing_count);  // u's crossing edges follow, together
    for (Index k = ring_begin; k < ring_end; ++k) {
      // Inside test, once per vertex and ball; vertices found inside join the walk.
      const Index w = adj.ring_vertex[k];
      const std::uint32_t s = stamp[w];
      if (s == in_mark) continue;
      if (s != out_mark) {
        const double d2 = (points[w] - c).squaredNorm();
        if (d2 <= r2) {
          stamp[w] = in_mark;
          queue[inside_count++] = w;
          continue;
        }
        stamp[w] = out_mark;
      }
      // Edge u-w leaves the ball.
      crossing[crossing_count++] = {u, w, adj.ring_edge[k], regular};
    }
    if (!regular) {
      // Around a non-manifold or inconsistent edge, the triangles the sphere
      // cuts are found from u's own: u owns a cut triangle whose side
      // leaving the ball starts at u (see below).
      for (Index f : adj.faces(u)) {
        const Triangle& tri = mesh.triangles[f];
        int mask = 0, owns = 0;
        for (int k = 0; k < 3; ++k) {
          mask |= (stamp[tri[k]] == in_mark) << k;
          owns |= tri[k] == u && stamp[tri[kNext[k]]] != in_mark;
        }
        if (!owns) continue;
        if (cut_count == ws.cut.size()) ws.cut.resize(2 * cut_count);
        const LoneVertex lone = lone_vertex(mask);
        ws.cut[cut_count++] = {f, static_cast<std::uint8_t>(lone.k), lone.one_inside};
      }
    }
    if (st.on_border && compensate_borders) {
      for (Index k = ring_begin; k < ring_end; ++k) {
        const Index w = adj.ring_vertex[k], e = adj.ring_edge[k];
        if (adj.edge_kind[e] != EdgeKind::border || (stamp[w] == in_mark && w < u)) continue;
        // Area without dihedral angle along this edge: the half-height strip of its triangle.
        const auto& faces = adj.edge_faces[e];
        ws.border.push_back({(points[w] - points[u]).normalized(), faces[0] != kNoFace ? faces[0] : faces[1], 0.0});
      }
    }
  }
  // The clipped edges, then the triangles, in loops of their own (their
  // square roots and divisions overlap). A triangle the sphere cuts has one
  // side that leaves the ball in its own order (inside end first): it is
  // found from that edge, as the edge's triangle on that side, once.
  if (ws.edge_lanes.size() < 6 * crossing_count) ws.edge_lanes.resize(12 * crossing_count);
  double* const lane = ws.edge_lanes.data();
  double *dx = lane, *dy = dx + crossing_count, *dz = dy + crossing_count;
  double *qb = dz + crossing_count, *qa = qb + crossing_count, *qc = qa + crossing_count;
  for (std::size_t i = 0; i < crossing_count; ++i) {
    const ExitTerms q = exit_terms(points[ws.crossing[i].inside], points[ws.crossing[i].outside], c, r2);
    dx[i] = q.d[0];
    dy[i] = q.d[1];
    dz[i] = q.d[2];
    qb[i] = q.b;
    qa[i] = q.a;
    qc[i] = q.c;  // the walk's inside test, again
  }
  double* const exit = qb;  // in place
  exit_parameters(crossing_count, qb, qa, qc, exit);
  // The exit parameter of edge y-z (y inside, z outside): y's crossing edges
  // lie together from first_crossing[y]; each edge leaves the ball once.
  const BallWorkspace::Crossing* const crossing = ws.crossing.data();
  // A ring is sorted by neighbour (adjacency.hpp), so y's crossing edges are
  // sorted by their outside end: past a few, a binary search (a vertex of
  // high valence would otherwise make each lookup linear in its valence).
  auto exit_of = [&](Index y, Index z) {
    std::size_t j = ws.first_crossing[y];
    const std::size_t scan_end = std::min(crossing_count, j + 16);
    for (; j < scan_end && crossing[j].inside == y; ++j)
      if (crossing[j].outside == z) return exit[j];
    if (j == scan_end && j < crossing_count && crossing[j].inside == y) {
      // Keys (outside end, or "after" once past y's run) do not decrease from j on.
      std::size_t lo = j, hi = crossing_count;
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (crossing[mid].inside == y && crossing[mid].outside < z) lo = mid + 1;
        else hi = mid;
      }
      if (lo < crossing_count && crossing[lo].inside == y && crossing[lo].outside == z) return exit[lo];
    }
    return exit_parameter(exit_terms(points[y], points[z], c, r2));  // not reached on a mesh: the same number
  };
  // The triangles found around irregular vertices first (the order of the
  // sum), then one per crossing edge, each set from its lone vertex.
  const std::size_t cuts = cut_count + crossing_count;
  ws.batch.reserve(cuts);
  std::size_t n = 0;
  for (std::size_t i = 0; i < cut_count; ++i) {
    const BallWorkspace::Cut& cu = ws.cut[i];
    const Triangle& tri = mesh.triangles[cu.face];
    const Index pk = tri[cu.lone], pi = tri[kNext[cu.lone]], pj = tri[kNext[kNext[cu.lone]]];
    const double ti = cu.one_inside ? exit_of(pk, pi) : exit_of(pi, pk);
    const double tj = cu.one_inside ? exit_of(pk, pj) : exit_of(pj, pk);
    ws.batch.set(n++, points[pk], points[pi], points[pj], cu.one_inside, ti, tj);
  }
  for (std::size_t i = 0; i < crossing_count; ++i) {
    const auto [u, w, e, regular] = crossing[i];
    const double te = exit[i];
    const double s_e = (te - 0.5) * data.edge_weight[e];
    const double d[3] = {dx[i], dy[i], dz[i]};
    t[0] += s_e * d[0] * d[0];
    t[1] += s_e * d[1] * d[1];
    t[2] += s_e * d[2] * d[2];
    t[3] += s_e * d[0] * d[1];
    t[4] += s_e * d[0] * d[2];
    t[5] += s_e * d[1] * d[2];
    const Index f = adj.edge_faces[e][u > w];  // the side where the edge runs u -> w
    if (!regular || f == kNoFace) continue;
    // f runs u -> w -> x. x outside: the lone vertex is u, (k, i, j) = (u, w, x);
    // x inside: it is w, (k, i, j) = (w, x, u). Selections, not branches
    // (x's side is a coin toss).
    const Triangle& tri = mesh.triangles[f];
    const Index x = tri[0] + tri[1] + tri[2] - u - w;  // the third vertex (modular sums)
    const bool x_in = stamp[x] == in_mark;
    const double other = exit_of(x_in ? x : u, x_in ? w : x);  // the other crossing edge
    const Index pk = x_in ? w : u, pi = x_in ? x : w, pj = x_in ? u : x;
    ws.batch.set(n++, points[pk], points[pi], points[pj], !x_in, x_in ? other : te, x_in ? te : other);
  }
  // The cut triangles all at once (CutTriangleBatch), then their sum in order.
  if (ws.cut_area.size() < 2 * n) ws.cut_area.resize(4 * n);  // areas inside, then whole
  double* const cut_area = ws.cut_area.data();
  double* const whole = cut_area + ws.cut_area.size() / 2;
  ws.batch.areas(n, c, radius, cut_area, whole);
  // Each vertex inside brought a third of the triangle's area: the part inside replaces them.
  for (std::size_t i = 0; i < n; ++i) area += cut_area[i] - (ws.batch.one_inside(i) ? 1 : 2) * (whole[i] / 3.0);
  BallTensor out;
  out.area = area;
  out.vertices = inside_count;
  if (area > 0) {
    const double inv = 1.0 / area;
    out.tensor << t[0], t[3], t[4], t[3], t[1], t[5], t[4], t[5], t[2];
    out.tensor *= inv;
    if (!ws.border.empty()) {
      // Along a border direction the estimate lacks the fraction c of |B|:
      // divide that component by (1 - c), c capped at 1/2 (corners, lone triangles).
      // The strip along a border edge: 3/4 of its triangle's part in the ball.
      double missing = 0;
      for (auto& item : ws.border) missing += (item.strip = kBorderStripFraction * face_area(item.face)) * inv;
      const double c = std::min(missing, kMaxBorderFraction);
      const double k = c / (missing * (1 - c));
      const Mat3 t0 = out.tensor;
      for (const auto& item : ws.border) {
        const Vec3& d = item.direction;
        out.tensor += (k * item.strip * inv) * d.dot(t0 * d) * d * d.transpose();
      }
    }
  }
  return out;
}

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
__attribute__((target_clones("avx512f", "avx2", "default")))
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

CurvatureField curvature_tensors(const Mesh& mesh, const Adjacency& adj, double radius,
                                 const CurvatureOptions& options) {
  // Far from unit size: on a copy scaled by 2^-k (exact), curvatures scaled back.
  if (const int k = detail::normalising_exponent(mesh); k != 0) {
    CurvatureField f = curvature_tensors(detail::scaled(mesh, k), adj, std::ldexp(radius, -k), options);
    for (double& x : f.kmin) x = std::ldexp(x, -k);
    for (double& x : f.kmax) x = std::ldexp(x, -k);
    return f;
  }
  const std::size_t nv = mesh.points.size();
  if (nv >= (std::size_t{1} << 31)) throw Error(ErrorCode::bad_input, "meshes of 2^31 vertices or more are not supported");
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
