// Eq. 1 (Cohen-Steiner and Morvan) at one vertex: the ball walk, in phases.
#include "ball_walk.hpp"

#include "clones.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>

#include "angle.hpp"
#include "tpdm/error.hpp"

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
TPDM_CLONES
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
    const Index ia = adj.edge_vertices[e][0], ib = adj.edge_vertices[e][1];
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
    st.flat = true;
    const auto ring = adj.neighbours(static_cast<Index>(v));
    const auto ring_edges = adj.neighbour_edges(static_cast<Index>(v));
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Index e = ring_edges[k];
      st.on_border |= adj.edge_kind[e] == EdgeKind::border;
      st.regular &= adj.edge_kind[e] == EdgeKind::interior || adj.edge_kind[e] == EdgeKind::border;
      st.flat &= d.edge_weight[e] == 0;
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
  // The border edges of each vertex on a border, in its ring's order.
  for (std::size_t v = 0; v < nv; ++v) {
    VertexStar& st = d.stars[v];
    st.border_first = static_cast<Index>(d.border.size());
    if (!st.on_border) continue;
    const Index u = static_cast<Index>(v);
    const auto ring = adj.neighbours(u);
    const auto ring_edges = adj.neighbour_edges(u);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Index w = ring[k], e = ring_edges[k];
      if (adj.edge_kind[e] != EdgeKind::border) continue;
      const Index f = adj.edge_faces[e][0] != kNoFace ? adj.edge_faces[e][0] : adj.edge_faces[e][1];
      const Triangle& tri = mesh.triangles[f];
      const Vec3 &a = mesh.points[tri[0]], &b = mesh.points[tri[1]], &c = mesh.points[tri[2]];
      d.border.push_back({(mesh.points[w] - mesh.points[u]).normalized(), 0.5 * (b - a).cross(c - a).norm(), u, w, f});
    }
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

namespace {

// One ball of eq. 1 in progress: what its phases share. The sums are taken
// in the order of the phases (the bits of eq. 1 do not depend on anything
// else: the walk's order is the ring's).
struct Ball {
  const Mesh& mesh;
  const Adjacency& adj;
  const BallData& data;
  BallWorkspace& ws;
  Vec3 c;                          // the centre
  double radius, r2;
  std::uint32_t in_mark, out_mark;  // stamps of the vertices found inside, outside
  double t[6] = {0, 0, 0, 0, 0, 0};  // the tensor's sum: xx, yy, zz, xy, xz, yz
  double area = 0;                   // |B|'s sum
  std::size_t inside = 0;            // vertices inside (ws.queue)
  std::size_t crossings = 0;         // edges that leave the ball (ws.crossing)
  std::size_t irregular_cuts = 0;    // cut triangles found around irregular vertices (ws.cut)
  std::size_t cuts = 0;              // cut triangles in ws.batch
};

// Phase 1, the walk: breadth-first from the centre over the vertices inside
// the ball; each brings its star (half of each incident edge's term, a third
// of each incident triangle's area); the edges that leave the ball are kept
// with their inside end's, and around a non-manifold or inconsistent vertex
// the cut triangles it owns; at borders, the border edges in the ball.
void walk(Ball& b, Index v, bool compensate_borders) {
  const Mesh& mesh = b.mesh;
  const Adjacency& adj = b.adj;
  BallWorkspace& ws = b.ws;
  const Vec3* points = mesh.points.data();
  const Vec3 c = b.c;
  const double r2 = b.r2;
  const std::uint32_t in_mark = b.in_mark, out_mark = b.out_mark;
  std::uint32_t* stamp = ws.stamp.get();
  double t[6] = {0, 0, 0, 0, 0, 0};
  double area = 0;
  std::size_t inside_count = 0, crossing_count = 0, cut_count = 0;
  ws.border.clear();
  ws.queue[inside_count++] = v;
  stamp[v] = in_mark;
  for (std::size_t qi = 0; qi < inside_count; ++qi) {
    const Index u = ws.queue[qi];
    const VertexStar& st = b.data.stars[u];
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
      crossing[crossing_count++] = {u, w, adj.ring_edge[k], regular};  // edge u-w leaves the ball
    }
    if (!regular) {
      // Around a non-manifold or inconsistent edge the triangles the sphere
      // cuts come from u's own: u owns a cut triangle whose side leaving the
      // ball starts at u (the rule that phase 2 applies to regular ones).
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
      const std::vector<BorderEdge>& edges = b.data.border;
      for (std::size_t j = st.border_first; j < edges.size() && edges[j].u == u; ++j)
        if (!(stamp[edges[j].w] == in_mark && edges[j].w < u)) ws.border.push_back({&edges[j], 0.0});
    }
  }
  for (int k = 0; k < 6; ++k) b.t[k] = t[k];
  b.area = area;
  b.inside = inside_count;
  b.crossings = crossing_count;
  b.irregular_cuts = cut_count;
}

