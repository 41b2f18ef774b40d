// What the metrics of one pair share (src/pair_structures.hpp): one
// connectivity for two meshes of the same triangles, each index built once,
// nothing for a third mesh; and compare_pair with several metrics, which
// shares them, gives each metric's value alone to the last bit (TPDM's too,
// whose matching uses the distorted mesh's shared index; MSDM2's and FMPD's
// with a prepared reference, whose connectivity they adopt).
#include <gtest/gtest.h>

#include "pair_structures.hpp"
#include "pairs.hpp"
#include "surfaces.hpp"
#include "tpdm/batch.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;

TEST(PairStructures, SameTrianglesShareOneConnectivityAndEachIndexIsBuiltOnce) {
  const Mesh ref = torus(1.0, 0.4, 40, 20), dist = noisy(ref, 0.002), other = torus(1.0, 0.4, 30, 20);
  detail::PairStructures same(ref, dist);
  const Adjacency* a = same.adjacency(dist);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(same.adjacency(ref), a);  // the distorted mesh's, built first, serves the reference
  EXPECT_EQ(a->edge_count(), build_adjacency(ref).edge_count());
  const SurfaceIndex* i = same.index(ref);
  ASSERT_NE(i, nullptr);
  EXPECT_EQ(same.index(ref), i);
  EXPECT_NE(same.index(dist), i);
  EXPECT_EQ(same.adjacency(other), nullptr);  // not one of the pair
  EXPECT_EQ(same.index(other), nullptr);
  EXPECT_FALSE(same.holds(other));

  detail::PairStructures different(ref, other);
  EXPECT_NE(different.adjacency(ref), different.adjacency(other));
  EXPECT_EQ(different.adjacency(other)->edge_count(), build_adjacency(other).edge_count());
}

TEST(PairStructures, AnAdoptedConnectivityServesItsMeshAndOneOfTheSameTriangles) {
  const Mesh ref = torus(1.0, 0.4, 40, 20), dist = noisy(ref, 0.002), other = torus(1.0, 0.4, 30, 20);
  const Adjacency built = build_adjacency(ref);
  detail::PairStructures same(ref, dist);
  same.adopt(ref, built);
  EXPECT_EQ(same.adjacency(ref), &built);
  EXPECT_EQ(same.adjacency(dist), &built);
  detail::PairStructures different(ref, other);
  different.adopt(ref, built);
  EXPECT_EQ(different.adjacency(ref), &built);
  EXPECT_NE(different.adjacency(other), &built);  // its own
  EXPECT_EQ(different.adjacency(other)->edge_count(), build_adjacency(other).edge_count());
  different.adopt(other, built);  // one it has already: kept
  EXPECT_NE(different.adjacency(other), &built);
}

TEST(PairStructures, MetricsTogetherGiveEachMetricsValueAlone) {
  const Mesh torus_ref = torus(1.0, 0.4, 60, 30);
  const Mesh bimba = read_mesh(TPDM_REPO_DATA "/bimba.off");
  const Mesh deformed = read_mesh(TPDM_TEST_DATA "/bimba_deformed.obj");
  struct Pair {
    const Mesh& reference;
    Mesh distorted;
  };
  // A reference with a triangle of zero area (on an edge's midpoint): the
  // prepared reference is a cleaned copy, whose connectivity is not this mesh's.
  Mesh flawed = torus_ref;
  flawed.points.push_back((flawed.points[0] + flawed.points[1]) / 2);
  flawed.triangles.push_back({0, static_cast<Index>(flawed.points.size() - 1), 1});
  for (const Pair& p : {Pair{torus_ref, noisy(torus_ref, 0.003)}, Pair{bimba, deformed}, Pair{flawed, noisy(flawed, 0.003)}}) {
    PairOptions o;
    o.metrics = {MetricKind::tpdm, MetricKind::msdm2, MetricKind::fmpd, MetricKind::hausdorff, MetricKind::rms};
    const PairResult r = compare_pair(p.reference, p.distorted, o);
    const PreparedReference prepared(p.reference, o.compare);
    const PairResult rp = compare_pair(p.reference, p.distorted, o, &prepared);
    const CompareResult t = compare(p.reference, p.distorted, o.compare);
    const Msdm2Result m = msdm2(p.reference, p.distorted, o.msdm2);
    const FmpdResult f = fmpd(p.reference, p.distorted, o.fmpd);
    const SurfaceDistance d = surface_distance(p.reference, p.distorted, o.sampling);
    ASSERT_TRUE(r.tpdm && rp.tpdm && r.msdm2 && r.fmpd && r.distances);
    EXPECT_EQ(r.tpdm->tpdm, t.tpdm);  // its matching on the shared index of the distorted mesh
    EXPECT_EQ(r.tpdm->ltpdm, t.ltpdm);
    EXPECT_EQ(rp.tpdm->ltpdm, t.ltpdm);  // and with a prepared reference, whose connectivity MSDM2 and FMPD take
    ASSERT_TRUE(rp.msdm2 && rp.fmpd);
    EXPECT_EQ(rp.msdm2->local, m.local);
    EXPECT_EQ(rp.msdm2->local_reverse, m.local_reverse);
    EXPECT_EQ(rp.fmpd->unclamped, f.unclamped);
    EXPECT_EQ(rp.fmpd->local_reference, f.local_reference);
    EXPECT_EQ(rp.fmpd->local_distorted, f.local_distorted);
    EXPECT_EQ(r.msdm2->msdm2, m.msdm2);
    EXPECT_EQ(r.msdm2->reverse, m.reverse);
    EXPECT_EQ(r.msdm2->local, m.local);
    EXPECT_EQ(r.fmpd->unclamped, f.unclamped);
    EXPECT_EQ(r.fmpd->local_distorted, f.local_distorted);
    EXPECT_EQ(r.distances->hausdorff, d.hausdorff);
    EXPECT_EQ(r.distances->rms, d.rms);
    EXPECT_EQ(r.distances->ab.mean, d.ab.mean);
    EXPECT_EQ(r.distances->ba.mean, d.ba.mean);
  }
}
