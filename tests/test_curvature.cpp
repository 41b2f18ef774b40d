// Eq. 1 against analytic surfaces, and against a direct evaluation by hand.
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

namespace {

constexpr double kTolerance = 0.03;

double rel(double value, double expected) { return std::abs(value - expected) / std::abs(expected); }

struct Estimate {
  Adjacency adj;
  CurvatureField field;
};

Estimate estimate(const Mesh& m, double radius) {
  Estimate e{build_adjacency(m), {}};
  EXPECT_EQ(count_edges(e.adj).inconsistent, 0u) << "test surface badly oriented";
  e.field = curvature_tensors(m, e.adj, radius);
  return e;
}

}  // namespace

TEST(Curvature, SphereBothCurvaturesAreOneOverR) {
  const double R = 2.0;
  const Mesh m = test::uv_sphere(R, 120, 240);
  const Estimate e = estimate(m, 0.12 * R);
  int checked = 0;
  for (Index v = 0; v < m.points.size(); v += 97) {
    if (std::abs(m.points[v][2]) > 0.8 * R) continue;  // away from the pole fans
    EXPECT_LT(rel(e.field.kmin[v], 1 / R), kTolerance) << "vertex " << v;
    EXPECT_LT(rel(e.field.kmax[v], 1 / R), kTolerance) << "vertex " << v;
    EXPECT_GE(e.field.ball_size[v], 24u);
    EXPECT_LE(e.field.ball_size[v], 120u);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(Curvature, IrregularIcosphereNeedsALargerBall) {
  // The icosphere's triangles vary in shape near the 12 valence-5 vertices;
  // with about a hundred vertices per ball every vertex is within 3%.
  const double R = 2.0;
  const Mesh m = icosphere(R, 6);
  const Estimate e = estimate(m, 0.2 * R);
  for (Index v = 0; v < m.points.size(); v += 101) {
    EXPECT_LT(rel(e.field.kmin[v], 1 / R), kTolerance) << "vertex " << v;
    EXPECT_LT(rel(e.field.kmax[v], 1 / R), kTolerance) << "vertex " << v;
  }
}

TEST(Curvature, CylinderGivesOneOverRAndZeroWithMinimumAlongTheAxis) {
  const double R = 1.0;
  const Mesh m = cylinder(R, 4.0, 120, 160);
  const Estimate e = estimate(m, 0.3);
  int checked = 0;
  for (Index v = 0; v < m.points.size(); v += 37) {
    const double z = m.points[v][2];
    if (z < 0.5 || z > 3.5) continue;  // away from the open ends
    EXPECT_LT(rel(e.field.kmax[v], 1 / R), kTolerance) << "vertex " << v;
    EXPECT_LT(e.field.kmin[v], kTolerance / R) << "vertex " << v;
    EXPECT_GT(std::abs(e.field.dmin[v][2]), 0.999) << "minimum direction must follow the axis";
    EXPECT_LT(std::abs(e.field.dmax[v][2]), 0.05);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Curvature, TorusValuesAndDirectionsAlongARing) {
  // Outer equator (v = 0): curvature 1/r across the tube, cos v / (R + r cos v) = 1/(R + r) along the ring.
  // Inner equator (v = pi): 1/r and |cos v| / (R - r) = 1/(R - r).
  const double R = 3.0, r = 1.0;
  const int nu = 360, nv = 120;
  const Mesh m = torus(R, r, nu, nv);
  const Estimate e = estimate(m, 0.25);
  for (int ring : {0, nv / 2}) {
    const double along = ring == 0 ? 1 / (R + r) : 1 / (R - r);
    for (int i = 0; i < nu; i += 9) {
      const Index v = static_cast<Index>(ring * nu + i);
      EXPECT_LT(rel(e.field.kmax[v], 1 / r), kTolerance) << "ring " << ring << " vertex " << v;
      EXPECT_LT(rel(e.field.kmin[v], along), kTolerance) << "ring " << ring << " vertex " << v;
      // Maximum curvature across the tube, minimum along the ring.
      const Vec3 u_dir = test::torus_u_direction(m.points[v]);
      EXPECT_GT(std::abs(e.field.dmin[v].dot(u_dir)), 0.995) << "vertex " << v;
      EXPECT_LT(std::abs(e.field.dmax[v].dot(u_dir)), 0.1) << "vertex " << v;
    }
  }
}

TEST(Curvature, OpenHemisphereAtItsBorder) {
  const double R = 1.0;
  const int n_lat = 90, n_lon = 360;
  const Mesh m = hemisphere(R, n_lat, n_lon);
  const Estimate e = estimate(m, 0.08);  // 37 vertices per ball inside, ~20 at the border
  const Index first_border = static_cast<Index>(1 + (n_lat - 1) * n_lon);
  for (Index v = first_border; v < m.points.size(); v += 11) {
    EXPECT_LT(rel(e.field.kmin[v], 1 / R), kTolerance) << "border vertex " << v;
    EXPECT_LT(rel(e.field.kmax[v], 1 / R), kTolerance) << "border vertex " << v;
  }
  // Without the border compensation, the curvature across the border is low
  // by the strip that carries no dihedral angle.
  const CurvatureField plain = curvature_tensors(m, e.adj, 0.08, CurvatureOptions{false});
  EXPECT_GT(rel(plain.kmin[first_border], 1 / R), 0.05);
}

TEST(Curvature, BallInsideTheOneRingMatchesEquationOneByHand) {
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

// Eq. 1 evaluated directly: the walked set (vertices inside the sphere,
// connected to v through such vertices), every edge that touches it clipped
// to the ball, every triangle that touches it clipped to the ball.
BallTensor ball_by_brute_force(const Mesh& m, const Adjacency& adj, Index v, double r) {
  const Vec3 c = m.points[v];
  std::vector<char> in(m.points.size(), 0);
  std::vector<Index> stack{v};
  in[v] = 1;
  while (!stack.empty()) {
    const Index u = stack.back();
    stack.pop_back();
    for (Index w : adj.neighbours(u))
      if (!in[w] && (m.points[w] - c).squaredNorm() <= r * r) {
        in[w] = 1;
        stack.push_back(w);
      }
  }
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

TEST(Curvature, BallWalkMatchesEquationOneOnClosedOpenAndDefectiveMeshes) {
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

TEST(Curvature, ConvexRoofHasPositiveDihedralAngle) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c1(0.5, 1, -0.2), c2(0.5, -1, -0.2);
  EXPECT_GT(dihedral_angle(a, b, c1, c2), 0);
  EXPECT_LT(dihedral_angle(a, b, Vec3(0.5, 1, 0.2), Vec3(0.5, -1, 0.2)), 0);
  EXPECT_NEAR(dihedral_angle(a, b, Vec3(0.5, 1, 0), Vec3(0.5, -1, 0)), 0, 1e-15);
}

TEST(Curvature, TriangleBallAreaIsExact) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  // Ball inside the triangle's corner: a quarter disk.
  EXPECT_NEAR(triangle_ball_area(a, b, c, a, 0.5), std::numbers::pi * 0.25 / 4, 1e-14);
  // Ball holding the whole triangle.
  EXPECT_NEAR(triangle_ball_area(a, b, c, Vec3(0.5, 0.5, 0), 10), 2.0, 1e-14);
  // Ball cut by the plane: disk of radius sqrt(1 - 0.36) = 0.8 around an interior point.
  const double inner = triangle_ball_area(a, b, c, Vec3(0.7, 0.7, 0.3), 0.5);
  EXPECT_NEAR(inner, std::numbers::pi * 0.16, 1e-13);  // disk radius 0.4 fully inside
  // Ball far from the plane.
  EXPECT_EQ(triangle_ball_area(a, b, c, Vec3(0.5, 0.5, 2), 1), 0.0);
  // Centre on an edge midpoint: half disk.
  EXPECT_NEAR(triangle_ball_area(a, b, c, Vec3(1, 0, 0), 0.3), std::numbers::pi * 0.09 / 2, 1e-13);
}

TEST(Curvature, TriangleBallAreaAgreesWithSampling) {
  // Random triangles and balls, against a dense sampling of the triangle.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 90; ++trial) {
    const Vec3 a(u(rng), u(rng), 0.2 * u(rng)), b(u(rng), u(rng), 0.2 * u(rng)), c(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 center(0.5 * u(rng), 0.5 * u(rng), 0.3 * u(rng));
    // Every third ball passes exactly through a vertex: the rounding-prone case.
    const double radius = trial % 3 == 0 ? (b - center).norm() : 0.2 + 0.8 * (u(rng) + 1) / 2;
    const int n = 400;
    double inside = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const double s = (i + 1.0 / 3) / n, t = (j + 1.0 / 3) / n;  // centroids of a regular subdivision
        inside += (a + s * (b - a) + t * (c - a) - center).norm() <= radius;
      }
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double sampled = area * inside / (n * (n + 1) / 2.0);
    EXPECT_NEAR(triangle_ball_area(a, b, c, center, radius), sampled, 0.01 * area + 1e-3) << "trial " << trial;
  }
}

TEST(Curvature, CutTriangleAreaAgreesWithGeneralClipping) {
  // The walk's area of a triangle with one or two vertices inside (polygon
  // plus circular segment) against the general clipping, over small and
  // large arcs, minor and major segments, and far edges that cut the disk.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int counts[2][2] = {{0, 0}, {0, 0}};  // [vertices inside - 1][centre inside the triangle]
  for (int trial = 0; trial < 20000; ++trial) {
    const double spread = trial % 2 ? 0.15 : 1.0;  // small triangles: short arcs (the series)
    const Vec3 a(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 b = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 c = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng));
    const Vec3 center = a + spread * Vec3(u(rng), u(rng), 0.3 * u(rng));
    const double radius = spread * (0.05 + 1.2 * (u(rng) + 1) / 2);
    int inside = 0;
    for (const Vec3* p : {&a, &b, &c}) inside += (*p - center).squaredNorm() <= radius * radius;
    if (inside == 0 || inside == 3) continue;
    const Vec3 n = (b - a).cross(c - a);
    const Vec3 q = center - n.dot(center - a) / n.squaredNorm() * n;  // projection on the plane
    const bool contains = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
                          n.dot((a - c).cross(q - c)) >= 0;
    ++counts[inside - 1][contains];
    const double area = 0.5 * n.norm();
    EXPECT_NEAR(cut_triangle_ball_area(a, b, c, center, radius), triangle_ball_area(a, b, c, center, radius),
                1e-12 * area)
        << "trial " << trial;
  }
  for (auto& row : counts)
    for (int n : row) EXPECT_GT(n, 50);
}

TEST(Curvature, CutTriangleBatchGivesTheSameBitsAsOneByOne) {
  // Lanes of the vectorised kernel and its scalar remainder, long arcs and
  // far edges (done one by one after) mixed in.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3 center(0.1, -0.2, 0.05);
  const double radius = 0.6;
  CutTriangleBatch batch;
  batch.reserve(37);
  std::vector<double> expected;
  for (int trial = 0; expected.size() < 37 && trial < 100000; ++trial) {
    const double spread = trial % 3 ? 0.2 : 1.0;
    const Vec3 a = center + Vec3(u(rng), u(rng), 0.2 * u(rng)) * radius;
    const Vec3 b = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng)), c = a + spread * Vec3(u(rng), u(rng), 0.2 * u(rng));
    const Vec3* p[3] = {&a, &b, &c};
    int mask = 0;
    for (int k = 0; k < 3; ++k) mask |= ((*p[k] - center).squaredNorm() <= radius * radius) << k;
    if (mask == 0 || mask == 7) continue;
    const bool one = mask == 1 || mask == 2 || mask == 4;
    const int k = one ? (mask == 1 ? 0 : mask == 2 ? 1 : 2) : (mask == 6 ? 0 : mask == 5 ? 1 : 2);
    const Vec3 &pk = *p[k], &pi = *p[(k + 1) % 3], &pj = *p[(k + 2) % 3];
    auto exit = [&](const Vec3& from, const Vec3& to) {
      const Vec3 d = to - from;
      return exit_parameter((from - center).dot(d), d.squaredNorm(), (from - center).squaredNorm() - radius * radius);
    };
    const double ti = one ? exit(pk, pi) : exit(pi, pk), tj = one ? exit(pk, pj) : exit(pj, pk);
    batch.set(expected.size(), pk, pi, pj, one, ti, tj);
    expected.push_back(cut_triangle_ball_area(pk, pi, pj, one, ti, tj, center, radius));
  }
  ASSERT_EQ(expected.size(), 37u);
  std::vector<double> got(expected.size());
  std::vector<double> whole(expected.size());
  batch.areas(got.size(), center, radius, got.data(), whole.data());
  for (std::size_t m = 0; m < got.size(); ++m) EXPECT_EQ(got[m], expected[m]) << "triangle " << m;
  for (std::size_t m = 0; m < got.size(); ++m) EXPECT_LE(got[m], whole[m]) << "triangle " << m;
}

