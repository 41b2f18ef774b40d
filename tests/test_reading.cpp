// Mesh input and output: every format, and every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include <sys/stat.h>

#include "test_helpers.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using tpdm::test::TempDir;
using tpdm::test::error_of;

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
  return error_of([&] { read_mesh(path); });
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

TEST(Reading, RoundTripEveryFormat) {
  TempDir dir;
  Mesh m = test::tetrahedron();
  m.points[3] = {0.1, 0.2, 0.7};  // not exact in float: text and double PLY must keep it
  for (const std::string name : {"t.off", "t.obj", "t.ply"}) {
    for (bool binary : {true, false}) {
      write_mesh(m, dir.file(name), WriteOptions{binary});
      expect_same(read_mesh(dir.file(name)), m);
    }
  }
  // STL stores floats and no indices: corners are welded back to 4 vertices.
  const Mesh f = test::tetrahedron();
  for (bool binary : {true, false}) {
    write_mesh(f, dir.file("t.stl"), WriteOptions{binary});
    const Mesh back = read_mesh(dir.file("t.stl"));
    EXPECT_EQ(back.points.size(), 4u);
    EXPECT_EQ(back.triangles.size(), 4u);
    for (std::size_t t = 0; t < 4; ++t)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(back.points[back.triangles[t][k]], f.points[f.triangles[t][k]]);
  }
}

TEST(Reading, ExtensionIsCaseInsensitive) {
  TempDir dir;
  write_mesh(test::tetrahedron(), dir.file("T.OFF"));
  EXPECT_EQ(read_mesh(dir.file("T.OFF")).triangles.size(), 4u);
}

TEST(Reading, PlyLittleEndianGivesWhatTheGeneralReaderGives) {
  // Triangles only: read straight from the bytes; a quad among them: the
  // general reader (fan); both as the same file in ascii.
  TempDir dir;
  const std::vector<Vec3> points = {{0, 0, 0}, {1.5, 0, 0}, {0, 2.25, -1}, {1, 1, 0.5}};
  for (const auto& faces : {std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {1, 3, 2}},
                            std::vector<std::vector<std::int32_t>>{{0, 1, 2}, {0, 1, 3, 2}}}) {
    ReadReport binary_report, ascii_report;
    const Mesh binary = read_mesh(dir.write("le.ply", ply_little_endian(points, faces)), &binary_report);
    const Mesh ascii = read_mesh(dir.write("a.ply", ply_ascii(points, faces)), &ascii_report);
    expect_same(binary, ascii);
    EXPECT_EQ(binary_report.polygons, ascii_report.polygons);
    EXPECT_EQ(binary.points[1], Vec3(1.5, 0, 0));
  }
  // Its errors are the general reader's.
  const std::vector<Vec3> tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  expect_input_error(dir, "r.ply", ply_little_endian(tri, {{0, 1, 7}}), ": face 0: vertex index 7 out of range", "");
  expect_input_error(dir, "m.ply", ply_little_endian(tri, {{0, -1, 2}}), ": face 0: vertex index -1 out of range", "");
  // A NaN in a property the metric does not read (here "quality") is not an error.
  EXPECT_EQ(read_mesh(dir.write("n.ply", ply_little_endian(tri, {{0, 1, 2}}, std::nanf("")))).points, read_mesh(dir.write("n2.ply", ply_little_endian(tri, {{0, 1, 2}}))).points);
  expect_input_error(dir, "x.ply", ply_little_endian({{0, 0, 0}, {1, std::nan(""), 0}, {0, 1, 0}}, {{0, 1, 2}}), ": non-finite value", "");
  expect_input_error(dir, "s.ply", ply_little_endian(tri, {{0, 1}}), ": face with 2 vertices", "");
  const std::string whole = ply_little_endian(tri, {{0, 1, 2}});
  expect_input_error(dir, "t.ply", whole.substr(0, whole.size() - 2), ": truncated file", "");
}

TEST(Reading, PlyBigEndianWithExtraProperty) {
  TempDir dir;
  const Mesh m = read_mesh(dir.write("be.ply", ply_big_endian_triangle()));
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_EQ(m.points[1], Vec3(1.5, 0, 0));
  EXPECT_EQ(m.points[2], Vec3(0, 2.25, -1));
  ASSERT_EQ(m.triangles.size(), 1u);
}

