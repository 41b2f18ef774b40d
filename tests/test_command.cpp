// The `tpdm` command: exit codes, JSON, map, CSV, demo.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "test_helpers.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;

namespace {

struct Outcome {
  int code;
  std::string out;
  std::string err;
};

Outcome run(const std::string& args, const test::TempDir& dir) {
  const std::string err_file = dir.file("stderr.txt");
  const std::string cmd = std::string(TPDM_EXECUTABLE) + " " + args + " 2>" + err_file;
  Outcome r{-1, {}, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = test::read_bytes(err_file);
  return r;
}

const std::string kBimba = TPDM_REPO_DATA "/bimba.off";

}  // namespace

TEST(Command, UsageErrorsExitWithTwo) {
  test::TempDir dir;
  EXPECT_EQ(run("", dir).code, 2);
  EXPECT_EQ(run("frobnicate", dir).code, 2);
  EXPECT_EQ(run("compare " + kBimba, dir).code, 2);
  EXPECT_EQ(run("compare " + kBimba + " " + kBimba + " --radius-ratio abc", dir).code, 2);
  const Outcome bad = run("compare " + kBimba + " " + kBimba + " --radius-ratio -1", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("radius ratio"), std::string::npos) << bad.err;
}

TEST(Command, HelpForEverySubcommand) {
  test::TempDir dir;
  for (const char* sub : {"", "compare ", "curvature ", "demo "}) {
    const Outcome r = run(std::string(sub) + "--help", dir);
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--threads"), std::string::npos) << sub;
  }
}

TEST(Command, BadInputExitsWithThreeAndNamesTheFileAndLine) {
  test::TempDir dir;
  const std::string bad = dir.write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  const Outcome r = run("compare " + kBimba + " " + bad, dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "tpdm: error: " + bad + ":6: vertex index 9 out of range [0, 3)\n");
  EXPECT_EQ(run("compare " + kBimba + " " + dir.file("missing.ply"), dir).code, 3);
  EXPECT_EQ(run("compare " + kBimba + " " + dir.write("x.stp", "x"), dir).code, 3);
  // Both files bad (they are read at once): the reference's error, alone.
  const Outcome both = run("compare " + dir.file("missing.off") + " " + bad, dir);
  EXPECT_EQ(both.code, 3);
  EXPECT_EQ(both.err.find(bad), std::string::npos) << both.err;
  EXPECT_NE(both.err.find(dir.file("missing.off")), std::string::npos) << both.err;
}

TEST(Command, UnwritableOutputExitsWithFour) {
  test::TempDir dir;
  EXPECT_EQ(run("compare " + kBimba + " " + kBimba + " --map " + dir.file("no/such/dir/map.ply"), dir).code, 4);
}

TEST(Command, JsonHasTheDocumentedFieldsAndMapOpensAsPly) {
  test::TempDir dir;
  const Mesh ref = read_mesh(kBimba);
  NoiseOptions o;
  o.amplitude = 0.002;
  write_mesh(add_noise(ref, o), dir.file("noisy.ply"));
  const std::string map = dir.file("map.ply");
  const Outcome r = run("--quiet compare --json " + kBimba + " " + dir.file("noisy.ply") + " --map " + map, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"tpdm", "score", "ltpdm_p95", "radius", "seconds"}) EXPECT_TRUE(j[key].is_number()) << key;
  EXPECT_GT(j["tpdm"].get<double>(), 0.0);
  EXPECT_EQ(j["reference"]["file"], kBimba);
  EXPECT_EQ(j["reference"]["vertices"], 8857);
  EXPECT_EQ(j["distorted"]["faces"], 17710);
  const std::string header = test::read_bytes(map).substr(0, 400);
  EXPECT_NE(header.find("property float quality"), std::string::npos);
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  const Mesh back = read_mesh(map);
  EXPECT_EQ(back.points.size(), ref.points.size());
  // Same answer on one thread.
  const Outcome one = run("--threads 1 compare --json " + kBimba + " " + dir.file("noisy.ply"), dir);
  EXPECT_EQ(nlohmann::json::parse(one.out)["tpdm"], j["tpdm"]);
}