TEST(Curvature, SegmentClippedToTheBall) {
  EXPECT_NEAR(segment_ball_length(Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 0, 0), 1), 1.0, 1e-15);
  EXPECT_NEAR(segment_ball_length(Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0, 0), 1), 0.5, 1e-15);
  EXPECT_NEAR(segment_ball_length(Vec3(0.5, 0, 0), Vec3(0.5, 5, 0), Vec3(0, 0, 0), 1), std::sqrt(0.75), 1e-15);
}

TEST(Curvature, NormalIsTheEigenvectorAlignedWithTheVertexNormal) {
  // Cylinder-like tensor: eigenvalues 1 (axis), ~0 (normal), ~0 (around); the
  // normal must not be taken as "the smallest |eigenvalue|".
  Mat3 t = Mat3::Zero();
  t(2, 2) = 1.0;    // axis z: large eigenvalue -> minimum curvature direction
  t(0, 0) = 1e-9;   // normal x
  t(1, 1) = -2e-9;  // around y
  const Principal p = principal_curvatures(t, Vec3::UnitX());
  EXPECT_NEAR(std::abs(p.dmin[2]), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(p.dmax[1]), 1.0, 1e-12);
  EXPECT_NEAR(p.kmax, 1.0, 1e-12);
  EXPECT_NEAR(p.kmin, 2e-9, 1e-15);
}

