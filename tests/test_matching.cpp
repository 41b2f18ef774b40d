// Closest-point projection against brute force.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <random>

#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/matching.hpp"
#include <cmath>

using namespace tpdm;

TEST(Matching, ClosestPointOnTriangleRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  std::array<double, 3> w;
  EXPECT_DOUBLE_EQ(closest_point_on_triangle(Vec3(0.2, 0.2, 1), a, b, c, w), 1.0);
  EXPECT_NEAR(w[0], 0.6, 1e-15);
  EXPECT_NEAR(w[1], 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(closest_point_on_triangle(Vec3(-1, -1, 0), a, b, c, w), 2.0);
  EXPECT_EQ(w, (std::array<double, 3>{1, 0, 0}));
  EXPECT_DOUBLE_EQ(closest_point_on_triangle(Vec3(0.5, -2, 0), a, b, c, w), 4.0);
  EXPECT_EQ(w, (std::array<double, 3>{0.5, 0.5, 0}));
  EXPECT_DOUBLE_EQ(closest_point_on_triangle(Vec3(1, 1, 0), a, b, c, w), 0.5);
  EXPECT_NEAR(w[1], 0.5, 1e-15);
  EXPECT_NEAR(w[2], 0.5, 1e-15);
  EXPECT_EQ(closest_point_on_triangle(b, a, b, c, w), 0.0);
  EXPECT_EQ(w, (std::array<double, 3>{0, 1, 0}));
}

// The index pairs consecutive triangles that share an edge: the torus as
// generated (pairs), its triangles shuffled (hardly any), and each triangle
// after a degenerate one that shares a single corner twice (never a pair);
// the same with oriented boxes (which the soup's needles get by default).
TEST(Matching, AgreesWithBruteForce) {
  const Mesh torus = test::torus(2.0, 0.7, 40, 20);
  Mesh shuffled = torus;
  std::mt19937 rng(7);
  std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), rng);
  Mesh soup = torus;
  soup.triangles.clear();
  for (const Triangle& t : torus.triangles) {
    soup.triangles.push_back({t[0], t[0], static_cast<Index>(rng() % torus.points.size())});
    soup.triangles.push_back(t);
  }
  std::uniform_real_distribution<double> u(-3.5, 3.5);
  for (const Mesh* m : {&torus, static_cast<const Mesh*>(&shuffled), static_cast<const Mesh*>(&soup)})
    for (const SearchBoxes boxes : {SearchBoxes::axis_aligned, SearchBoxes::oriented}) {
      const SurfaceIndex index(*m, {}, boxes);
      for (int q = 0; q < 1000; ++q) {
        const Vec3 p(u(rng), u(rng), 0.4 * u(rng));
        double best = std::numeric_limits<double>::infinity();
        Index best_face = 0;
        for (Index f = 0; f < m->triangles.size(); ++f) {
          std::array<double, 3> w;
          const auto& t = m->triangles[f];
          const double d2 = closest_point_on_triangle(p, m->points[t[0]], m->points[t[1]], m->points[t[2]], w);
          if (d2 < best) {
            best = d2;
            best_face = f;
          }
        }
        const SurfacePoint sp = index.closest(p);
        EXPECT_EQ(sp.distance, std::sqrt(best)) << "query " << q;
        EXPECT_EQ(sp.face, best_face) << "query " << q;  // ties go to the smaller index, like the loop
        const auto& t = m->triangles[sp.face];
        const Vec3 x = sp.bary[0] * m->points[t[0]] + sp.bary[1] * m->points[t[1]] + sp.bary[2] * m->points[t[2]];
        EXPECT_NEAR((x - p).norm(), sp.distance, 1e-12);
      }
    }
}

TEST(Matching, VerticesProjectOntoThemselvesExactly) {
  const Mesh m = test::icosphere(1.0, 3);
  const SurfaceIndex index(m);
  const auto matches = project_points(index, m.points);
  for (Index v = 0; v < m.points.size(); ++v) {
    ASSERT_EQ(matches[v].distance, 0.0);
    const auto& t = m.triangles[matches[v].face];
    int hits = 0;
    for (int k = 0; k < 3; ++k)
      if (t[k] == v) {
        EXPECT_EQ(matches[v].bary[k], 1.0);
        ++hits;
      }
    EXPECT_EQ(hits, 1);
  }
}

