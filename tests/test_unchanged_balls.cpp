// The balls of eq. 1 that two meshes of the same triangles share
// (src/unchanged_balls.cpp): a ball kept is one no moved vertex can reach,
// and a field that keeps them is the field computed afresh, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/parallel.hpp"
#include "unchanged_balls.hpp"

using namespace tpdm;
using namespace tpdm::test;

namespace {

// m with the vertices beyond x > cut moved by up to `amount` (deterministic).
Mesh moved_beyond(const Mesh& m, double cut, double amount) {
  Mesh out = m;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (Vec3& p : out.points)
    if (p[0] > cut) p += Vec3(u(rng), u(rng), u(rng));
  return out;
}

double longest_edge(const Mesh& m, const Adjacency& adj) {
  double longest = 0;
  for (const auto& e : adj.edge_vertices) longest = std::max(longest, (m.points[e[0]] - m.points[e[1]]).norm());
  return longest;
}

// A sphere with a flipped triangle and a fin (inconsistent and non-manifold edges).
Mesh defective_sphere() {
  Mesh m = icosphere(1.0, 3);
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const Triangle t = m.triangles[100];
  m.points.push_back(0.6 * (m.points[t[0]] + m.points[t[1]]));  // a short fin: its edges bound the reach
  m.triangles.push_back({t[0], t[1], static_cast<Index>(m.points.size() - 1)});
  return m;
}

void expect_same_field(const CurvatureField& a, const CurvatureField& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t v = 0; v < a.size(); ++v) {
    ASSERT_EQ(a.kmin[v], b.kmin[v]) << v;
    ASSERT_EQ(a.kmax[v], b.kmax[v]) << v;
    ASSERT_EQ(a.dmin[v], b.dmin[v]) << v;
    ASSERT_EQ(a.dmax[v], b.dmax[v]) << v;
    ASSERT_EQ(a.ball_size[v], b.ball_size[v]) << v;
  }
}

}  // namespace

TEST(UnchangedBalls, KeptBallsAreOutOfReachOfEveryMovedVertexAndGiveTheFieldComputedAfresh) {
  // Closed, open (border compensation) and defective meshes, part of each
  // moved, at a small and a large radius.
  const Mesh meshes[] = {torus(1.0, 0.4, 80, 40), hemisphere(1.0, 20, 48), defective_sphere()};
  for (const Mesh& a : meshes) {
    const Adjacency adj = build_adjacency(a);
    const Mesh b = moved_beyond(a, 0.3, 0.01);
    for (double r : {0.05, 0.3}) {
      const std::vector<std::uint8_t> unchanged = detail::unchanged_balls(a, adj, b, r);
      ASSERT_EQ(unchanged.size(), a.points.size());
      // The promise itself, by brute force: no moved vertex within r + the longest edge.
      const double reach = r + longest_edge(a, adj);
      std::size_t kept = 0;
      for (std::size_t v = 0; v < a.points.size(); ++v) {
        if (!unchanged[v]) continue;
        ++kept;
        for (std::size_t w = 0; w < a.points.size(); ++w)
          if (a.points[w] != b.points[w]) ASSERT_GT((a.points[w] - a.points[v]).norm(), reach) << v << " " << w;
      }
      if (r < 0.1) EXPECT_GT(kept, a.points.size() / 10);  // the fields below keep something
      EXPECT_LT(kept, a.points.size()) << r;
      for (bool borders : {true, false}) {
        const CurvatureOptions o{borders};
        const CurvatureField known = curvature_tensors(a, adj, r, o);
        expect_same_field(detail::curvature_tensors(b, adj, r, o, known, unchanged), curvature_tensors(b, adj, r, o));
      }
    }
  }
}

TEST(UnchangedBalls, AnIdenticalCopyKeepsEveryBallAndAGlobalDistortionNone) {
  const Mesh a = torus(1.0, 0.4, 60, 30);
  const Adjacency adj = build_adjacency(a);
  const std::vector<std::uint8_t> all = detail::unchanged_balls(a, adj, a, 0.2);
  EXPECT_EQ(std::count(all.begin(), all.end(), 1), static_cast<std::ptrdiff_t>(a.points.size()));
  // Every vertex moved: nothing to keep.
  EXPECT_TRUE(detail::unchanged_balls(a, adj, moved_beyond(a, -10, 1e-3), 0.2).empty());
}

TEST(UnchangedBalls, MeshesFarFromUnitSizeAreComputedWhole) {
  // Computed on a scaled copy, such a mesh's field takes nothing from `known`
  // (here a field of zeros, which no ball of this torus has).
  Mesh a = torus(1.0, 0.4, 60, 30);
  for (Vec3& p : a.points) p *= 1e15;
  const Adjacency adj = build_adjacency(a);
  const Mesh b = moved_beyond(a, 0.3e15, 1e13);
  const std::vector<std::uint8_t> unchanged = detail::unchanged_balls(a, adj, b, 2e14);
  ASSERT_GT(std::count(unchanged.begin(), unchanged.end(), 1), 0);
  CurvatureField zeros = curvature_tensors(a, adj, 2e14);
  std::fill(zeros.kmin.begin(), zeros.kmin.end(), 0.0);
  std::fill(zeros.kmax.begin(), zeros.kmax.end(), 0.0);
  expect_same_field(detail::curvature_tensors(b, adj, 2e14, {}, zeros, unchanged), curvature_tensors(b, adj, 2e14));
}

TEST(UnchangedBalls, CompareOfALocalDistortionIsTheSameWithAPreparedReferenceAndAnyThreadCount) {
  // compare keeps the reference's balls where nothing moved; the prepared
  // reference's path and the one-off path agree to the last bit, on 1 and 2 threads.
  const Mesh ref = torus(1.0, 0.4, 120, 60), dist = moved_beyond(ref, 0.5, 0.004);
  set_thread_count(1);
  const CompareResult one = compare(ref, dist);
  set_thread_count(2);
  const CompareResult two = compare(ref, dist);
  const PreparedReference prepared(ref);
  const CompareResult again = compare(prepared, dist);
  set_thread_count(0);
  EXPECT_GT(one.tpdm, 0);
  EXPECT_EQ(one.tpdm, two.tpdm);
  EXPECT_EQ(one.ltpdm, two.ltpdm);
  EXPECT_EQ(one.ltpdm, again.ltpdm);
  // Where no ball changed, the local distance is exactly 0 (the same tensors, the same matching).
  std::size_t zeros = 0;
  for (double x : one.ltpdm) zeros += x == 0;
  EXPECT_GT(zeros, ref.points.size() / 4);
}
