// The mesh type and its per-vertex quantities (src/mesh.cpp, src/weld.cpp).
#include <gtest/gtest.h>
#include <algorithm>
#include <map>
#include <random>
#include <vector>
#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/parallel.hpp"
#include <cmath>
#include <numbers>
#include "ball_walk.hpp"
#include "tpdm/curvature_tensor.hpp"
#include <csignal>
#include <fstream>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>
#include <sys/stat.h>
#include "tpdm/compare.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using tpdm::test::cylinder;
using tpdm::test::hemisphere;
using tpdm::test::icosphere;
using tpdm::test::torus;
using tpdm::test::TempDir;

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

namespace {

void expect_same(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]) << "vertex " << i;
  for (std::size_t i = 0; i < a.triangles.size(); ++i) EXPECT_EQ(a.triangles[i], b.triangles[i]) << "face " << i;
}

// The message and the code of the error that reading `bytes` as `name` raises.
std::pair<ErrorCode, std::string> read_error(const TempDir& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir.write(name, bytes);
  try {
    read_mesh(path);
  } catch (const Error& e) {
    return {e.code(), e.what()};
  }
  return {ErrorCode::internal, "no error"};
}

void expect_input_error(const TempDir& dir, const std::string& name, const std::string& bytes,
                        const std::string& where, const std::string& what) {
  const auto [code, message] = read_error(dir, name, bytes);
  EXPECT_EQ(code, ErrorCode::bad_input) << message;
  EXPECT_NE(message.find(dir.file(name) + where), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

std::string ply_big_endian_triangle() {
  std::string s = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nproperty uchar alpha\nelement face 1\nproperty list uchar int vertex_indices\n"
                  "end_header\n";
  auto put_be = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const char*>(p);
    for (std::size_t i = 0; i < n; ++i) s += b[n - 1 - i];
  };
  const float coords[3][3] = {{0, 0, 0}, {1.5f, 0, 0}, {0, 2.25f, -1}};
  for (const auto& v : coords) {
    for (float c : v) put_be(&c, 4);
    s += '\x7f';
  }
  s += '\x03';
  for (std::int32_t i : {0, 1, 2}) put_be(&i, 4);
  return s;
}

// Binary little-endian PLY: float x, y, z, a uchar and a float property per
// vertex, faces as lists of int (the layout read straight from the bytes).
std::string ply_little_endian(const std::vector<Vec3>& points, const std::vector<std::vector<std::int32_t>>& faces,
                              float quality = 0.5f) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(points.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty float "
                  "quality\nelement face " + std::to_string(faces.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); };
  for (const Vec3& v : points) {
    for (int k = 0; k < 3; ++k) {
      const float c = static_cast<float>(v[k]);
      put(&c, 4);
    }
    s += '\x7f';
    put(&quality, 4);
  }
  for (const auto& f : faces) {
    s += static_cast<char>(f.size());
    for (std::int32_t i : f) put(&i, 4);
  }
  return s;
}

std::string ply_ascii(const std::vector<Vec3>& points, const std::vector<std::vector<std::int32_t>>& faces) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(points.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& v : points) s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (const auto& f : faces) {
    s += std::to_string(f.size());
    for (std::int32_t i : f) s += " " + std::to_string(i);
    s += "\n";
  }
  return s;
}

}  // namespace

TEST(Mesh, VertexNormalsFromTheConnectivityAreTheScatteredOnes) {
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

TEST(Mesh, VertexAreasFromTheConnectivityAreTheScatteredOnes) {
  // Per vertex in parallel from its triangles: vertex_areas(mesh)'s bits,
  // with an unreferenced vertex (zero) and a border.
  Mesh m = tpdm::test::hemisphere(1.0, 12, 40);
  m.points.emplace_back(5, 5, 5);
  const std::vector<double> scattered = vertex_areas(m);
  const std::vector<double> gathered = vertex_areas(m, build_adjacency(m));
  ASSERT_EQ(gathered.size(), scattered.size());
  for (std::size_t v = 0; v < scattered.size(); ++v) EXPECT_EQ(gathered[v], scattered[v]) << v;
  EXPECT_EQ(gathered.back(), 0.0);
}

TEST(Mesh, DegeneracyIsScaleFree) {
  for (const double scale : {1e-300, 1e-100, 1.0, 1e100, 1e300}) {
    Mesh m;
    m.points = {{0, 0, 0}, {scale, 0, 0}, {0, scale, 0}, {2 * scale, 1e-14 * scale, 0}};
    EXPECT_FALSE(is_degenerate(m, {0, 1, 2})) << scale;
    EXPECT_TRUE(is_degenerate(m, {0, 1, 3})) << scale;  // a sliver at any scale
  }
  Mesh far;
  far.points = {{-1.5e308, 0, 0}, {1.5e308, 0, 0}, {0, 1e308, 0}};
  EXPECT_FALSE(is_degenerate(far, {0, 1, 2}));
}