TEST(Matching, MaximumDistanceLimitsTheSearch) {
  const Mesh m = test::icosphere(1.0, 2);
  const SurfaceIndex index(m);
  EXPECT_TRUE(std::isinf(index.closest(Vec3(0, 0, 3), 1.0).distance));
  EXPECT_NEAR(index.closest(Vec3(0, 0, 3), 2.5).distance, 2.0, 1e-12);
}

namespace {

// Each vertex of m moved by `shift` and a uniform jitter in [-jitter, jitter]
// per coordinate, and its distance to the vertex: a bound on its distance to m.
struct MovedVertices {
  std::vector<Vec3> points;
  std::vector<double> bounds;
};
MovedVertices moved_vertices(const Mesh& m, const Vec3& shift, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  MovedVertices r;
  for (const Vec3& p : m.points) {
    r.points.push_back(p + shift + Vec3(u(rng), u(rng), u(rng)));
    r.bounds.push_back((r.points.back() - p).norm());
  }
  return r;
}

}  // namespace

TEST(Matching, DistanceBoundsGiveTheSameAnswer) {
  const Mesh m = test::torus(2.0, 0.7, 40, 20);
  // Any surface point bounds the distance: here the vertex itself, or none.
  auto [q, bounds] = moved_vertices(m, Vec3::Zero(), 0.05, 3);
  for (std::size_t v = 0; v < bounds.size(); v += 3) bounds[v] = std::numeric_limits<double>::infinity();
  const SurfaceIndex index(m);
  const auto plain = project_points(index, q);
  const auto bounded = project_points(index, q, {}, bounds);
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_EQ(bounded[i].face, plain[i].face);
    EXPECT_EQ(bounded[i].distance, plain[i].distance);
    EXPECT_EQ(bounded[i].bary, plain[i].bary);
  }
}

// Points of a copy moved as a whole, each bounded by its own vertex (far
// against the surface it meets): the neighbour's triangle shortens the
// search; the same answers, ties to the preferred vertex included.
TEST(Matching, BoundsOfACopyMovedAsAWholeGiveTheSameAnswer) {
  const Mesh m = test::torus(2.0, 0.7, 120, 60);
  auto [q, bounds] = moved_vertices(m, Vec3(0.3, 0.2, 0.0), 0.01, 5);
  q[17] = m.points[17];  // on its own vertex: a tie among its triangles, to the preferred one
  bounds[17] = 0;
  const SurfaceIndex index(m);
  for (bool prefer : {false, true}) {
    const auto bounded = project_points(index, q, {}, bounds, prefer);
    for (std::size_t i = 0; i < q.size(); ++i) {
      // Each point searched alone, without a bound.
      const SurfacePoint plain = index.closest(q[i], std::numeric_limits<double>::infinity(),
                                               prefer ? static_cast<Index>(i) : kNoVertex);
      EXPECT_EQ(bounded[i].distance, plain.distance) << i;
      EXPECT_EQ(bounded[i].face, plain.face) << i;
      EXPECT_EQ(bounded[i].bary, plain.bary) << i;
    }
    EXPECT_EQ(bounded[17].distance, 0.0);
  }
}