TEST(Reading, PlyAsciiWithOtherElementsAndComments) {
  TempDir dir;
  const std::string s =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nelement material 1\nproperty list uchar float rgb\nelement face 1\n"
      "property list uchar uint vertex_index\nend_header\n0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n3 0.5 0.5 0.5\n"
      "4 0 1 2 3\n";
  const Mesh m = read_mesh(dir.write("a.ply", s));
  ASSERT_EQ(m.triangles.size(), 2u);  // quad fan-triangulated
  EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3}));
}

TEST(Reading, ObjReferencesQuadsAndNegativeIndices) {
  TempDir dir;
  const std::string s =
      "# comment\nmtllib x.mtl\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
      "g patch\nusemtl m\nf 1/1/1 2/1/1 3//1 4\nf -4 -2 -1\nl 1 2\n";
  const Mesh m = read_mesh(dir.write("q.obj", s));
  ASSERT_EQ(m.points.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(m.triangles[2], (Triangle{0, 2, 3}));
}

TEST(Reading, OffWithCommentsCountsOnTheHeaderLineAndPolygons) {
  TempDir dir;
  const Mesh m = read_mesh(dir.write("p.off", "OFF 5 1 0\n# vertices\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4 255 0 0\n"));
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangles[2], (Triangle{0, 3, 4}));
}

TEST(Reading, DegenerateFacesAreDroppedAndUnreferencedVerticesCounted) {
  TempDir dir;
  const std::string s = "OFF\n6 4 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n9 9 9\n0 0 1\n"
                        "3 0 1 2\n3 0 0 2\n3 0 1 3\n3 0 1 5\n";  // repeated index; collinear
  ReadReport report;
  const Mesh m = read_mesh(dir.write("d.off", s), &report);
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(report.degenerate_dropped, 2u);
  EXPECT_EQ(report.unreferenced_vertices, 2u);  // vertex 4, and vertex 3 (only in the collinear face)
  ASSERT_EQ(report.warnings.size(), 2u);
  EXPECT_NE(report.warnings[0].find("dropped 2 degenerate"), std::string::npos);
}

TEST(Reading, OneDroppedFaceAndOneUnusedVertexAreSaidInTheSingular) {
  TempDir dir;
  ReadReport report;
  read_mesh(dir.write("one.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n9 9 9\n3 0 1 2\n3 0 0 2\n"), &report);
  ASSERT_EQ(report.warnings.size(), 2u);
  EXPECT_NE(report.warnings[0].find("one.off: dropped 1 degenerate triangle ("), std::string::npos) << report.warnings[0];
  EXPECT_NE(report.warnings[1].find("one.off: ignoring 1 vertex that no face uses"), std::string::npos)
      << report.warnings[1];
}