TEST(Command, CurvatureCsvHasOneRowPerVertex) {
  test::TempDir dir;
  const std::string csv = dir.file("k.csv");
  ASSERT_EQ(run("curvature " + kBimba + " --csv " + csv, dir).code, 0);
  const std::string text = test::read_bytes(csv);
  EXPECT_EQ(text.rfind("vertex,kmin,kmax,dmin_x,dmin_y,dmin_z,dmax_x,dmax_y,dmax_z\n", 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8857 + 1);
}

TEST(Command, DemoShowsMasking) {
  test::TempDir dir;
  const Outcome r = run("demo --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["smooth"]["tpdm"].get<double>(), j["rough"]["tpdm"].get<double>());
}

TEST(Command, DegradeAppliesTheChainInOrderAndIsReproducible) {
  test::TempDir dir;
  const std::string a = dir.file("a.ply"), b = dir.file("b.ply");
  ASSERT_EQ(run("degrade " + kBimba + " " + a + " --noise 0.002 --seed 5 --quantize 10", dir).code, 0);
  ASSERT_EQ(run("degrade " + kBimba + " " + b + " --noise 0.002 --seed 5 --quantize 10", dir).code, 0);
  EXPECT_EQ(test::read_bytes(a), test::read_bytes(b));
  // Quantize then noise is another mesh than noise then quantize.
  ASSERT_EQ(run("degrade " + kBimba + " " + b + " --quantize 10 --noise 0.002 --seed 5", dir).code, 0);
  EXPECT_NE(test::read_bytes(a), test::read_bytes(b));
  const Mesh s = read_mesh(a);
  EXPECT_EQ(s.points.size(), 8857u);
  ASSERT_EQ(run("degrade " + kBimba + " " + dir.file("s.obj") + " --simplify 0.25", dir).code, 0);
  EXPECT_NEAR(static_cast<double>(read_mesh(dir.file("s.obj")).triangles.size()), 0.25 * 17710, 0.02 * 17710);
  EXPECT_EQ(run("degrade " + kBimba + " " + dir.file("x.ply"), dir).code, 2);
  EXPECT_EQ(run("degrade " + kBimba + " " + dir.file("x.xyz") + " --noise 0.1", dir).code, 2);
  EXPECT_EQ(run("degrade " + kBimba + " " + dir.file("x.ply") + " --simplify 3", dir).code, 2);
  EXPECT_EQ(run("degrade " + kBimba + " " + dir.file("x.ply") + " --region bumpy --noise 0.1", dir).code, 2);
}

TEST(Command, QuantizationAndCalibrateJson) {
  test::TempDir dir;
  const Outcome q = run("quantization " + kBimba + " --min-bits 9 --max-bits 12 --json", dir);
  ASSERT_EQ(q.code, 0) << q.err;
  const auto j = nlohmann::json::parse(q.out);
  EXPECT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["global_choice"], 11);
  const std::string out = dir.file("cal.ply");
  const Outcome c = run("calibrate " + kBimba + " --distortion noise --target-score 0.5 --out " + out + " --json", dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const auto k = nlohmann::json::parse(c.out);
  EXPECT_NEAR(k["score"].get<double>(), 0.5, 0.01);
  EXPECT_EQ(read_mesh(out).points.size(), 8857u);
}

TEST(Command, CompareWithGeometricMetricsAndEvalOnASyntheticManifest) {
  test::TempDir dir;
  const Mesh ref = read_mesh(kBimba);
  write_mesh(ref, dir.file("ref.ply"));
  // SYNTHETIC scores: the noise amplitude, not human data.
  std::string manifest = "model,reference,distorted,mos\n";
  for (int k = 1; k <= 3; ++k) {
    NoiseOptions o;
    o.amplitude = 0.001 * k;
    write_mesh(add_noise(ref, o), dir.file("d" + std::to_string(k) + ".ply"));
    manifest += "bimba,ref.ply,d" + std::to_string(k) + ".ply," + std::to_string(k) + "\n";
  }
  manifest += "bimba,ref.ply,absent.ply,4\n";
  const Outcome c = run("compare --json --metrics tpdm,hausdorff,rms " + dir.file("ref.ply") + " " + dir.file("d1.ply"), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_GT(j["distances"]["hausdorff"].get<double>(), 0.0);
  EXPECT_GE(j["distances"]["mrms"].get<double>(), j["distances"]["reference_to_distorted"]["rms"].get<double>());
  EXPECT_EQ(run("compare --metrics tpdm,volume " + dir.file("ref.ply") + " " + dir.file("d1.ply"), dir).code, 2);

  const std::string path = dir.write("synthetic.csv", manifest);
  const Outcome e = run("eval " + path + " --metrics tpdm,rms --json", dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const auto k = nlohmann::json::parse(e.out);
  EXPECT_EQ(k["evaluated"], 3);
  EXPECT_EQ(k["skipped"], 1);
  EXPECT_DOUBLE_EQ(k["table"]["bimba"]["tpdm"]["srocc"].get<double>(), 1.0);
  EXPECT_NE(e.err.find(":5: row skipped"), std::string::npos) << e.err;
  EXPECT_EQ(run("eval " + dir.file("none.csv"), dir).code, 3);
}
