// An experiment for issue 17, item 2 (not part of the library; docs/performance.md, twelfth session):
// eq. 1 for every vertex through patches, each patch a group of nearby centres that share one local
// copy of the mesh around them (positions side by side, each vertex's neighbours as a bitset), so that
// a ball's vertex set comes from one vectorised inside test and a flood over bitsets instead of the
// walk's per-edge stamps and distance tests. It gives the same balls as the walk (eq. 1's set: the
// vertices inside, connected to the centre through vertices inside) and the same terms, summed in
// another order. Measured slower than the walk; kept so that the figures can be reproduced.
//
//   ./build/bench/tpdm_patch_walk_experiment [vertices=1000000] [rounds=3]
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>
#include <x86intrin.h>

#include "ball_geometry.hpp"
#include "ball_walk.hpp"
#include "bumpy_torus.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/curvature_tensor.hpp"

namespace tpdm {
namespace {

using Word = std::uint64_t;

// Time stamp counts per section, summed over the threads.
enum Section {
  kCentres, kLocalMesh, kSlots, kBitsets, kInside, kFlood, kStars, kExits, kCrossings, kCuts, kEigen, kSections
};
const char* const kSectionName[kSections] = {
    "patch: its centres",  "patch: local mesh", "patch: ring slots",          "patch: bitsets",
    "ball: inside test",   "ball: flood",       "ball: stars, crossing list", "ball: exit terms",
    "ball: crossing edges", "ball: cut triangles", "eigen-decomposition"};
std::uint64_t section_ticks[kSections];

// A directed edge u -> w of the local mesh, u in the patch.
struct Slot {
  std::uint32_t w;        // local index of w
  std::uint32_t x;        // local index of the third vertex of the triangle on the side u -> w
  std::uint32_t slot_ux;  // the slot of u -> x
  std::uint32_t slot_xw;  // the slot of x -> w (x in the patch)
  double weight;          // beta / |e|
};

// The local mesh of a patch: P, the vertices within R of the seed reachable from its centres through
// such vertices (every ball of a centre lies in P), then F, the other ends of P's rings (outside every ball).
struct LocalMesh {
  std::vector<Index> global;  // local -> global
  std::vector<double> px, py, pz;
  std::vector<std::uint8_t> in_p;
  std::vector<std::uint32_t> ring;  // slots of local vertex i: ring[i] .. ring[i + 1] (none for F)
  std::vector<Slot> slots;
  std::vector<Word> neighbours;  // words per local vertex (P only)
  std::vector<Word> not_p, inside, set, frontier;
  std::vector<double> exit_at;   // per slot, this ball's exit parameter (crossing slots only)
  std::vector<std::uint32_t> cross_u, cross_slot;
  std::vector<std::uint32_t> local_of;  // global -> local (where stamped)
  std::vector<Index> centres;
  std::size_t words = 0;
};

template <int W>
void flood_words(const Word* neighbours, const Word* inside, Word* set) {
  Word s[W], f[W], in[W];
  for (int j = 0; j < W; ++j) s[j] = f[j] = set[j], in[j] = inside[j];
  for (;;) {
    Word acc[W] = {};
    for (int wd = 0; wd < W; ++wd)
      for (Word g = f[wd]; g; g &= g - 1) {
        const Word* nb = neighbours + (wd * 64 + std::countr_zero(g)) * W;
        for (int j = 0; j < W; ++j) acc[j] |= nb[j];
      }
    Word any = 0;
    for (int j = 0; j < W; ++j) f[j] = acc[j] & in[j] & ~s[j], s[j] |= f[j], any |= f[j];
    if (!any) break;
  }
  for (int j = 0; j < W; ++j) set[j] = s[j];
}

// set: the centre's bit on entry, its ball's vertices on return.
void flood(std::size_t words, const Word* neighbours, const Word* inside, Word* set) {
  switch (words) {
    case 1: return flood_words<1>(neighbours, inside, set);
    case 2: return flood_words<2>(neighbours, inside, set);
    case 3: return flood_words<3>(neighbours, inside, set);
    case 4: return flood_words<4>(neighbours, inside, set);
    case 5: return flood_words<5>(neighbours, inside, set);
    case 6: return flood_words<6>(neighbours, inside, set);
    case 7: return flood_words<7>(neighbours, inside, set);
    case 8: return flood_words<8>(neighbours, inside, set);
    default: return flood_words<16>(neighbours, inside, set);
  }
}

// The walk's inside test for every local vertex, 64 to a word.
__attribute__((target_clones("avx512f", "avx2", "default"))) void inside_test(std::size_t n, const double* px,
                                                                            const double* py, const double* pz,
                                                                            const Vec3& c, double r2, Word* inside) {
  for (std::size_t wd = 0; wd * 64 < n; ++wd) {
    Word m = 0;
    const std::size_t e = std::min<std::size_t>(64, n - wd * 64);
    const double *x = px + wd * 64, *y = py + wd * 64, *z = pz + wd * 64;
    for (std::size_t b = 0; b < e; ++b) {
      const double dx = x[b] - c[0], dy = y[b] - c[1], dz = z[b] - c[2];
      m |= Word(dx * dx + dy * dy + dz * dz <= r2) << b;
    }
    inside[wd] = m;
  }
}

bool has(const Word* bits, std::uint32_t i) { return bits[i >> 6] >> (i & 63) & 1; }

// The local mesh of the centres in L.centres around seed p; false where it does not apply (a vertex
// on a border, irregular or flat, or more than 1024 local vertices): those centres are walked.
bool build_local_mesh(const Mesh& mesh, const Adjacency& adj, const BallData& data, const Vec3& p, double R2,
                      BallWorkspace& ws, LocalMesh& L, std::uint64_t* ticks, std::uint64_t& last) {
  auto tick = [&](Section s) {
    const std::uint64_t t = __rdtsc();
    ticks[s] += t - last;
    last = t;
  };
  const Vec3* points = mesh.points.data();
  std::uint32_t* stamp = ws.stamp.get();
  const std::uint32_t mark = ws.mark += 2;
  L.global.clear();
  L.in_p.clear();
  for (Index c : L.centres) {
    stamp[c] = mark;
    L.local_of[c] = static_cast<std::uint32_t>(L.global.size());
    L.global.push_back(c);
    L.in_p.push_back(1);
  }
  for (std::size_t q = 0; q < L.global.size(); ++q) {
    if (!L.in_p[q]) continue;
    const Index u = L.global[q];
    const VertexStar& st = data.stars[u];
    if (st.on_border || !st.regular || st.flat || L.global.size() > 1024) return false;
    for (Index k = adj.ring_offset[u]; k < adj.ring_offset[u + 1]; ++k) {
      const Index w = adj.ring_vertex[k];
      if (stamp[w] == mark) continue;
      stamp[w] = mark;
      L.local_of[w] = static_cast<std::uint32_t>(L.global.size());
      L.global.push_back(w);
      L.in_p.push_back((points[w] - p).squaredNorm() <= R2);
    }
  }
  const std::size_t n = L.global.size();
  if (n > 1024) return false;
  tick(kLocalMesh);
  L.words = n <= 512 ? (n + 63) / 64 : 16;
  L.px.resize(n), L.py.resize(n), L.pz.resize(n);
  L.ring.assign(n + 1, 0);
  L.slots.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& q = points[L.global[i]];
    L.px[i] = q[0], L.py[i] = q[1], L.pz[i] = q[2];
    L.ring[i] = static_cast<std::uint32_t>(L.slots.size());
    if (!L.in_p[i]) continue;
    const Index u = L.global[i];
    for (Index k = adj.ring_offset[u]; k < adj.ring_offset[u + 1]; ++k) {
      const Index w = adj.ring_vertex[k], e = adj.ring_edge[k];
      const Triangle& tri = mesh.triangles[adj.edge_faces[e][u > w]];  // the side u -> w
      const Index x = tri[0] + tri[1] + tri[2] - u - w;
      L.slots.push_back({L.local_of[w], L.local_of[x], 0, 0, data.edge_weight[e]});
    }
  }
  L.ring[n] = static_cast<std::uint32_t>(L.slots.size());
  auto slot_of = [&](std::uint32_t a, std::uint32_t b) {
    for (std::uint32_t k = L.ring[a]; k < L.ring[a + 1]; ++k)
      if (L.slots[k].w == b) return k;
    return ~std::uint32_t{0};
  };
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = L.ring[i]; k < L.ring[i + 1]; ++k) {
      Slot& s = L.slots[k];
      s.slot_ux = slot_of(i, s.x);
      s.slot_xw = L.in_p[s.x] ? slot_of(s.x, s.w) : ~std::uint32_t{0};
    }
  tick(kSlots);
  L.neighbours.assign(n * L.words, 0);
  L.not_p.assign(L.words, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!L.in_p[i]) L.not_p[i >> 6] |= Word(1) << (i & 63);
    for (std::uint32_t k = L.ring[i]; k < L.ring[i + 1]; ++k)
      L.neighbours[i * L.words + (L.slots[k].w >> 6)] |= Word(1) << (L.slots[k].w & 63);
  }
  L.inside.assign(L.words, 0), L.set.assign(L.words, 0), L.frontier.assign(L.words, 0);
  L.exit_at.resize(L.slots.size());
  L.cross_u.resize(L.slots.size()), L.cross_slot.resize(L.slots.size());
  tick(kBitsets);
  return true;
}