TEST(ReadingErrors, MissingFileAndUnknownFormat) {
  TempDir dir;
  try {
    read_mesh(dir.file("none.off"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_input);
    EXPECT_NE(std::string(e.what()).find("none.off: cannot open"), std::string::npos) << e.what();
  }
  expect_input_error(dir, "mesh.xyz", "0 0 0\n", ": unknown mesh format 'xyz'", "expected .off");
  // Without a known extension the first bytes tell the format, or the error says so.
  expect_input_error(dir, "noext", "hello\n", ": cannot tell the mesh format", "--format");
  EXPECT_EQ(read_mesh(dir.write("mesh", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")).triangles.size(), 1u);
}

TEST(ReadingErrors, TruncatedFiles) {
  TempDir dir;
  expect_input_error(dir, "t.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", ":5: truncated file", "expected 4 vertices, found 2");
  expect_input_error(dir, "f.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ":7: truncated file", "expected 2 faces");
  std::string be = ply_big_endian_triangle();
  expect_input_error(dir, "t.ply", be.substr(0, be.size() - 3), ": truncated file", "");
  expect_input_error(dir, "h.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", ": truncated PLY header", "");
  expect_input_error(dir, "a.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n",
                     ":12: truncated file", "");
  write_mesh(test::tetrahedron(), dir.file("ok.stl"));
  const std::string stl = test::read_bytes(dir.file("ok.stl"));
  expect_input_error(dir, "t.stl", stl.substr(0, stl.size() - 10), ": truncated file", "announces 4 facets");
  expect_input_error(dir, "s.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", ":5: truncated file", "");
}

TEST(ReadingErrors, NonNumericTokensAndNonFiniteCoordinates) {
  TempDir dir;
  expect_input_error(dir, "n.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", ":4: expected a vertex coordinate",
                     "'zero'");
  expect_input_error(dir, "n.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", ":3: non-finite value 'nan'", "expected a vertex coordinate");
  expect_input_error(dir, "i.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", ":2: non-finite", "");
  expect_input_error(dir, "e.obj", "v 0 0 0\nv 1 0 1e999\nv 0 1 0\nf 1 2 3\n", ":2:", "");
  expect_input_error(dir, "x.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", ":4: expected a vertex index", "'x'");
  expect_input_error(dir, "a.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n",
                     ":11: non-finite", "");
  expect_input_error(dir, "h.off", "OFF\n3 1 0\n-1.7e308 0 0\n1.7e308 0 0\n0 1 0\n3 0 1 2\n", ": coordinates span more", "");
  expect_input_error(dir, "s.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 q\n",
                     ":5: expected a vertex coordinate", "");
}

TEST(ReadingErrors, IndicesOutOfRangeAndShortFaces) {
  TempDir dir;
  expect_input_error(dir, "r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ":6: vertex index 3 out of range", "");
  expect_input_error(dir, "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", ":6: vertex index -1 out of range", "");
  expect_input_error(dir, "r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", ":4: vertex index 4 out of range", "");
  expect_input_error(dir, "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", ":4: vertex index 0 out of range", "");
  expect_input_error(dir, "s.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ":6: face with 2 vertices", "");
  expect_input_error(dir, "s.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", ":3: face with 2 vertices", "");
  expect_input_error(dir, "r.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
                     ":13: face 0: vertex index 7 out of range", "");
}

TEST(Reading, PipeIsReadLikeAFile) {
  // Regular files are mapped in memory; a pipe is read through, with the same result.
  TempDir dir;
  const std::string text = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n3 1 3 2\n";
  const Mesh from_file = read_mesh(dir.write("a.off", text));
  const std::string fifo = dir.file("p.off");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::FILE* f = std::fopen(fifo.c_str(), "wb");
    if (!f) return;
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  });
  const Mesh from_pipe = read_mesh(fifo);
  writer.join();
  EXPECT_EQ(from_pipe.points, from_file.points);
  EXPECT_EQ(from_pipe.triangles, from_file.triangles);
  EXPECT_EQ(from_file.triangles.size(), 2u);
  // A directory is refused in one line.
  std::filesystem::create_directories(dir.file("d.off"));
  const auto [code, message] = [&] {
    try {
      read_mesh(dir.file("d.off"));
    } catch (const Error& e) {
      return std::pair{e.code(), std::string(e.what())};
    }
    return std::pair{ErrorCode::internal, std::string()};
  }();
  EXPECT_EQ(code, ErrorCode::bad_input);
  EXPECT_NE(message.find("directory"), std::string::npos) << message;
}

TEST(ReadingErrors, EmptyMeshes) {
  TempDir dir;
  expect_input_error(dir, "e.off", "OFF\n0 0 0\n", ": empty mesh", "no vertices");
  expect_input_error(dir, "v.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", ": empty mesh", "no faces");
  expect_input_error(dir, "e.obj", "# nothing\n", ": empty mesh", "");
  expect_input_error(dir, "d.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", ": empty mesh", "degenerate");
  expect_input_error(dir, "e.stl", "", ": truncated file", "");
  expect_input_error(dir, "n.off", "", ":1: not an OFF file", "");
  expect_input_error(dir, "p.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n",
                     ": empty mesh", "no face element");
}

// Mutated files: every outcome is a valid mesh or a tpdm::Error, never a
// crash, a hang or another exception; valid meshes go through the metric.
TEST(ReadingFuzz, MutatedFilesNeverCrash) {
  TempDir dir;
  Mesh base = test::tetrahedron();
  base.points.push_back({0.3, 0.3, 0.3});
  base.triangles.push_back({1, 4, 3});
  std::vector<std::pair<std::string, std::string>> seeds;
  for (const std::string name : {"f.off", "f.obj", "f.ply", "f.stl"}) {
    for (bool binary : {true, false}) {
      write_mesh(base, dir.file(name), WriteOptions{binary});
      seeds.emplace_back(name, test::read_bytes(dir.file(name)));
    }
  }
  seeds.emplace_back("f.ply", ply_big_endian_triangle());
  std::mt19937 rng(12345);
  std::size_t parsed = 0, rejected = 0;
  for (const auto& [name, seed] : seeds) {
    for (int iter = 0; iter < 600; ++iter) {
      std::string s = seed;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < edits; ++k) {
        const std::size_t pos = s.empty() ? 0 : rng() % s.size();
        switch (rng() % 5) {
          case 0: if (!s.empty()) s[pos] = static_cast<char>(rng()); break;                  // flip a byte
          case 1: s.resize(pos); break;                                                         // truncate
          case 2: s.insert(pos, 1, "0123456789-.e \n/#"[rng() % 17]); break;                   // insert
          case 3: if (!s.empty()) s.erase(pos, 1 + rng() % 8); break;                           // delete
          case 4: s.insert(pos, s.substr(rng() % (s.size() + 1), rng() % 16)); break;           // duplicate
        }
      }
      try {
        const Mesh m = parse_mesh(s, format_from_path(name), name);
        for (const Triangle& t : m.triangles)
          for (Index v : t) ASSERT_LT(v, m.points.size());
        ++parsed;
        try {
          const CompareResult r = compare(m, m);
          EXPECT_TRUE(std::isfinite(r.tpdm) && r.tpdm >= 0) << r.tpdm;
        } catch (const Error& e) {
          EXPECT_NE(e.code(), ErrorCode::internal) << e.what();
        }
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::bad_input) << e.what();
        for (char ch : std::string(e.what()))
          ASSERT_FALSE(static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) << "control character in: " << e.what();
        ++rejected;
      }
    }
  }
  EXPECT_GT(parsed, 100u);
  EXPECT_GT(rejected, 100u);
}

TEST(Reading, PairIsReadAsIfInTurn) {
  TempDir dir;
  const std::string good = dir.write("g.ply", ply_little_endian({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}));
  const std::string bad = dir.write("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  const std::string missing = dir.file("missing.obj");
  const MeshPair pair = read_mesh_pair(good, dir.write("q.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n"));
  expect_same(pair.first, read_mesh(good));
  EXPECT_EQ(pair.second.triangles.size(), 2u);
  EXPECT_EQ(pair.second_report.polygons, 1u);
  auto error_of = [&](const std::string& a, const std::string& b) {
    try {
      read_mesh_pair(a, b);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(bad, good).find(bad + ":6:"), std::string::npos);
  EXPECT_NE(error_of(good, bad).find(bad + ":6:"), std::string::npos);
  const std::string both = error_of(missing, bad);
  EXPECT_NE(both.find(missing), std::string::npos) << both;
  EXPECT_EQ(both.find(bad), std::string::npos) << both;
}

// The inputs other tools read (issue 19): byte-order marks, old Mac line
// ends, OBJ continuations, upper-case STL, binary STL headers that start with
// "solid" and trailing bytes, "end_header" in a PLY comment, triangle strips.
TEST(Reading, WhatPeersAcceptIsAccepted) {
  TempDir dir;
  const Mesh square = [] {
    Mesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
  }();
  const std::string bom = "\xEF\xBB\xBF";
  const std::string off = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                          "3 0 1 2\n3 0 2 3\n";
  for (const auto& [name, text] : {std::pair{"a.off", off}, {"a.obj", obj}, {"a.ply", ply}}) {
    expect_same(read_mesh(dir.write(name, bom + text)), square);  // BOM
    std::string cr = text;
    std::replace(cr.begin(), cr.end(), '\n', '\r');
    expect_same(read_mesh(dir.write(std::string("cr_") + name, cr)), square);  // CR-only line ends
    std::string crlf;
    for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    expect_same(read_mesh(dir.write(std::string("crlf_") + name, crlf)), square);
  }
  // A CR-only file still counts its lines in errors.
  expect_input_error(dir, "bad_cr.off", "OFF\r3 1 0\r0 0 0\r1 x 0\r0 1 0\r3 0 1 2\r", ":4: expected a vertex coordinate", "");
  // OBJ: a backslash at the end of a line continues it.
  expect_same(read_mesh(dir.write("c.obj", "v 0 0 \\\n 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 \\\r\n3\nf 1 3 4\n")), square);
  // STL: upper-case keywords, a BOM.
  const std::string stl = "SOLID sq\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 1 1 0\nENDLOOP\n"
                          "ENDFACET\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
                          "endfacet\nENDSOLID sq\n";
  expect_same(read_mesh(dir.write("u.stl", stl)), square);
  expect_same(read_mesh(dir.write("b.stl", bom + stl)), square);
  // Binary STL whose header starts with "solid", with bytes after the last facet.
  write_mesh(square, dir.file("bin.stl"));
  std::string bin = test::read_bytes(dir.file("bin.stl"));
  std::memcpy(bin.data(), "solid made by a CAD exporter", 28);
  ReadReport report;
  expect_same(read_mesh(dir.write("solid.stl", bin + "trailing"), &report), square);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("ignoring 8 bytes"), std::string::npos) << report.warnings[0];
  // PLY: "end_header" in a comment does not end the header.
  std::string commented = ply;
  commented.insert(commented.find("element face"), "comment the end_header line comes later\n");
  expect_same(read_mesh(dir.write("c.ply", commented)), square);
}

TEST(Reading, PlyTriangleStripsWithRestarts) {
  TempDir dir;
  // Strip 0 1 3 2 makes (0,1,3), (3,1,2) [odd: b a c]; -1 restarts; 4 5 6 alone.
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\nproperty float z\n"
                           "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n1 1 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n";
  const Mesh m = read_mesh(dir.write("s.ply", head + "9 0 1 3 2 -1 4 5 6 6\n"));
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 3}));
  EXPECT_EQ(m.triangles[1], (Triangle{3, 1, 2}));
  EXPECT_EQ(m.triangles[2], (Triangle{4, 5, 6}));
  // The strip's orientation alternates, so its triangles all face the same way.
  for (const Triangle& t : m.triangles) EXPECT_GT(area_vector(m, t)[2], 0) << t[0] << t[1] << t[2];
  expect_input_error(dir, "r.ply", head + "4 0 1 2 9\n", ":17: strip 0: vertex index 9 out of range", "");
  // Binary, little endian: the same triangles.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) bin.append(reinterpret_cast<const char*>(&c), 4);
  for (std::int32_t i : {4, 0, 1, 3, 2}) bin.append(reinterpret_cast<const char*>(&i), 4);
  const Mesh b = read_mesh(dir.write("s2.ply", bin));
  ASSERT_EQ(b.triangles.size(), 2u);
  EXPECT_EQ(b.triangles[1], (Triangle{3, 1, 2}));
}

TEST(Reading, PlyNaNInAPropertyTheMetricDoesNotReadIsAccepted) {
  TempDir dir;
  for (const std::string format : {"ascii", "binary_little_endian"}) {
    std::string s = "ply\nformat " + format + " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "property float nx\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[3][4] = {{0, 0, 0, NAN}, {1, 0, 0, INFINITY}, {0, 1, 0, 0}};
    if (format == "ascii") {
      s += "0 0 0 nan\n1 0 0 inf\n0 1 0 0\n3 0 1 2\n";
    } else {
      for (const auto& row : v) s.append(reinterpret_cast<const char*>(row), 16);
      s += '\x03';
      for (std::int32_t i : {0, 1, 2}) s.append(reinterpret_cast<const char*>(&i), 4);
    }
    const Mesh m = read_mesh(dir.write(format + ".ply", s));
    EXPECT_EQ(m.triangles.size(), 1u) << format;
    EXPECT_EQ(m.points[1], Vec3(1, 0, 0)) << format;
  }
}

TEST(Reading, LargePolygonsMakeNoHub) {
  // A convex n-gon: n - 2 triangles that tile it (their areas add up to its
  // area, all facing the same way), no vertex with more than ~2 log2(n) edges.
  for (const int n : {5, 8, 9, 100, 4097}) {
    std::string off = "OFF\n" + std::to_string(n) + " 1 0\n";
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      off += std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    off += std::to_string(n);
    for (int i = 0; i < n; ++i) off += " " + std::to_string(i);
    const Mesh m = parse_mesh(off + "\n", MeshFormat::off, "gon.off");
    ASSERT_EQ(m.triangles.size(), static_cast<std::size_t>(n - 2)) << n;
    double area = 0, polygon = 0;
    std::vector<std::set<Index>> ring(n);
    for (const Triangle& t : m.triangles) {
      const Vec3 a = area_vector(m, t);
      EXPECT_GT(a[2], 0) << n;
      area += 0.5 * a.norm();
      for (int k = 0; k < 3; ++k) ring[t[k]].insert({t[(k + 1) % 3], t[(k + 2) % 3]});
    }
    std::size_t most = 0;
    for (const auto& r : ring) most = std::max(most, r.size());
    for (int i = 0; i < n; ++i) polygon += 0.5 * m.points[i].cross(m.points[(i + 1) % n])[2];
    EXPECT_NEAR(area, polygon, 1e-9 * polygon) << n;
    if (n > 8) EXPECT_LE(most, 2 * static_cast<std::size_t>(std::ceil(std::log2(n))) + 2) << n;
    else EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3})) << "small polygons keep the fan";
  }
}