// A point left on its own vertex is matched among that vertex's triangles
// without a search (project_points with the target's adjacency): the same
// face, weights and distance as the search, ties (a coincident twin
// component, tie keys) included.
TEST(Matching, PointsOnTheirOwnVertexGetTheSearchsAnswer) {
  const Mesh one = test::torus(2.0, 0.7, 30, 14);
  Mesh m = one;  // a twin: every vertex has another at the same place
  const Index n = static_cast<Index>(one.points.size());
  m.points.insert(m.points.end(), one.points.begin(), one.points.end());
  for (const Triangle& t : one.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  std::vector<Vec3> q = m.points;
  std::vector<double> bounds(q.size(), 0.0);
  for (std::size_t v = 0; v < q.size(); v += 3) {  // a third moved: searched
    q[v] += Vec3(0.01, -0.02, 0.015);
    bounds[v] = (q[v] - m.points[v]).norm();
  }
  const Adjacency adj = build_adjacency(m);
  std::vector<Index> reversed(m.triangles.size());
  for (std::size_t f = 0; f < reversed.size(); ++f) reversed[f] = static_cast<Index>(reversed.size() - 1 - f);
  for (const std::vector<Index>& keys : {std::vector<Index>{}, reversed}) {
    const SurfaceIndex index(m, keys);
    const auto searched = project_points(index, q, {}, bounds, true);
    const auto local = project_points(index, q, {}, bounds, true, &adj);
    for (std::size_t i = 0; i < q.size(); ++i) {
      EXPECT_EQ(local[i].face, searched[i].face) << i;
      EXPECT_EQ(local[i].bary, searched[i].bary) << i;
      EXPECT_EQ(local[i].distance, searched[i].distance) << i;
    }
    // An unmoved vertex lands on its own triangles, not its twin's.
    const Triangle& t = m.triangles[local[n + 1].face];
    EXPECT_TRUE(t[0] == n + 1 || t[1] == n + 1 || t[2] == n + 1);
    EXPECT_EQ(local[n + 1].distance, 0.0);
  }
}

TEST(Matching, ClosestSquaredDistanceIsTheSquareOfTheClosestPoints) {
  // The same search: its square root is closest's distance, bit for bit, the
  // face the same; nothing within the bound leaves the face alone.
  const Mesh m = test::torus(2.0, 0.7, 30, 15);
  const SurfaceIndex index(m);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const SurfacePoint sp = index.closest(p);
    Index face = 0;
    const double d2 = index.closest_squared_distance(p, std::numeric_limits<double>::infinity(), &face);
    EXPECT_EQ(std::sqrt(d2), sp.distance);
    EXPECT_EQ(face, sp.face);
    Index untouched = 7;
    EXPECT_TRUE(std::isinf(index.closest_squared_distance(p, 0.5 * sp.distance, &untouched)));
    EXPECT_EQ(untouched, 7u);
  }
}

namespace {

// The cylinder of test::surfaces with one row, 48 around (96 slivers 40 times
// as long as wide), along the diagonal (1, 1, 1): every sliver's axis-aligned
// box holds most of the cylinder.
Mesh diagonal_cylinder() {
  Mesh m = test::cylinder(0.1, 4.0, 48, 1);
  const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), Vec3(1, 1, 1)).toRotationMatrix();
  for (Vec3& p : m.points) p = r * p;
  return m;
}

// n triangles around the edge (0, 0, 0)-(0, 0, 1), the pages of a book to
// the circle of radius 1 at height 0.5: well-shaped triangles, packed
// around the spine.
Mesh book(int n) {
  Mesh m;
  m.points = {Vec3(0, 0, 0), Vec3(0, 0, 1)};
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / n;
    m.points.emplace_back(std::cos(a), std::sin(a), 0.5);
    m.triangles.push_back({0, 1, static_cast<Index>(2 + i)});
  }
  return m;
}

}  // namespace

TEST(Matching, AutomaticBoxesAreOrientedWhereTheAxisAlignedOnesPileUp) {
  EXPECT_TRUE(SurfaceIndex(test::fan(3000, 0.5)).oriented());
  EXPECT_TRUE(SurfaceIndex(diagonal_cylinder()).oriented());
  EXPECT_TRUE(SurfaceIndex(book(2000)).oriented());
  EXPECT_GT(SurfaceIndex(book(2000), {}, SearchBoxes::axis_aligned).boxes_at_surface_points(), 300);
  EXPECT_LT(SurfaceIndex(test::torus(2.0, 0.7, 40, 20)).boxes_at_surface_points(), 16);
  EXPECT_FALSE(SurfaceIndex(test::fan(24, 0.5)).oriented());  // 24 triangles of a hub: well shaped enough
  EXPECT_FALSE(SurfaceIndex(test::torus(2.0, 0.7, 40, 20)).oriented());
  EXPECT_FALSE(SurfaceIndex(test::icosphere(1.0, 3)).oriented());
  EXPECT_FALSE(SurfaceIndex(test::cylinder(0.1, 4.0, 48, 60)).oriented());
  EXPECT_FALSE(SurfaceIndex(Mesh{}).oriented());
  EXPECT_TRUE(SurfaceIndex(test::torus(2.0, 0.7, 40, 20), {}, SearchBoxes::oriented).oriented());
  EXPECT_FALSE(SurfaceIndex(test::fan(3000, 0.5), {}, SearchBoxes::axis_aligned).oriented());
}