TEST(Curvature, PrincipalCurvaturesAreAnExactEigendecomposition) {
  // Random tensors R diag(k1, k2, k3) R^T, with coinciding and vanishing
  // eigenvalue pairs (umbilics, cylinders), seen from vertex normals up to
  // 0.3 rad away from the tensor's normal, and with no normal at all: the
  // amplitudes are the tangent eigenvalues to rounding, the directions
  // orthonormal eigenvectors.
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Mat3 q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    const double k1 = u(rng);
    const double k2 = i % 4 == 0 ? k1 * (1 + 1e-10 * u(rng)) : i % 4 == 1 ? 1e-12 * u(rng) : u(rng);
    const double kn = 1e-3 * u(rng);
    const Mat3 t = q * Vec3(k1, k2, kn).asDiagonal() * q.transpose();
    const double tilt = 0.3 * (i % 5) / 4.0;
    const Vec3 normal = i % 97 == 0 ? Vec3::Zero() : Vec3(q.col(2) + tilt * Vec3(g(rng), g(rng), g(rng)).normalized());
    const Principal p = principal_curvatures(t, normal);
    if (normal.squaredNorm() == 0) continue;  // a frame of its own: only no crash
    EXPECT_NEAR(p.kmin, std::min(std::abs(k1), std::abs(k2)), 1e-14) << i;
    EXPECT_NEAR(p.kmax, std::max(std::abs(k1), std::abs(k2)), 1e-14) << i;
    EXPECT_NEAR(p.dmin.norm(), 1.0, 1e-14) << i;
    EXPECT_NEAR(p.dmax.norm(), 1.0, 1e-14) << i;
    EXPECT_NEAR(p.dmin.dot(p.dmax), 0.0, 1e-14) << i;
    // T d = lambda d for both directions (lambda up to sign: |lambda| is the amplitude).
    EXPECT_LT(std::min((t * p.dmin - p.kmax * p.dmin).norm(), (t * p.dmin + p.kmax * p.dmin).norm()), 1e-14) << i;
    EXPECT_LT(std::min((t * p.dmax - p.kmin * p.dmax).norm(), (t * p.dmax + p.kmin * p.dmax).norm()), 1e-14) << i;
  }
}

