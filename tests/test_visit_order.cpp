// The walks on a mesh whose file lists its vertices in no local order run on a
// renumbered copy (src/visit_order.hpp): the same numbers as the mesh in a
// local order, to rounding, in the file's order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "pairs.hpp"
#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/batch.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/fmpd.hpp"
#include "tpdm/io.hpp"
#include "tpdm/msdm2.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/surface_distance.hpp"
#include "pair_structures.hpp"
#include "unchanged_balls.hpp"
#include "visit_order.hpp"

using namespace tpdm;
using namespace tpdm::test;

namespace {

// A fixed shuffle of n vertices: perm[new] = old.
std::vector<Index> shuffle_of(std::size_t n, std::uint64_t seed) {
  std::vector<Index> perm(n);
  std::iota(perm.begin(), perm.end(), Index{0});
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(seed));
  return perm;
}

// m with vertex perm[k] stored at k; the triangles in their order, or
// shuffled too (`triangles`).
Mesh shuffled(const Mesh& m, const std::vector<Index>& perm, bool triangles = false) {
  Mesh out;
  std::vector<Index> to_new(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) out.points.push_back(m.points[perm[k]]), to_new[perm[k]] = Index(k);
  for (const Triangle& t : m.triangles) out.triangles.push_back({to_new[t[0]], to_new[t[1]], to_new[t[2]]});
  if (triangles) std::shuffle(out.triangles.begin(), out.triangles.end(), std::mt19937_64(11));
  return out;
}

double bumps(double u, double v) { return 1 + 0.15 * std::sin(5 * u) * std::cos(3 * v); }

// |a - b| within tol of the larger of |a|, |b| and floor.
void expect_close(double a, double b, double tol, double floor, const char* what, std::size_t v) {
  EXPECT_LE(std::abs(a - b), tol * std::max({std::abs(a), std::abs(b), floor})) << what << " at " << v;
}

// Every number of two pair results the same, bit for bit.
void expect_same_bits(const PairResult& a, const PairResult& b) {
  ASSERT_EQ(a.tpdm.has_value(), b.tpdm.has_value());
  if (a.tpdm) {
    EXPECT_EQ(a.tpdm->tpdm, b.tpdm->tpdm);
    EXPECT_EQ(a.tpdm->ltpdm, b.tpdm->ltpdm);
    EXPECT_EQ(a.tpdm->distance, b.tpdm->distance);
  }
  ASSERT_EQ(a.msdm2.has_value(), b.msdm2.has_value());
  if (a.msdm2) {
    EXPECT_EQ(a.msdm2->msdm2, b.msdm2->msdm2);
    EXPECT_EQ(a.msdm2->reverse, b.msdm2->reverse);
    EXPECT_EQ(a.msdm2->local, b.msdm2->local);
    EXPECT_EQ(a.msdm2->local_reverse, b.msdm2->local_reverse);
  }
  ASSERT_EQ(a.fmpd.has_value(), b.fmpd.has_value());
  if (a.fmpd) {
    EXPECT_EQ(a.fmpd->unclamped, b.fmpd->unclamped);
    EXPECT_EQ(a.fmpd->local_reference, b.fmpd->local_reference);
    EXPECT_EQ(a.fmpd->local_distorted, b.fmpd->local_distorted);
  }
  ASSERT_EQ(a.distances.has_value(), b.distances.has_value());
  if (a.distances) {
    EXPECT_EQ(a.distances->hausdorff, b.distances->hausdorff);
    EXPECT_EQ(a.distances->rms, b.distances->rms);
  }
}

}  // namespace

