// tpdm degrade (apps/degrade_command.cpp).
#include <gtest/gtest.h>

#include <filesystem>

#include "command_runner.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;

TEST(DegradeCommand, AppliesTheChainInOrderAndIsReproducible) {
  TempDir dir;
  const std::string a = dir.file("a.ply"), b = dir.file("b.ply");
  ASSERT_EQ(run_tpdm({"degrade", kBimba, a, "--noise", "0.002", "--seed", "5", "--quantize", "10"}, dir).code, 0);
  ASSERT_EQ(run_tpdm({"degrade", kBimba, b, "--noise", "0.002", "--seed", "5", "--quantize", "10"}, dir).code, 0);
  EXPECT_EQ(read_bytes(a), read_bytes(b));
  // Quantize then noise is another mesh than noise then quantize.
  ASSERT_EQ(run_tpdm({"degrade", kBimba, b, "--quantize", "10", "--noise", "0.002", "--seed", "5"}, dir).code, 0);
  EXPECT_NE(read_bytes(a), read_bytes(b));
  EXPECT_EQ(read_mesh(a).points.size(), 8857u);
  ASSERT_EQ(run_tpdm({"degrade", kBimba, dir.file("s.obj"), "--simplify", "0.25"}, dir).code, 0);
  EXPECT_NEAR(static_cast<double>(read_mesh(dir.file("s.obj")).triangles.size()), 0.25 * 17710, 0.02 * 17710);
  EXPECT_EQ(run_tpdm({"degrade", kBimba, dir.file("x.ply")}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"degrade", kBimba, dir.file("x.xyz"), "--noise", "0.1"}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"degrade", kBimba, dir.file("x.ply"), "--simplify", "3"}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"degrade", kBimba, dir.file("x.ply"), "--region", "bumpy", "--noise", "0.1"}, dir).code, 2);
}

TEST(DegradeCommand, StandardInputAndOutput) {
  TempDir dir;
  RunOptions in;
  in.stdin_file = kBimba;
  const Outcome r = run_tpdm({"degrade", "-", "-", "--out-format", "off", "--quantize", "10"}, dir, in);
  ASSERT_EQ(r.code, 0) << r.err;
  const Mesh piped = parse_mesh(r.out, MeshFormat::off, "stdout");
  ASSERT_EQ(run_tpdm({"degrade", kBimba, dir.file("q.off"), "--quantize", "10"}, dir).code, 0);
  EXPECT_EQ(piped.points, read_mesh(dir.file("q.off")).points);
  const Outcome no_format = run_tpdm({"degrade", kBimba, "-", "--quantize", "10"}, dir);
  EXPECT_EQ(no_format.code, 2);
  EXPECT_NE(no_format.err.find("--out-format"), std::string::npos) << no_format.err;
}

TEST(DegradeCommand, WritesNoFileThatCannotBeReadBack) {
  // A wild Taubin pair diverges: no file with infinite coordinates is written.
  TempDir dir;
  const std::string out = dir.file("wild.ply");
  const Outcome r = run_tpdm({"degrade", kBimba, out, "--taubin", "400", "--taubin-lambda", "10", "--taubin-mu", "10"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("non-finite coordinates"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}