// Phase 2, the crossing edges: their exit parameters (in lanes), each edge's
// term of eq. 1 from the half its inside end's star brought to the part
// inside the ball, and the cut triangles set up for phase 3: those found
// around irregular vertices first, then one per crossing edge, the edge's
// triangle on the side where it runs inside -> outside. A cut triangle has
// exactly one such side, so it is taken once.
void clip_crossing_edges(Ball& b) {
  const Mesh& mesh = b.mesh;
  const Adjacency& adj = b.adj;
  BallWorkspace& ws = b.ws;
  const Vec3* points = mesh.points.data();
  const Vec3 c = b.c;
  const double r2 = b.r2;
  const std::uint32_t in_mark = b.in_mark;
  const std::uint32_t* stamp = ws.stamp.get();
  const std::size_t crossing_count = b.crossings, cut_count = b.irregular_cuts;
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
  // lie together from first_crossing[y], sorted by their outside end (a ring
  // is sorted, adjacency.hpp): past a few, a binary search (a vertex of high
  // valence would otherwise make each lookup linear in its valence).
  const BallWorkspace::Crossing* const crossing = ws.crossing.data();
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
  ws.batch.reserve(cut_count + crossing_count);
  if (ws.cut_face.size() < cut_count + crossing_count) ws.cut_face.resize(2 * (cut_count + crossing_count));
  Index* const cut_face = ws.cut_face.data();
  std::size_t n = 0;
  for (std::size_t i = 0; i < cut_count; ++i) {
    const BallWorkspace::Cut& cu = ws.cut[i];
    const Triangle& tri = mesh.triangles[cu.face];
    const Index pk = tri[cu.lone], pi = tri[kNext[cu.lone]], pj = tri[kNext[kNext[cu.lone]]];
    const double ti = cu.one_inside ? exit_of(pk, pi) : exit_of(pi, pk);
    const double tj = cu.one_inside ? exit_of(pk, pj) : exit_of(pj, pk);
    cut_face[n] = cu.face;
    ws.batch.set(n++, points[pk], points[pi], points[pj], cu.one_inside, ti, tj);
  }
  double t[6];
  for (int k = 0; k < 6; ++k) t[k] = b.t[k];
  for (std::size_t i = 0; i < crossing_count; ++i) {
    const auto [u, w, e, regular] = crossing[i];
    const double te = exit[i];
    const double s_e = (te - 0.5) * b.data.edge_weight[e];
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
    cut_face[n] = f;
    ws.batch.set(n++, points[pk], points[pi], points[pj], !x_in, x_in ? other : te, x_in ? te : other);
  }
  for (int k = 0; k < 6; ++k) b.t[k] = t[k];
  b.cuts = n;
}

// Phase 3, the cut triangles: their exact parts inside the ball (in lanes,
// CutTriangleBatch) replace the thirds of their areas that the stars of their
// vertices inside brought.
void clip_cut_triangles(Ball& b) {
  BallWorkspace& ws = b.ws;
  const std::size_t n = b.cuts;
  if (ws.cut_area.size() < 2 * n) ws.cut_area.resize(4 * n);  // areas inside, then whole
  double* const cut_area = ws.cut_area.data();
  double* const whole = cut_area + ws.cut_area.size() / 2;
  ws.batch.areas(n, b.c, b.radius, cut_area, whole);
  double area = b.area;
  for (std::size_t i = 0; i < n; ++i) area += cut_area[i] - (ws.batch.one_inside(i) ? 1 : 2) * (whole[i] / 3.0);
  b.area = area;
}

// The cut triangles of a ball by face: open addressing over ws.cut_face,
// filled only for a ball whose border edges have cut triangles.
class CutFaces {
 public:
  CutFaces(BallWorkspace& ws, std::size_t n) : face_(ws.cut_face.data()) {
    std::size_t size = 16;  // at most half full
    while (size < 2 * n) size *= 2;
    if (ws.face_slot.size() < size) ws.face_slot.resize(size);
    slot_ = ws.face_slot.data();
    mask_ = size - 1;
    std::fill_n(slot_, size, kNoFace);
    for (std::size_t m = 0; m < n; ++m) {
      std::size_t h = hash(face_[m]);
      while (slot_[h] != kNoFace) h = (h + 1) & mask_;
      slot_[h] = static_cast<Index>(m);
    }
  }
  // The index in the batch of face f, or kNoFace.
  Index find(Index f) const {
    for (std::size_t h = hash(f);; h = (h + 1) & mask_)
      if (slot_[h] == kNoFace || face_[slot_[h]] == f) return slot_[h];
  }

 private:
  std::size_t hash(Index f) const { return (static_cast<std::uint64_t>(f) * 0x9E3779B97F4A7C15ull >> 32) & mask_; }
  const Index* face_;
  Index* slot_;
  std::size_t mask_;
};