TEST(VisitOrder, ShuffledVerticesAreRecognisedAndTheUsualOrdersAreLocal) {
  const Mesh torus_mesh = torus(1.0, 0.4, 120, 60), sphere = icosphere(1.0, 4);
  const Mesh bimba = read_mesh(std::string(TPDM_REPO_DATA) + "/bimba.off");
  const Mesh cow = read_mesh(std::string(TPDM_TEST_DATA) + "/cow.off");
  for (const Mesh* m : {&torus_mesh, &sphere, &bimba, &cow}) {
    EXPECT_TRUE(detail::vertex_order_is_local(*m)) << m->points.size();
    const Mesh s = shuffled(*m, shuffle_of(m->points.size(), 5), true);
    const Adjacency adj = build_adjacency(s);
    EXPECT_FALSE(detail::vertex_order_is_local(s)) << m->points.size();
    // The breadth-first order is a permutation, and local.
    const std::vector<Index> order = detail::breadth_first_order(adj);
    std::vector<Index> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<Index> all(s.points.size());
    std::iota(all.begin(), all.end(), Index{0});
    EXPECT_EQ(sorted, all);
    EXPECT_TRUE(detail::vertex_order_is_local(detail::renumbered(s, order).mesh)) << m->points.size();
  }
}

TEST(VisitOrder, TheOrderDependsOnTheConnectivityAloneAndKeepsUnreferencedVerticesLast) {
  // Two meshes of the same triangles get the same order (their walks then
  // read the same rings: the unchanged balls stay the same bits).
  const Mesh ref = torus(1.0, 0.4, 60, 30), dist = noisy(ref, 0.01);
  const std::vector<Index> perm = shuffle_of(ref.points.size(), 3);
  Mesh a = shuffled(ref, perm), b = shuffled(dist, perm);
  a.points.push_back(Vec3(9, 9, 9));  // unreferenced
  b.points.push_back(Vec3(8, 8, 8));
  const std::vector<Index> oa = detail::breadth_first_order(build_adjacency(a));
  EXPECT_EQ(oa, detail::breadth_first_order(build_adjacency(b)));
  EXPECT_EQ(oa.back(), Index(a.points.size() - 1));
  const detail::Renumbered r = detail::renumbered(a, oa);
  for (std::size_t k = 0; k < oa.size(); ++k) ASSERT_EQ(r.mesh.points[k], a.points[oa[k]]);
  // The same triangles, each with its corners renumbered in its own order.
  std::vector<Triangle> expected, got = r.mesh.triangles;
  std::vector<Index> to_new(oa.size());
  for (std::size_t k = 0; k < oa.size(); ++k) to_new[oa[k]] = Index(k);
  for (const Triangle& t : a.triangles) expected.push_back({to_new[t[0]], to_new[t[1]], to_new[t[2]]});
  std::sort(expected.begin(), expected.end()), std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);
}

