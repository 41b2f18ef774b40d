// Eq. 1 at one vertex: the ball walk (src/ball_walk.cpp).
#include <gtest/gtest.h>
#include <cmath>
#include <numbers>
#include <random>
#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "ball_walk.hpp"
#include "tpdm/curvature_tensor.hpp"

using namespace tpdm;
using tpdm::test::cylinder;
using tpdm::test::hemisphere;
using tpdm::test::icosphere;
using tpdm::test::torus;

TEST(BallWalk, BallInsideTheOneRingMatchesEquationOneByHand) {
  // A vertex with a one-ring of six, the ball smaller than every incident edge:
  // only the clipped halves of the six edges count, and |B| is the sum of the
  // six sectors of the disk (the angles at the centre), r^2/2 * sum(angles).
  Mesh m;
  m.points.push_back({0, 0, 0.3});
  const int n = 6;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n + 0.1 * std::sin(3.0 * k);
    const double rad = 1.0 + 0.2 * k;
    m.points.push_back({rad * std::cos(a), rad * std::sin(a), 0.05 * k});
  }
  for (int k = 0; k < n; ++k)
    m.triangles.push_back({0, static_cast<Index>(1 + k), static_cast<Index>(1 + (k + 1) % n)});
  const Adjacency adj = build_adjacency(m);
  const double r = 0.4;
  BallWorkspace ws(m.points.size());
  const BallTensor b = curvature_tensor_at(m, adj, ball_data(m, adj), 0, r, ws);

  Mat3 expected = Mat3::Zero();
  double area = 0;
  const Vec3 c = m.points[0];
  for (int k = 0; k < n; ++k) {
    const Vec3 p = m.points[1 + k], prev = m.points[1 + (k + n - 1) % n], next = m.points[1 + (k + 1) % n];
    const Vec3 e = (p - c).normalized();
    // Triangles (c, prev, p) and (c, p, next): the edge c->p runs forward in (c, p, next).
    const Vec3 n1 = (p - c).cross(next - c);
    const Vec3 n2 = (c - p).cross(prev - p);
    const double beta = std::atan2(e.dot(n1.cross(n2)), n1.dot(n2));
    expected += beta * r * e * e.transpose();
    area += 0.5 * r * r * std::acos((p - c).normalized().dot((next - c).normalized()));
  }
  expected /= area;
  EXPECT_EQ(b.vertices, 1u);
  EXPECT_NEAR(b.area, area, 1e-14);
  EXPECT_LT((b.tensor - expected).norm(), 1e-12 * expected.norm());
}

// The vertices that the walk from v reaches inside the sphere (through such vertices).
std::vector<char> walked(const Mesh& m, const Adjacency& adj, Index v, double r) {
  std::vector<char> in(m.points.size(), 0);
  std::vector<Index> stack{v};
  in[v] = 1;
  while (!stack.empty()) {
    const Index u = stack.back();
    stack.pop_back();
    for (Index w : adj.neighbours(u))
      if (!in[w] && (m.points[w] - m.points[v]).squaredNorm() <= r * r) {
        in[w] = 1;
        stack.push_back(w);
      }
  }
  return in;
}

// Eq. 1 evaluated directly: the walked set (vertices inside the sphere,
// connected to v through such vertices), every edge that touches it clipped
// to the ball, every triangle that touches it clipped to the ball.
BallTensor ball_by_brute_force(const Mesh& m, const Adjacency& adj, Index v, double r) {
  const Vec3 c = m.points[v];
  const std::vector<char> in = walked(m, adj, v, r);
  const std::vector<double> beta = dihedral_angles(m, adj);
  BallTensor b;
  for (std::size_t e = 0; e < adj.edge_count(); ++e) {
    const auto [x, y] = adj.edge_vertices[e];
    if (!in[x] && !in[y]) continue;
    const Vec3 d = (m.points[y] - m.points[x]).normalized();
    b.tensor += beta[e] * segment_ball_length(m.points[x], m.points[y], c, r) * d * d.transpose();
  }
  for (const Triangle& t : m.triangles)
    if (in[t[0]] || in[t[1]] || in[t[2]]) b.area += triangle_ball_area(m.points[t[0]], m.points[t[1]], m.points[t[2]], c, r);
  b.tensor /= b.area;
  for (char x : in) b.vertices += x;
  return b;
}
TEST(BallWalk, BallWalkMatchesEquationOneOnClosedOpenAndDefectiveMeshes) {
  // Closed (every edge interior), open (border edges: triangles on one side
  // only), and defective: a flipped triangle (three inconsistent edges) and
  // a fin on another edge (non-manifold), where the walk finds the cut
  // triangles around the vertices concerned from their own triangles.
  Mesh defective = icosphere(1.0, 3);
  std::swap(defective.triangles[0][1], defective.triangles[0][2]);
  const Triangle& t = defective.triangles[100];
  const Vec3 mid = 0.5 * (defective.points[t[0]] + defective.points[t[1]]);
  defective.points.push_back(1.4 * mid);
  defective.triangles.push_back({t[0], t[1], static_cast<Index>(defective.points.size() - 1)});
  const Adjacency defective_adj = build_adjacency(defective);
  ASSERT_EQ(count_edges(defective_adj).inconsistent, 3u);
  ASSERT_EQ(count_edges(defective_adj).non_manifold, 1u);
  const Mesh meshes[] = {icosphere(1.0, 3), hemisphere(1.0, 10, 24), defective};
  for (const Mesh& m : meshes) {
    const Adjacency adj = build_adjacency(m);
    const BallData data = ball_data(m, adj);
    BallWorkspace ws(m.points.size());
    for (double r : {0.1234, 0.2517, 0.5071}) {
      for (Index v = 0; v < m.points.size(); v += 7) {
        const BallTensor walk = curvature_tensor_at(m, adj, data, v, r, ws, false);
        const BallTensor direct = ball_by_brute_force(m, adj, v, r);
        ASSERT_EQ(walk.vertices, direct.vertices) << "vertex " << v << " r " << r;
        EXPECT_NEAR(walk.area, direct.area, 1e-12 * direct.area) << "vertex " << v << " r " << r;
        EXPECT_LT((walk.tensor - direct.tensor).norm(), 1e-10 * (1 + direct.tensor.norm()))
            << "vertex " << v << " r " << r;
      }
    }
  }
}