TEST(Reading, FormatFromTheFirstBytes) {
  TempDir dir;
  Mesh m = test::tetrahedron();
  for (const auto& [ext, binary] : {std::pair{"off", false}, {"obj", false}, {"ply", true}, {"ply", false},
                                    {"stl", true}, {"stl", false}}) {
    const std::string named = dir.file(std::string("t.") + ext);
    write_mesh(m, named, WriteOptions{binary});
    const std::string bare = dir.write(std::string("bare_") + ext + (binary ? "b" : "a"), test::read_bytes(named));
    const Mesh a = read_mesh(named), b = read_mesh(bare);
    expect_same(a, b);
    ReadOptions forced;
    forced.format = format_from_path(named);
    expect_same(read_mesh(bare, nullptr, forced), a);
    forced.format = MeshFormat::off == *forced.format ? MeshFormat::obj : MeshFormat::off;
    expect_same(read_mesh(named, nullptr, forced), a);  // a known extension wins
  }
  EXPECT_EQ(parse_format_name("PLY"), MeshFormat::ply);
  EXPECT_FALSE(parse_format_name("xyz"));
}

TEST(ReadingErrors, StreamsStopAtTheLimit) {
  // A pipe (or a link to /dev/zero) is read through, and refused past the limit.
  TempDir dir;
  const std::string fifo = dir.file("big.off");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::signal(SIGPIPE, SIG_IGN);  // the writer gets EPIPE once the reader gives up
  std::thread writer([&] {
    std::FILE* f = std::fopen(fifo.c_str(), "wb");
    if (!f) return;
    const std::string chunk(1 << 16, ' ');
    for (int i = 0; i < 64; ++i)
      if (std::fwrite(chunk.data(), 1, chunk.size(), f) != chunk.size()) break;  // the reader stops early
    std::fclose(f);
  });
  ReadOptions o;
  o.stream_limit = 1 << 20;
  try {
    read_mesh(fifo, nullptr, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_input);
    EXPECT_NE(std::string(e.what()).find("larger than the limit of 1048576 bytes"), std::string::npos) << e.what();
  }
  writer.join();
  std::filesystem::create_symlink("/dev/zero", dir.file("zero.off"));
  try {
    read_mesh(dir.file("zero.off"), nullptr, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit"), std::string::npos) << e.what();
  }
}

TEST(ReadingErrors, HeaderCountsBeyondTheMemoryAreRefusedBeforeAllocating) {
  // A sparse file as large as its header says (nothing is written or read):
  // 2^32 - 1 facets of a binary STL need about 300 GB.
  TempDir dir;
  const std::string path = dir.file("huge.stl");
  std::string head(84, '\0');
  const std::uint32_t n = 0xFFFFFFFFu;
  std::memcpy(head.data() + 80, &n, 4);
  {
    std::ofstream(path, std::ios::binary) << head;
  }
  std::filesystem::resize_file(path, 84 + 50ull * n);
  try {
    read_mesh(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::insufficient_memory) << e.what();
    EXPECT_NE(std::string(e.what()).find("not enough memory"), std::string::npos) << e.what();
  }
}