TEST(VisitOrder, ThePairsOrderIsBreadthFirstOverTheTrianglesAndTheSameOnAnyThreadCount) {
  // spatial_breadth_first_order (a pair's renumbering): a permutation, each
  // component together, every vertex but a component's first sharing a
  // triangle with a vertex before it, unreferenced vertices last in index
  // order; a local order; the same on one and two threads. On two tori apart
  // (two components), shuffled, with two unreferenced vertices.
  Mesh m = torus(1.0, 0.4, 80, 40, 0.0, bumps);
  const Mesh second = torus(1.0, 0.4, 30, 15);
  const Index offset = Index(m.points.size());
  for (const Vec3& p : second.points) m.points.push_back(p + Vec3(5, 0, 0));
  for (const Triangle& t : second.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  m = shuffled(m, shuffle_of(m.points.size(), 4), true);
  m.points.push_back(Vec3(9, 9, 9));
  m.points.insert(m.points.begin() + 0, Vec3(-9, 9, 9));  // unreferenced, at index 0: every corner moves up by one
  for (Triangle& t : m.triangles)
    for (Index& v : t) ++v;
  set_thread_count(1);
  const std::vector<Index> order = detail::spatial_breadth_first_order(m);
  set_thread_count(2);
  EXPECT_EQ(detail::spatial_breadth_first_order(m), order);
  set_thread_count(0);
  const std::size_t n = m.points.size();
  ASSERT_EQ(order.size(), n);
  std::vector<Index> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<Index> all(n);
  std::iota(all.begin(), all.end(), Index{0});
  ASSERT_EQ(sorted, all);
  EXPECT_EQ(order[n - 2], Index(0));
  EXPECT_EQ(order[n - 1], Index(n - 1));
  std::vector<Index> position(n);
  for (std::size_t k = 0; k < n; ++k) position[order[k]] = Index(k);
  const Adjacency adj = build_adjacency(m);
  std::size_t starts = 0;
  for (std::size_t k = 0; k + 2 < n; ++k) {
    const auto ring = adj.neighbours(order[k]);
    const bool after_one = std::any_of(ring.begin(), ring.end(), [&](Index w) { return position[w] < k; });
    starts += !after_one;
    if (!after_one) {  // a component starts: none of its vertices came before
      for (std::size_t j = 0; j < k; ++j)
        for (Index w : adj.neighbours(order[j])) ASSERT_LT(position[w], k) << j;
    }
  }
  EXPECT_EQ(starts, 2u);
  EXPECT_TRUE(detail::vertex_order_is_local(detail::renumbered(m, order).mesh));
}

TEST(VisitOrder, CurvatureOfAShuffledMeshIsThatOfTheMeshInItsOwnOrder) {
  // A bumpy torus, an open hemisphere (borders) and a sphere with a flipped
  // triangle, a fin (non-manifold edges) and an unreferenced vertex, vertices
  // and triangles shuffled: every vertex's curvatures as in the file's own
  // order, to rounding (the sums of a ball are taken in another order), its
  // ball the same vertices; the same bits on one and two threads.
  Mesh defective = icosphere(1.0, 4);
  std::swap(defective.triangles[0][1], defective.triangles[0][2]);
  const Triangle t = defective.triangles[100];
  defective.points.push_back(0.6 * (defective.points[t[0]] + defective.points[t[1]]));
  defective.triangles.push_back({t[0], t[1], Index(defective.points.size() - 1)});
  defective.points.push_back(Vec3(3, 3, 3));
  const Mesh meshes[] = {torus(1.0, 0.4, 120, 60, 0.0, bumps), hemisphere(1.0, 30, 80), defective};
  for (const Mesh& m : meshes) {
    const std::vector<Index> perm = shuffle_of(m.points.size(), 9);
    const Mesh s = shuffled(m, perm, true);
    const Adjacency adj = build_adjacency(s);
    ASSERT_FALSE(detail::vertex_order_is_local(s));
    const double radius = 0.15;
    const CurvatureField a = curvature_tensors(m, radius);
    ASSERT_GT(std::accumulate(a.ball_size.begin(), a.ball_size.end(), 0.0) / double(m.points.size()), 12);
    set_thread_count(1);
    const CurvatureField one = curvature_tensors(s, adj, radius);
    set_thread_count(2);
    const CurvatureField b = curvature_tensors(s, adj, radius);
    set_thread_count(0);
    EXPECT_EQ(one.kmin, b.kmin);
    EXPECT_EQ(one.kmax, b.kmax);
    const double scale = std::abs(a.kmax[0]) + 1;
    for (std::size_t k = 0; k < perm.size(); ++k) {
      const Index v = perm[k];
      ASSERT_EQ(b.ball_size[k], a.ball_size[v]) << v;
      expect_close(b.kmin[k], a.kmin[v], 1e-12, scale, "kmin", v);
      expect_close(b.kmax[k], a.kmax[v], 1e-12, scale, "kmax", v);
      if (a.kmax[v] - a.kmin[v] > 1e-3 * scale)  // distinct curvatures: the directions are defined
        EXPECT_NEAR(std::abs(b.dmax[k].dot(a.dmax[v])), 1.0, 1e-9) << v;
    }
  }
}

TEST(VisitOrder, KeptBallsOfAShuffledPairAreTheFieldComputedAfresh) {
  // The balls that no moved vertex reaches are taken from the other mesh's
  // field; on a shuffled pair (the same shuffle) too, bit for bit.
  const Mesh ref = torus(1.0, 0.4, 120, 60, 0.0, bumps);
  Mesh dist = ref;
  for (Vec3& p : dist.points)
    if (p[0] > 0.8) p += 0.002 * p.normalized();
  const std::vector<Index> perm = shuffle_of(ref.points.size(), 4);
  const Mesh a = shuffled(ref, perm), b = shuffled(dist, perm);
  const Adjacency adj = build_adjacency(a);
  ASSERT_FALSE(detail::vertex_order_is_local(a));
  const double radius = 0.15;
  const CurvatureField fa = curvature_tensors(a, adj, radius);
  const std::vector<std::uint8_t> kept = detail::unchanged_balls(a, adj, b, radius);
  ASSERT_GT(std::count(kept.begin(), kept.end(), 1), 1000);
  ASSERT_GT(std::count(kept.begin(), kept.end(), 0), 1000);
  const CurvatureField fresh = curvature_tensors(b, adj, radius);
  const CurvatureField reused = detail::curvature_tensors(b, adj, radius, {}, fa, kept);
  EXPECT_EQ(fresh.kmin, reused.kmin);
  EXPECT_EQ(fresh.kmax, reused.kmax);
  EXPECT_EQ(fresh.ball_size, reused.ball_size);
}

TEST(VisitOrder, CompareAndMsdm2OfAShuffledPairAreThoseOfThePairInItsOwnOrder) {
  // The same shuffle of both meshes, the triangles in their order (the tie
  // rules of the matchings go by index): TPDM, MSDM2 both ways and every
  // per-vertex value as for the pair in its own order, to rounding.
  const Mesh ref = torus(1.0, 0.4, 120, 60, 0.0, bumps), dist = noisy(ref, 0.004);
  const std::vector<Index> perm = shuffle_of(ref.points.size(), 2);
  const Mesh a = shuffled(ref, perm), b = shuffled(dist, perm);
  ASSERT_FALSE(detail::vertex_order_is_local(a));
  CompareOptions o;
  o.details = true;
  o.radius_ratio = 0.04;  // balls of about 30 vertices
  const CompareResult x = compare(ref, dist, o), y = compare(a, b, o);
  ASSERT_GT(x.mean_ball_vertices, 20);
  EXPECT_NEAR(y.tpdm, x.tpdm, 1e-12 * x.tpdm);
  Msdm2Options mo;
  mo.scales = 2, mo.radius_first = 0.01, mo.radius_step = 0.005;  // balls of a few dozen vertices
  const Msdm2Result mx = msdm2(ref, dist, mo), my = msdm2(a, b, mo);
  EXPECT_NEAR(my.msdm2, mx.msdm2, 1e-12 * mx.msdm2);
  EXPECT_NEAR(my.reverse, mx.reverse, 1e-12 * mx.reverse);
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const Index v = perm[k];
    expect_close(y.ltpdm[k], x.ltpdm[v], 1e-10, 1e-3, "ltpdm", v);
    EXPECT_EQ(y.distance[k], x.distance[v]) << v;  // the matching itself is not renumbered
    expect_close(my.local[k], mx.local[v], 1e-10, 1e-3, "msdm2", v);
    expect_close(my.local_reverse[k], mx.local_reverse[v], 1e-10, 1e-3, "msdm2 reverse", v);
  }
}