struct Counts {
  long patched = 0, walked = 0, patches = 0, local_vertices = 0;
};

CurvatureField curvature_by_patches(const Mesh& mesh, const Adjacency& adj, double radius, Counts& counts) {
  constexpr double kSeedRadius = 0.5;    // centres of a patch: within 0.5 r of its seed
  constexpr std::size_t kMinCentres = 6;  // fewer: walked
  constexpr std::size_t kChunk = 16384;   // consecutive vertices grouped into patches together
  const std::size_t nv = mesh.points.size();
  const BallData data = ball_data(mesh, adj);
  CurvatureField field;
  field.kmin.assign(nv, 0.0);
  field.kmax.assign(nv, 0.0);
  field.dmin.resize(nv);
  field.dmax.resize(nv);
  field.ball_size.assign(nv, 0);
  const Vec3* points = mesh.points.data();
  const double r2 = radius * radius, rho = kSeedRadius * radius, rho2 = rho * rho;
  const double R = (radius + rho) * (1 + 1e-9), R2 = R * R;
  const std::size_t chunks = (nv + kChunk - 1) / kChunk;
  long patched = 0, walked = 0, patches = 0, local_vertices = 0;
#pragma omp parallel reduction(+ : patched, walked, patches, local_vertices)
  {
    BallWorkspace ws(nv);
    LocalMesh L;
    L.local_of.resize(nv);
    std::vector<std::uint8_t> assigned(kChunk);
    std::vector<Mat3> tensor;
    std::vector<Vec3> normal;
    std::vector<Index> vertex;
    std::vector<Principal> principal;
    std::vector<double> lanes;
    std::uint64_t ticks[kSections] = {}, last = __rdtsc();
    auto tick = [&](Section s) {
      const std::uint64_t t = __rdtsc();
      ticks[s] += t - last;
      last = t;
    };
    auto flush = [&] {
      principal.resize(vertex.size());
      principal_curvatures(vertex.size(), tensor.data(), normal.data(), principal.data());
      for (std::size_t i = 0; i < vertex.size(); ++i) {
        const Index v = vertex[i];
        field.kmin[v] = principal[i].kmin, field.kmax[v] = principal[i].kmax;
        field.dmin[v] = principal[i].dmin, field.dmax[v] = principal[i].dmax;
      }
      tensor.clear(), normal.clear(), vertex.clear();
    };
    auto emit = [&](Index v, const Mat3& t, std::size_t size) {
      field.ball_size[v] = static_cast<std::uint32_t>(size);
      tensor.push_back(t);
      normal.push_back(vertex_normal(mesh, adj, v));
      vertex.push_back(v);
      if (vertex.size() == 64) flush();
      tick(kEigen);
    };
    auto walk = [&](Index v) {
      const BallTensor b = curvature_tensor_at(mesh, adj, data, v, radius, ws, true);
      emit(v, b.tensor, b.vertices);
      ++walked;
    };
#pragma omp for schedule(dynamic, 1)
    for (std::size_t ch = 0; ch < chunks; ++ch) {
      const std::size_t begin = ch * kChunk, end = std::min(nv, begin + kChunk);
      std::fill(assigned.begin(), assigned.end(), 0);
      for (std::size_t s = begin; s < end; ++s) {
        if (assigned[s - begin]) continue;
        assigned[s - begin] = 1;
        if (adj.face_offset[s] == adj.face_offset[s + 1]) {
          field.dmin[s] = Vec3::UnitX(), field.dmax[s] = Vec3::UnitY();
          continue;
        }
        // The patch's centres: the chunk's unassigned vertices within rho of s, connected to s through them.
        last = __rdtsc();
        const Vec3 p = points[s];
        std::uint32_t* stamp = ws.stamp.get();
        const std::uint32_t mark = ws.mark += 2;
        L.centres.assign(1, static_cast<Index>(s));
        stamp[s] = mark;
        for (std::size_t q = 0; q < L.centres.size(); ++q)
          for (Index k = adj.ring_offset[L.centres[q]]; k < adj.ring_offset[L.centres[q] + 1]; ++k) {
            const Index w = adj.ring_vertex[k];
            if (w < begin || w >= end || assigned[w - begin] || stamp[w] == mark) continue;
            stamp[w] = mark;
            if ((points[w] - p).squaredNorm() > rho2 || adj.face_offset[w] == adj.face_offset[w + 1]) continue;
            assigned[w - begin] = 1;
            L.centres.push_back(w);
          }
        tick(kCentres);
        if (L.centres.size() < kMinCentres || !build_local_mesh(mesh, adj, data, p, R2, ws, L, ticks, last)) {
          for (Index c : L.centres) walk(c);
          continue;
        }
        ++patches;
        local_vertices += static_cast<long>(L.global.size());
        const std::size_t n = L.global.size(), words = L.words;
        Word *inside = L.inside.data(), *set = L.set.data();
        auto pos = [&](std::uint32_t i) { return Vec3(L.px[i], L.py[i], L.pz[i]); };
        for (std::uint32_t ci = 0; ci < L.centres.size(); ++ci) {
          const Index v = L.centres[ci];
          const Vec3 c = points[v];
          inside_test(n, L.px.data(), L.py.data(), L.pz.data(), c, r2, inside);
          Word escaped = 0;  // not expected (F lies outside every ball): walked if it happens
          for (std::size_t wd = 0; wd < words; ++wd) escaped |= inside[wd] & L.not_p[wd];
          tick(kInside);
          if (escaped) {
            walk(v);
            continue;
          }
          std::fill_n(set, words, 0);
          set[ci >> 6] |= Word(1) << (ci & 63);
          flood(words, L.neighbours.data(), inside, set);
          tick(kFlood);
          // The stars of the vertices inside, in local order; the edges that leave the ball.
          double t[6] = {0, 0, 0, 0, 0, 0}, area = 0;
          std::size_t count = 0, nc = 0;
          for (std::size_t wd = 0; wd < words; ++wd)
            for (Word f = set[wd]; f; f &= f - 1) {
              const std::uint32_t u = static_cast<std::uint32_t>(wd * 64 + std::countr_zero(f));
              const VertexStar& st = data.stars[L.global[u]];
              for (int k = 0; k < 6; ++k) t[k] += st.tensor[k];
              area += st.area;
              ++count;
              Word out = 0;
              const Word* nb = L.neighbours.data() + u * words;
              for (std::size_t j = 0; j < words; ++j) out |= nb[j] & ~set[j];
              if (!out) continue;
              for (std::uint32_t k = L.ring[u]; k < L.ring[u + 1]; ++k)
                if (!has(set, L.slots[k].w)) L.cross_u[nc] = u, L.cross_slot[nc++] = k;
            }
          tick(kStars);
          if (lanes.size() < 6 * nc) lanes.resize(12 * nc);
          double *dx = lanes.data(), *dy = dx + nc, *dz = dy + nc, *qb = dz + nc, *qa = qb + nc, *qc = qa + nc;
          for (std::size_t i = 0; i < nc; ++i) {
            const ExitTerms q = exit_terms(pos(L.cross_u[i]), pos(L.slots[L.cross_slot[i]].w), c, r2);
            dx[i] = q.d[0], dy[i] = q.d[1], dz[i] = q.d[2], qb[i] = q.b, qa[i] = q.a, qc[i] = q.c;
          }
          exit_parameters(nc, qb, qa, qc, qb);
          for (std::size_t i = 0; i < nc; ++i) L.exit_at[L.cross_slot[i]] = qb[i];
          tick(kExits);
          // Each crossing edge's term clipped to the ball, and its cut triangle (as the walk's phase 2).
          ws.batch.reserve(nc);
          for (std::size_t i = 0; i < nc; ++i) {
            const Slot& sl = L.slots[L.cross_slot[i]];
            const std::uint32_t u = L.cross_u[i], w = sl.w, x = sl.x;
            const double te = qb[i], s_e = (te - 0.5) * sl.weight;
            t[0] += s_e * dx[i] * dx[i], t[1] += s_e * dy[i] * dy[i], t[2] += s_e * dz[i] * dz[i];
            t[3] += s_e * dx[i] * dy[i], t[4] += s_e * dx[i] * dz[i], t[5] += s_e * dy[i] * dz[i];
            const bool x_in = has(set, x);
            const double other = x_in ? L.exit_at[sl.slot_xw] : L.exit_at[sl.slot_ux];
            ws.batch.set(i, pos(x_in ? w : u), pos(x_in ? x : w), pos(x_in ? u : x), !x_in, x_in ? other : te,
                         x_in ? te : other);
          }
          tick(kCrossings);
          if (ws.cut_area.size() < 2 * nc) ws.cut_area.resize(4 * nc);
          double* const cut_area = ws.cut_area.data();
          double* const whole = cut_area + ws.cut_area.size() / 2;
          ws.batch.areas(nc, c, radius, cut_area, whole);
          for (std::size_t i = 0; i < nc; ++i)
            area += cut_area[i] - (ws.batch.one_inside(i) ? 1 : 2) * (whole[i] / 3.0);
          Mat3 T;
          T << t[0], t[3], t[4], t[3], t[1], t[5], t[4], t[5], t[2];
          T = area > 0 ? Mat3(T / area) : Mat3::Zero();
          tick(kCuts);
          emit(v, T, count);
          ++patched;
        }
      }
    }
    flush();
#pragma omp critical
    for (int i = 0; i < kSections; ++i) section_ticks[i] += ticks[i];
  }
  counts = {patched, walked, patches, local_vertices};
  return field;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace
}  // namespace tpdm