TEST(BallWalk, ConvexRoofHasPositiveDihedralAngle) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c1(0.5, 1, -0.2), c2(0.5, -1, -0.2);
  EXPECT_GT(dihedral_angle(a, b, c1, c2), 0);
  EXPECT_LT(dihedral_angle(a, b, Vec3(0.5, 1, 0.2), Vec3(0.5, -1, 0.2)), 0);
  EXPECT_NEAR(dihedral_angle(a, b, Vec3(0.5, 1, 0), Vec3(0.5, -1, 0)), 0, 1e-15);
}

namespace {

// test::fan, rim vertex 1 raised by `lift`.
Mesh fan(int n, double h, double lift = 0) {
  Mesh m = test::fan(n, h);
  m.points[2].z() = lift;
  return m;
}

}  // namespace

TEST(BallWalk, FlatBallsAreZeroAndCountTheirVerticesLikeAnyOther) {
  // A plane (every beta = 0) gives T = 0 from a walk that only counts; a
  // plane with one vertex raised gives eq. 1 in every ball that reaches it,
  // also where the centre itself is flat.
  for (const double lift : {0.0, 0.02}) {
    const Mesh m = fan(600, 0, lift);
    const Adjacency adj = build_adjacency(m);
    const BallData data = ball_data(m, adj);
    BallWorkspace ws(m.points.size());
    int curved = 0;
    for (double r : {0.02, 0.1, 1.5})
      for (Index v = 0; v < m.points.size(); v += 5) {
        const BallTensor walk = curvature_tensor_at(m, adj, data, v, r, ws, false);
        const BallTensor direct = ball_by_brute_force(m, adj, v, r);
        ASSERT_EQ(walk.vertices, direct.vertices) << "vertex " << v << " r " << r;
        if (lift == 0) {
          EXPECT_EQ(direct.tensor.norm(), 0.0);
          EXPECT_EQ(walk.tensor.norm(), 0.0) << "vertex " << v << " r " << r;
        } else {
          curved += direct.tensor.norm() > 0;
          EXPECT_LT((walk.tensor - direct.tensor).norm(), 1e-10 * (1 + direct.tensor.norm()))
              << "vertex " << v << " r " << r;
        }
      }
    if (lift > 0) EXPECT_GT(curved, 10);
  }
}

TEST(BallWalk, BorderCompensationIsTheStripCorrectionOfThePlainTensor) {
  // Phase 4 restated: with T the plain eq. 1 and, for each border edge that
  // touches the walked set, strip = 3/4 of its triangle's part in the ball,
  // c = sum strip / |B| capped at 1/2, T' = T + sum (c / sum strip/|B|) /
  // (1 - c) strip / |B| (d.T d) d dᵀ. The walk takes the parts from its own
  // clipped triangles; here each one is clipped alone. An open hemisphere and
  // a cone over a dense rim (every border triangle cut by the sphere).
  const Mesh meshes[] = {hemisphere(1.0, 10, 24), fan(400, 0.5)};
  for (const Mesh& m : meshes) {
    const Adjacency adj = build_adjacency(m);
    const BallData data = ball_data(m, adj);
    BallWorkspace ws(m.points.size());
    int compensated = 0;
    for (double r : {0.05, 0.2, 0.6})
      for (Index v = 0; v < m.points.size(); v += 3) {
        const BallTensor plain = curvature_tensor_at(m, adj, data, v, r, ws, false);
        const BallTensor walk = curvature_tensor_at(m, adj, data, v, r, ws, true);
        const std::vector<char> in = walked(m, adj, v, r);
        std::vector<std::pair<Vec3, double>> strips;  // direction, strip
        double missing = 0;
        for (std::size_t e = 0; e < adj.edge_count(); ++e) {
          const auto [x, y] = adj.edge_vertices[e];
          if (adj.edge_kind[e] != EdgeKind::border || !(in[x] || in[y])) continue;
          const Index f = adj.edge_faces[e][0] != kNoFace ? adj.edge_faces[e][0] : adj.edge_faces[e][1];
          const Triangle& t = m.triangles[f];
          const double part = triangle_ball_area(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[v], r);
          strips.push_back({(m.points[y] - m.points[x]).normalized(), 0.75 * part});
          missing += 0.75 * part / plain.area;
        }
        Mat3 expected = plain.tensor;
        if (!strips.empty()) {
          const double c = std::min(missing, 0.5), k = c / (missing * (1 - c));
          for (const auto& [d, strip] : strips)
            expected += k * strip / plain.area * d.dot(plain.tensor * d) * d * d.transpose();
          ++compensated;
        }
        EXPECT_NEAR(walk.area, plain.area, 1e-15 * plain.area);
        EXPECT_LT((walk.tensor - expected).norm(), 1e-11 * (1 + expected.norm())) << "vertex " << v << " r " << r;
      }
    EXPECT_GT(compensated, 20);
  }
}