// Phase 4: T = the sum / |B|; along each border direction the estimate lacks
// the fraction c of |B| in the strip that has no dihedral angle (3/4 of the
// border triangle's part in the ball): that component is divided by (1 - c),
// c capped at 1/2 (corners, lone triangles).
BallTensor tensor_of(Ball& b) {
  BallTensor out;
  out.area = b.area;
  out.vertices = b.inside;
  if (!(b.area > 0)) return out;
  const double inv = 1.0 / b.area;
  const double* t = b.t;
  out.tensor << t[0], t[3], t[4], t[3], t[1], t[5], t[4], t[5], t[2];
  out.tensor *= inv;
  if (b.ws.border.empty()) return out;
  const Vec3* points = b.mesh.points.data();
  const std::uint32_t* stamp = b.ws.stamp.get();
  const std::uint32_t in = b.in_mark;
  std::optional<CutFaces> cut_faces;
  double missing = 0;
  for (auto& item : b.ws.border) {
    // Area inside the ball of the border triangle: the whole triangle's, or
    // phase 3's when the sphere cuts it (the same kernel on the same corners
    // and exit parameters as cut_triangle_ball_area would use).
    const Index face = item.edge->face;
    const Triangle& tri = b.mesh.triangles[face];
    double part;
    if (stamp[tri[0]] == in && stamp[tri[1]] == in && stamp[tri[2]] == in) {
      part = item.edge->whole;
    } else {
      if (!cut_faces) cut_faces.emplace(b.ws, b.cuts);
      const Index m = cut_faces->find(face);
      part = m != kNoFace ? b.ws.cut_area[m]
                          : cut_triangle_ball_area(points[tri[0]], points[tri[1]], points[tri[2]], b.c, b.radius);
    }
    missing += (item.strip = kBorderStripFraction * part) * inv;
  }
  const double cap = std::min(missing, kMaxBorderFraction);
  const double k = cap / (missing * (1 - cap));
  const Mat3 t0 = out.tensor;
  double o[9];  // out.tensor, column by column: summed in registers
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) o[i + 3 * j] = t0(i, j);
  for (const auto& item : b.ws.border) {
    const Vec3& d = item.edge->direction;
    const double s = (k * item.strip * inv) * d.dot(t0 * d);
    const double sd[3] = {s * d[0], s * d[1], s * d[2]};
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) o[i + 3 * j] += sd[i] * d[j];  // += s d dᵀ
  }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out.tensor(i, j) = o[i + 3 * j];
  return out;
}

// A flat ball (every vertex inside flat: every edge touching it has beta =
// 0) has T = 0, whose entries are sums of zeros; the principal curvatures of
// any zero tensor are the same, and |B| is not needed. Where the centre is
// flat, a walk that only counts the vertices inside is tried first; it stops
// at the first vertex that is not flat (its stamps are then discarded).
std::size_t flat_ball_vertices(Ball& b, Index v) {
  const Adjacency& adj = b.adj;
  BallWorkspace& ws = b.ws;
  const Vec3* points = b.mesh.points.data();
  const Vec3 c = b.c;
  const double r2 = b.r2;
  const std::uint32_t in_mark = b.in_mark, out_mark = b.out_mark;
  std::uint32_t* stamp = ws.stamp.get();
  std::size_t inside_count = 0;
  ws.queue[inside_count++] = v;
  stamp[v] = in_mark;
  for (std::size_t qi = 0; qi < inside_count; ++qi) {
    const Index u = ws.queue[qi];
    if (!b.data.stars[u].flat) return 0;
    const Index ring_begin = adj.ring_offset[u], ring_end = adj.ring_offset[u + 1];
    if (inside_count + (ring_end - ring_begin) > ws.queue.size()) ws.queue.resize(2 * (inside_count + ring_end - ring_begin));
    Index* queue = ws.queue.data();
    for (Index k = ring_begin; k < ring_end; ++k) {
      const Index w = adj.ring_vertex[k];
      const std::uint32_t s = stamp[w];
      if (s == in_mark || s == out_mark) continue;
      const bool in = (points[w] - c).squaredNorm() <= r2;  // the walk's test
      stamp[w] = in ? in_mark : out_mark;
      if (in) queue[inside_count++] = w;
    }
  }
  return inside_count;
}

void next_marks(BallWorkspace& ws) {
  if (ws.mark > std::numeric_limits<std::uint32_t>::max() - 4) {
    std::fill_n(ws.stamp.get(), ws.vertices, 0u);
    ws.mark = 0;
  }
  ws.mark += 2;
}

}  // namespace

BallTensor curvature_tensor_at(const Mesh& mesh, const Adjacency& adj, const BallData& data, Index v,
                               double radius, BallWorkspace& ws, bool compensate_borders) {
  next_marks(ws);
  Ball b{mesh, adj, data, ws, mesh.points[v], radius, radius * radius, ws.mark, ws.mark + 1};
  if (data.stars[v].flat) {
    BallTensor out;
    if ((out.vertices = flat_ball_vertices(b, v)) > 0) return out;
    next_marks(ws);
    b.in_mark = ws.mark;
    b.out_mark = ws.mark + 1;
  }
  walk(b, v, compensate_borders);
  clip_crossing_edges(b);
  clip_cut_triangles(b);
  return tensor_of(b);
}

}  // namespace tpdm