TEST(VisitOrder, SurfaceDistancesOfShuffledMeshesAreThoseOfTheirSamplesSearchedAlone) {
  // Vertices and triangles shuffled: the triangles and vertices are visited
  // in space order; every sample's distance is still its own (the same
  // maximum, the sums to rounding), with and without shared connectivity,
  // and the same bits on one and two threads.
  const Mesh a0 = torus(2.0, 0.7, 60, 28), c0 = torus(2.0, 0.7, 41, 19, 0.3);
  const std::vector<Index> perm = shuffle_of(a0.points.size(), 8);
  const Mesh a = shuffled(a0, perm, true), shared = shuffled(noisy(a0, 0.02), perm, true);
  const Mesh other = shuffled(c0, shuffle_of(c0.points.size(), 6), true);
  ASSERT_EQ(a.triangles, shared.triangles);
  for (const Mesh* m : {&a, &other}) {
    EXPECT_FALSE(detail::vertex_order_is_local(*m));
    EXPECT_FALSE(detail::triangle_order_is_local(*m));
  }
  EXPECT_TRUE(detail::vertex_order_is_local(a0));
  EXPECT_TRUE(detail::triangle_order_is_local(a0));
  for (const Mesh* b : {&shared, &other})
    for (int k : {0, 1, 4}) {
      SamplingOptions so;
      so.samples_per_face = k;
      set_thread_count(1);
      const SurfaceDistance one = surface_distance(a, *b, so);
      set_thread_count(2);
      const SurfaceDistance d = surface_distance(a, *b, so);
      set_thread_count(0);
      EXPECT_EQ(one.ab.rms, d.ab.rms) << k;
      EXPECT_EQ(one.ba.rms, d.ba.rms) << k;
      const SurfaceIndex ia(a), ib(*b);
      const OneSidedDistance ab = one_sided_distance(sample_surface(a, so), ib);
      const OneSidedDistance ba = one_sided_distance(sample_surface(*b, so), ia);
      EXPECT_EQ(d.ab.hausdorff, ab.hausdorff) << k;
      EXPECT_EQ(d.ba.hausdorff, ba.hausdorff) << k;
      EXPECT_NEAR(d.ab.rms, ab.rms, 1e-12 * ab.rms) << k;
      EXPECT_NEAR(d.ba.rms, ba.rms, 1e-12 * ba.rms) << k;
      EXPECT_EQ(d.ab.samples, ab.samples) << k;
    }
}