// Oriented boxes give the search's answer: the same face, weights and
// distance as the axis-aligned boxes for points near the surface and far
// from it, with and without bounds, tie preferences (a coincident twin) and
// tie keys; triangles_near holds every triangle within its radius.
TEST(Matching, OrientedBoxesGiveTheAxisAlignedAnswer) {
  Mesh twin = test::torus(2.0, 0.7, 24, 12);
  const Index n = static_cast<Index>(twin.points.size());
  const std::size_t nf = twin.triangles.size();
  twin.points.insert(twin.points.end(), twin.points.begin(), twin.points.end());
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle t = twin.triangles[f];
    twin.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  }
  const Mesh meshes[] = {test::fan(2000, 0.5), diagonal_cylinder(), book(600), twin};
  std::mt19937 rng(9);
  for (const Mesh& m : meshes) {
    std::vector<Index> reversed(m.triangles.size());
    for (std::size_t f = 0; f < reversed.size(); ++f) reversed[f] = static_cast<Index>(reversed.size() - 1 - f);
    Vec3 lo = m.points[0], hi = m.points[0];
    for (const Vec3& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double size = (hi - lo).norm();
    std::uniform_real_distribution<double> near(-0.003 * size, 0.003 * size), any(-0.7 * size, 0.7 * size);
    for (const std::vector<Index>& keys : {std::vector<Index>{}, reversed}) {
      const SurfaceIndex aligned(m, keys, SearchBoxes::axis_aligned), oriented(m, keys, SearchBoxes::oriented);
      ASSERT_TRUE(oriented.oriented());
      ASSERT_FALSE(aligned.oriented());
      for (std::size_t v = 0; v < m.points.size(); v += 3) {
        const Vec3 moved = m.points[v] + Vec3(near(rng), near(rng), near(rng));
        const Vec3 far = 0.5 * (lo + hi) + Vec3(any(rng), any(rng), any(rng));
        const Index prefer = static_cast<Index>(v);
        for (const Vec3& p : {m.points[v], moved, far}) {
          const double bound = (p - m.points[v]).norm() * (1 + 1e-9);
          for (const double b : {std::numeric_limits<double>::infinity(), bound, 0.5 * bound})
            for (const Index pref : {kNoVertex, prefer}) {
              const SurfacePoint x = aligned.closest(p, b, pref), y = oriented.closest(p, b, pref);
              ASSERT_EQ(x.face, y.face) << v;
              ASSERT_EQ(x.bary, y.bary) << v;
              ASSERT_EQ(x.distance, y.distance) << v;
            }
        }
      }
      // Every triangle within the radius is in triangles_near; a limit stops it past that many.
      std::vector<Index> out, all;
      std::uniform_real_distribution<double> radius(0, 0.2 * size);
      for (int q = 0; q < 40; ++q) {
        const Vec3 p = m.points[rng() % m.points.size()] + Vec3(near(rng), near(rng), near(rng));
        const double r = radius(rng);
        for (const SurfaceIndex* index : {&aligned, &oriented}) {
          index->triangles_near(p, r, all);
          std::vector<std::uint8_t> in(m.triangles.size(), 0);
          for (Index f : all) in[f] = 1;
          for (Index f = 0; f < m.triangles.size(); ++f) {
            const Triangle& t = m.triangles[f];
            std::array<double, 3> w;
            if (closest_point_on_triangle(p, m.points[t[0]], m.points[t[1]], m.points[t[2]], w) <= r * r)
              ASSERT_TRUE(in[f]) << q << " " << f;
          }
          index->triangles_near(p, r, out, 10);
          if (all.size() > 10) {
            EXPECT_GT(out.size(), 10u);
            EXPECT_LE(out.size(), 12u);  // at most one box's triangles past it
          } else {
            EXPECT_EQ(out.size(), all.size());
          }
          EXPECT_LE(out.size(), all.size());
        }
      }
    }
  }
}