int main(int argc, char** argv) {
  using namespace tpdm;
  const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 1000000;
  const int rounds = argc > 2 ? std::stoi(argv[2]) : 3;
  const Mesh mesh = bench::bumpy_torus_of_size(n);
  const Adjacency adj = build_adjacency(mesh);
  const double radius = 0.005 * box_diagonal(mesh);
  std::printf("%zu vertices, radius ratio 0.005; the walk (curvature_tensors) and the patches, alternately\n",
              mesh.points.size());
  for (int round = 0; round < rounds; ++round) {
    auto t0 = std::chrono::steady_clock::now();
    const CurvatureField walk = curvature_tensors(mesh, adj, radius);
    const double walk_s = seconds_since(t0);
    std::fill(std::begin(section_ticks), std::end(section_ticks), 0);
    Counts counts;
    t0 = std::chrono::steady_clock::now();
    const CurvatureField patch = curvature_by_patches(mesh, adj, radius, counts);
    const double patch_s = seconds_since(t0);
    double dk = 0, dk_small = 0;  // largest |difference| / |kmax| and / |kmin| (where kmin > 1e-3 kmax)
    std::size_t sizes = 0, bits = 0;
    for (std::size_t v = 0; v < walk.size(); ++v) {
      const double s = std::max(std::abs(walk.kmax[v]), 1e-300);
      dk = std::max({dk, std::abs(walk.kmin[v] - patch.kmin[v]) / s, std::abs(walk.kmax[v] - patch.kmax[v]) / s});
      if (std::abs(walk.kmin[v]) > 1e-3 * s)
        dk_small = std::max(dk_small, std::abs(walk.kmin[v] - patch.kmin[v]) / std::abs(walk.kmin[v]));
      sizes += walk.ball_size[v] != patch.ball_size[v];
      bits += walk.kmin[v] != patch.kmin[v] || walk.kmax[v] != patch.kmax[v];
    }
    std::printf("walk %.3f s, patches %.3f s (%ld centres in %ld patches of %.1f local vertices, %ld walked); "
                "ball sizes differing: %zu; curvatures: %zu differ, by at most %.2e of kmax, %.2e of kmin\n",
                walk_s, patch_s, counts.patched, counts.patches,
                counts.patches ? double(counts.local_vertices) / counts.patches : 0.0, counts.walked, sizes, bits, dk,
                dk_small);
  }
  std::printf("time stamp counts per centre (both threads, last round):\n");
  for (int s = 0; s < kSections; ++s)
    std::printf("  %-28s %7.0f\n", kSectionName[s], double(section_ticks[s]) / double(mesh.points.size()));
}