TEST(VisitOrder, APairInNoLocalOrderGivesTheMetricsOfItsFiles) {
  // compare_pair and run_pairs (for each reference) renumber the meshes
  // once for every metric: TPDM, MSDM2, FMPD, Hausdorff, RMS, and every
  // per-vertex value, are those of each metric on the meshes as given (to
  // rounding; the same samples, the same triangle on a tie of the matchings,
  // which MSDM2's interpolation follows), with the distorted mesh of the same
  // triangles, of other triangles and as many vertices, or of fewer vertices
  // (then as it is).
  const TempDir dir;
  const Mesh ref0 = torus(1.0, 0.4, 120, 60, 0.0, bumps);
  const std::vector<Index> perm = shuffle_of(ref0.points.size(), 5);
  const Mesh same0 = shuffled(noisy(ref0, 0.004), perm, true);
  Mesh flip0 = same0;  // other triangles, the same vertices
  std::reverse(flip0.triangles.begin(), flip0.triangles.end());
  for (Triangle& t : flip0.triangles) std::rotate(t.begin(), t.begin() + 1, t.end());
  const Mesh coarse0 = torus(1.0, 0.4, 97, 47, 0.1, bumps);
  write_mesh(shuffled(ref0, perm, true), dir.file("ref.ply"));
  write_mesh(same0, dir.file("same.ply"));
  write_mesh(flip0, dir.file("flip.ply"));
  write_mesh(shuffled(coarse0, shuffle_of(coarse0.points.size(), 6), true), dir.file("coarse.ply"));
  const Mesh ref = read_mesh(dir.file("ref.ply"));
  ASSERT_TRUE(detail::renumbered_reference(ref).has_value());
  ASSERT_FALSE(detail::renumbered_reference(ref0).has_value());
  PairOptions po;
  po.metrics = {MetricKind::tpdm, MetricKind::msdm2, MetricKind::fmpd, MetricKind::hausdorff, MetricKind::rms};
  po.compare.details = true;
  po.compare.radius_ratio = 0.04;
  po.msdm2.scales = 2, po.msdm2.radius_first = 0.01, po.msdm2.radius_step = 0.005;
  po.sampling.samples_per_face = 3;
  const std::vector<std::string> names = {"same.ply", "flip.ply", "coarse.ply"};
  std::vector<PairRow> rows;
  for (const std::string& name : names) rows.push_back({dir.file("ref.ply"), dir.file(name), {}, 0});
  PairRun run;
  run.keep_per_vertex = true;
  const std::vector<PairResult> batch = run_pairs(rows, po, run);
  for (std::size_t i = 0; i < names.size(); ++i) {
    SCOPED_TRACE(names[i]);
    const Mesh dist = read_mesh(dir.file(names[i]));
    const PairResult one = compare_pair(ref, dist, po);
    set_thread_count(1);
    const PairResult single = compare_pair(ref, dist, po);
    set_thread_count(0);
    EXPECT_EQ(single.tpdm->tpdm, one.tpdm->tpdm);
    EXPECT_EQ(single.msdm2->reverse, one.msdm2->reverse);
    EXPECT_EQ(single.distances->rms, one.distances->rms);
    // The command's compare_pair_in_place: the same bits, and the meshes as given again.
    {
      Mesh a = ref, b = dist;
      expect_same_bits(compare_pair_in_place(a, b, po), one);
      EXPECT_EQ(a.points, ref.points);
      EXPECT_EQ(a.triangles, ref.triangles);
      EXPECT_EQ(b.points, dist.points);
      EXPECT_EQ(b.triangles, dist.triangles);
      // run_pairs' PairReference::compare_in_place: the bits of compare.
      const PairReference held(ref, po);
      Mesh c = dist;
      expect_same_bits(held.compare_in_place(c), held.compare(dist));
      EXPECT_EQ(c.points, dist.points);
      EXPECT_EQ(c.triangles, dist.triangles);
    }
    // The meshes as given (a prepared reference and MSDM2's stages renumber alone).
    const CompareResult t = compare(PreparedReference(ref, po.compare), dist);
    const SurfaceDistance s = surface_distance(ref, dist, po.sampling);
    const Msdm2Result m = detail::msdm2(ref, dist, po.msdm2, nullptr);
    const FmpdResult f = fmpd(ref, dist, po.fmpd);
    // compare and msdm2 called alone: each stage renumbers for itself.
    PairResult direct;
    direct.tpdm = compare(ref, dist, po.compare);
    direct.msdm2 = msdm2(ref, dist, po.msdm2);
    direct.distances = s, direct.fmpd = f;
    for (const PairResult* r : {&one, &batch[i], static_cast<const PairResult*>(&direct)}) {
      ASSERT_TRUE(r->error.empty()) << r->error;
      EXPECT_NEAR(r->tpdm->tpdm, t.tpdm, 1e-12 * t.tpdm);
      EXPECT_EQ(r->distances->hausdorff, s.hausdorff);
      EXPECT_NEAR(r->distances->rms, s.rms, 1e-12 * s.rms);
      EXPECT_EQ(r->distances->ab.samples, s.ab.samples);
      EXPECT_NEAR(r->msdm2->msdm2, m.msdm2, 1e-12 * m.msdm2);
      EXPECT_NEAR(r->msdm2->reverse, m.reverse, 1e-12 * m.reverse);
      EXPECT_NEAR(r->fmpd->unclamped, f.unclamped, 1e-12 * f.unclamped);
      ASSERT_EQ(r->tpdm->ltpdm.size(), ref.points.size());
      for (std::size_t v = 0; v < ref.points.size(); ++v) {
        expect_close(r->tpdm->ltpdm[v], t.ltpdm[v], 1e-10, 1e-3, "ltpdm", v);
        expect_close(r->tpdm->rw_kappa[v], t.rw_kappa[v], 1e-10, 1e-3, "rw_kappa", v);
        expect_close(r->tpdm->distance[v], t.distance[v], 1e-12, 1e-6, "distance", v);
        expect_close(r->msdm2->local_reverse[v], m.local_reverse[v], 1e-10, 1e-3, "msdm2 reverse", v);
        // sums that cancel: an absolute tolerance
        expect_close(r->fmpd->local_reference[v], f.local_reference[v], 1e-10, 1e-2, "fmpd", v);
      }
      ASSERT_EQ(r->msdm2->local.size(), dist.points.size());
      for (std::size_t v = 0; v < dist.points.size(); ++v) {
        expect_close(r->msdm2->local[v], m.local[v], 1e-10, 1e-3, "msdm2", v);
        expect_close(r->fmpd->local_distorted[v], f.local_distorted[v], 1e-10, 1e-2, "fmpd distorted", v);
      }
    }
  }
}