TEST(Curvature, PrincipalCurvaturesTogetherAreEachAlone) {
  // Tensors that take 0 to 3 sweeps side by side (already diagonal in the
  // normal's frame, umbilic, generic, huge and tiny), 37 of them (lanes and
  // a partial group): decomposed together, each gets its bits alone.
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  std::vector<Mat3> tensors;
  std::vector<Vec3> normals;
  for (int i = 0; i < 37; ++i) {
    const Mat3 q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    const double k1 = g(rng), k2 = i % 3 == 0 ? k1 : g(rng), kn = 1e-3 * g(rng);
    const double scale = i % 7 == 0 ? 1e150 : i % 7 == 1 ? 1e-150 : 1.0;
    tensors.push_back(i % 5 == 0 ? Mat3(Vec3(k1, k2, kn).asDiagonal()) * scale
                                 : Mat3(q * Vec3(k1, k2, kn).asDiagonal() * q.transpose()) * scale);
    normals.push_back(i % 5 == 0 ? Vec3::UnitZ() : i % 11 == 0 ? Vec3::Zero() : Vec3(q.col(2) + 0.2 * Vec3(g(rng), g(rng), g(rng))));
  }
  std::vector<Principal> together(tensors.size());
  principal_curvatures(tensors.size(), tensors.data(), normals.data(), together.data());
  for (std::size_t i = 0; i < tensors.size(); ++i) {
    const Principal alone = principal_curvatures(tensors[i], normals[i]);
    EXPECT_EQ(together[i].kmin, alone.kmin) << i;
    EXPECT_EQ(together[i].kmax, alone.kmax) << i;
    EXPECT_EQ(together[i].dmin, alone.dmin) << i;
    EXPECT_EQ(together[i].dmax, alone.dmax) << i;
  }
}

TEST(Curvature, VertexNormalsFromTheConnectivityAreTheScatteredOnes) {
  // Computed per vertex in parallel, they must be the scatter's bits.
  for (const Mesh& m : {torus(3.0, 1.0, 60, 20), hemisphere(1.0, 12, 40)}) {
    const Adjacency adj = build_adjacency(m);
    const std::vector<Vec3> expected = vertex_normals(m), got = vertex_normals(m, adj);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t v = 0; v < expected.size(); ++v) {
      EXPECT_EQ(got[v], expected[v]) << v;
      EXPECT_EQ(vertex_normal(m, adj, static_cast<Index>(v)), expected[v]) << v;
    }
  }
}
