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

TEST(CurvatureTensor, SphereBothCurvaturesAreOneOverR) {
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

TEST(CurvatureTensor, IrregularIcosphereNeedsALargerBall) {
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

TEST(CurvatureTensor, CylinderGivesOneOverRAndZeroWithMinimumAlongTheAxis) {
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

TEST(CurvatureTensor, TorusValuesAndDirectionsAlongARing) {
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

TEST(CurvatureTensor, OpenHemisphereAtItsBorder) {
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

TEST(CurvatureTensor, NormalIsTheEigenvectorAlignedWithTheVertexNormal) {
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

TEST(CurvatureTensor, PrincipalCurvaturesAreAnExactEigendecomposition) {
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

TEST(CurvatureTensor, PrincipalCurvaturesTogetherAreEachAlone) {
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