// tpdm compare (apps/compare_command.cpp): JSON, map, per-vertex values,
// several distorted meshes, frames, '-' in and out, refused combinations.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_runner.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;
using json = nlohmann::json;

namespace {

// Noisy copies of Bimba, amplitude 0.001 k, k = 1 .. n, as noisy_<k>.ply.
void write_noisy(const TempDir& dir, int n) {
  const Mesh ref = read_mesh(kBimba);
  for (int k = 1; k <= n; ++k) {
    NoiseOptions o;
    o.amplitude = 0.001 * k;
    write_mesh(add_noise(ref, o), dir.file("noisy_" + std::to_string(k) + ".ply"));
  }
}

// The CSV lines of a text, split into fields (no quotes needed here).
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream l(line);
    std::string x;
    while (std::getline(l, x, ',')) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

}  // namespace

TEST(CompareCommand, BadInputExitsWithThreeAndNamesTheFileAndLine) {
  TempDir dir;
  const std::string bad = dir.write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  const Outcome r = run_tpdm({"compare", kBimba, bad}, dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "tpdm: error: " + bad + ":6: vertex index 9 out of range [0, 3)\n");
  EXPECT_EQ(run_tpdm({"compare", kBimba, dir.file("missing.ply")}, dir).code, 3);
  EXPECT_EQ(run_tpdm({"compare", kBimba, dir.write("x.stp", "x")}, dir).code, 3);
  // Both files bad (they are read at once): the reference's error, alone.
  const Outcome both = run_tpdm({"compare", dir.file("missing.off"), bad}, dir);
  EXPECT_EQ(both.code, 3);
  EXPECT_EQ(both.err.find(bad), std::string::npos) << both.err;
  EXPECT_NE(both.err.find(dir.file("missing.off")), std::string::npos) << both.err;
  EXPECT_EQ(run_tpdm({"compare", kBimba, kBimba, "--map", dir.file("no/such/dir/map.ply")}, dir).code, 4);
}

TEST(CompareCommand, JsonHasTheDocumentedFieldsAndTheMapOpensAsPly) {
  TempDir dir;
  write_noisy(dir, 1);
  const std::string map = dir.file("map.ply");
  const Outcome r = run_tpdm({"--quiet", "compare", "--json", kBimba, dir.file("noisy_1.ply"), "--map", map}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"tpdm", "score", "ltpdm_p95", "ltpdm_max", "radius", "epsilon", "seconds"})
    EXPECT_TRUE(j[key].is_number()) << key;
  EXPECT_EQ(j["version"].get<std::string>().rfind("0.", 0), 0u);
  EXPECT_GT(j["tpdm"].get<double>(), 0.0);
  EXPECT_EQ(j["reference"]["file"], kBimba);
  EXPECT_EQ(j["reference"]["vertices"], 8857);
  EXPECT_EQ(j["distorted"]["faces"], 17710);
  EXPECT_EQ(j["map"], map);
  // The spread of LTPDM: percentiles in order, the histogram counts every vertex.
  const json& s = j["statistics"]["ltpdm"];
  EXPECT_EQ(s["count"], 8857);
  EXPECT_DOUBLE_EQ(s["percentiles"]["95"].get<double>(), j["ltpdm_p95"].get<double>());
  EXPECT_DOUBLE_EQ(s["max"].get<double>(), j["ltpdm_max"].get<double>());
  EXPECT_LE(s["percentiles"]["5"].get<double>(), s["percentiles"]["50"].get<double>());
  std::size_t counted = 0;
  for (const auto& c : s["histogram"]["counts"]) counted += c.get<std::size_t>();
  EXPECT_EQ(counted, 8857u);
  EXPECT_EQ(s["histogram"]["edges"].size(), s["histogram"]["counts"].size() + 1);
  const std::string header = read_bytes(map).substr(0, 400);
  EXPECT_NE(header.find("property float quality"), std::string::npos);
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  EXPECT_EQ(read_mesh(map).points.size(), 8857u);
  // The same answer on one thread.
  const Outcome one = run_tpdm({"--threads", "1", "compare", "--json", kBimba, dir.file("noisy_1.ply")}, dir);
  EXPECT_EQ(json::parse(one.out)["tpdm"], j["tpdm"]);
}

TEST(CompareCommand, WarningsInTheJsonAreTheOnesOnStandardError) {
  TempDir dir;
  // Two vertices no face uses and a degenerate face, as stanford-bunny has.
  const std::string m = dir.write("m.off", "OFF\n6 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 5 5\n6 6 6\n3 0 1 2\n3 0 2 3\n3 0 0 1\n");
  const Outcome r = run_tpdm({"compare", "--json", m, m}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  std::vector<std::string> printed;
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);)
    if (line.rfind("tpdm: warning: ", 0) == 0) printed.push_back(line.substr(15));
  ASSERT_FALSE(printed.empty());
  EXPECT_EQ(j["warnings"].get<std::vector<std::string>>(), printed);
  EXPECT_NE(r.err.find("ignoring 2 vertices that no face uses"), std::string::npos) << r.err;
}

TEST(CompareCommand, PerVertexValuesAreTheMapsValues) {
  TempDir dir;
  write_noisy(dir, 1);
  const std::string noisy = dir.file("noisy_1.ply");
  for (const std::string metric : {"tpdm", "hausdorff"}) {
    const std::string csv = dir.file(metric + ".csv"), map = dir.file(metric + ".ply");
    const Outcome r = run_tpdm({"compare", kBimba, noisy, "--per-vertex", csv, "--map", map, "--map-metric", metric}, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv_rows(read_bytes(csv));
    ASSERT_EQ(rows.size(), 8857u + 1);
    EXPECT_EQ(rows[0][5], "ltpdm");
    const std::size_t column = metric == "tpdm" ? 5 : 9;
    // The map's quality is the CSV's value in float.
    const std::string ply = read_bytes(map);
    const std::size_t body = ply.find("end_header\n") + 11;
    for (std::size_t v = 0; v < 8857; v += 97) {
      float quality;
      std::memcpy(&quality, ply.data() + body + v * 19 + 12, 4);  // x, y, z float, quality float, r, g, b
      EXPECT_EQ(quality, static_cast<float>(std::stod(rows[v + 1][column]))) << metric << " vertex " << v;
    }
    // LTPDM is its weights times LTD.
    for (std::size_t v = 1; v < rows.size(); v += 101)
      EXPECT_NEAR(std::stod(rows[v][5]), std::stod(rows[v][6]) * std::stod(rows[v][7]) * std::stod(rows[v][8]), 1e-15);
  }
  // Without TPDM the distances alone (Metro's -c), and the map of them, with a warning.
  const Outcome h = run_tpdm({"compare", kBimba, noisy, "--metrics", "hausdorff", "--map", dir.file("h.ply"),
                              "--per-vertex", dir.file("h.csv")}, dir);
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_NE(h.err.find("--map colours the distance"), std::string::npos) << h.err;
  const auto rows = csv_rows(read_bytes(dir.file("h.csv")));
  EXPECT_EQ(rows[0].back(), "distance");
  EXPECT_EQ(rows[5].back(), csv_rows(read_bytes(dir.file("hausdorff.csv")))[5][9]);
}

TEST(CompareCommand, SeveralDistortedMeshesGiveTheBitsOfSeparateCalls) {
  TempDir dir;
  write_noisy(dir, 3);
  std::vector<std::string> args = {"compare", kBimba};
  for (int k = 1; k <= 3; ++k) args.push_back(dir.file("noisy_" + std::to_string(k) + ".ply"));
  std::vector<std::string> with_csv = args;
  with_csv.insert(with_csv.end(), {"--csv", dir.file("rows.csv"), "--metrics", "tpdm,rms", "--map", dir.file("map_%02d.ply")});
  const Outcome r = run_tpdm(with_csv, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = csv_rows(read_bytes(dir.file("rows.csv")));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][0], "reference");
  EXPECT_EQ(rows[0][2], "tpdm");
  std::vector<std::string> with_json = args;
  with_json.push_back("--json");
  const json all = json::parse(run_tpdm(with_json, dir).out);
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 3u);
  for (int k = 1; k <= 3; ++k) {
    const Outcome one = run_tpdm({"compare", "--json", "--metrics", "tpdm,rms", kBimba, dir.file("noisy_" + std::to_string(k) + ".ply")}, dir);
    const json j = json::parse(one.out);
    EXPECT_EQ(std::stod(rows[static_cast<std::size_t>(k)][2]), j["tpdm"].get<double>()) << k;
    EXPECT_EQ(std::stod(rows[static_cast<std::size_t>(k)][6]), j["distances"]["rms"].get<double>()) << k;
    EXPECT_EQ(all[static_cast<std::size_t>(k - 1)]["tpdm"], j["tpdm"]) << k;
    EXPECT_TRUE(std::filesystem::exists(dir.file("map_0" + std::to_string(k) + ".ply"))) << k;
  }
  // A single map name for several rows would be overwritten: refused.
  std::vector<std::string> one_map = args;
  one_map.insert(one_map.end(), {"--map", dir.file("map.ply")});
  const Outcome refused = run_tpdm(one_map, dir);
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("%d"), std::string::npos) << refused.err;
}

TEST(CompareCommand, SeveralDistortedMeshesWarningsNameTheirFile) {
  TempDir dir;
  write_noisy(dir, 1);
  Mesh moved = read_mesh(kBimba);  // far away, with a vertex that no face uses
  const BoundingBox box = bounding_box(moved);
  for (Vec3& p : moved.points) p += 100 * (box.max - box.min);
  moved.points.push_back(moved.points[0]);
  const std::string noisy = dir.file("noisy_1.ply"), far = dir.file("moved.ply");
  write_mesh(moved, far);
  const Outcome r = run_tpdm({"compare", kBimba, noisy, far, "--csv", "-"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("tpdm: warning: " + far + ": the meshes do not look aligned"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tpdm: warning: " + far + ": ignoring 1 vertex that no face uses\n"), std::string::npos)
      << r.err;  // named once: reading's warning has the file already
  EXPECT_EQ(r.err.find(noisy), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(far + ": " + far), std::string::npos) << r.err;
}

TEST(CompareCommand, FramesGiveOneRowPerFrameAndASummary) {
  TempDir dir;
  const Mesh ref = read_mesh(kBimba);
  for (int k = 0; k < 3; ++k) {
    NoiseOptions o;
    o.amplitude = 0.001 * (k + 1);
    o.seed = static_cast<std::uint64_t>(k);
    write_mesh(ref, dir.file("ref_" + std::to_string(k) + ".ply"));
    write_mesh(add_noise(ref, o), dir.file("dist_" + std::to_string(k) + ".ply"));
  }
  const Outcome r = run_tpdm({"compare", dir.file("ref_%d.ply"), dir.file("dist_%d.ply"), "--frames", "0:2", "--json"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["frames"].size(), 3u);
  double sum = 0, top = 0;
  for (int k = 0; k < 3; ++k) {
    const json& f = j["frames"][static_cast<std::size_t>(k)];
    EXPECT_EQ(f["frame"], k);
    const double t = f["tpdm"].get<double>();
    EXPECT_EQ(t, json::parse(run_tpdm({"compare", "--json", dir.file("ref_" + std::to_string(k) + ".ply"),
                                       dir.file("dist_" + std::to_string(k) + ".ply")}, dir).out)["tpdm"].get<double>());
    sum += t;
    top = std::max(top, t);
  }
  EXPECT_DOUBLE_EQ(j["summary"]["tpdm"]["mean"].get<double>(), sum / 3);
  EXPECT_EQ(j["summary"]["tpdm"]["max"].get<double>(), top);
  // One reference for all frames, and a missing frame: its row says so, the exit code too.
  const Outcome fixed = run_tpdm({"compare", kBimba, dir.file("dist_%d.ply"), "--frames", "0:3", "--csv", "-"}, dir);
  EXPECT_EQ(fixed.code, 3);
  const auto rows = csv_rows(fixed.out);
  ASSERT_EQ(rows.size(), 5u);
  ASSERT_EQ(rows[0].end()[-2], "error");
  EXPECT_NE(rows[4].end()[-2].find("dist_3.ply"), std::string::npos);
  EXPECT_NE(fixed.err.find("dist_3.ply"), std::string::npos);
}

TEST(CompareCommand, DashIsStandardInputAndStandardOutput) {
  TempDir dir;
  write_noisy(dir, 1);
  const std::string noisy = dir.file("noisy_1.ply");
  const json file = json::parse(run_tpdm({"compare", "--json", kBimba, noisy}, dir).out);
  RunOptions in;
  in.stdin_file = noisy;
  const Outcome piped = run_tpdm({"compare", "--json", kBimba, "-"}, dir, in);
  ASSERT_EQ(piped.code, 0) << piped.err;
  EXPECT_EQ(json::parse(piped.out)["tpdm"], file["tpdm"]);
  EXPECT_EQ(json::parse(piped.out)["distorted"]["file"], "standard input");
  // A file without a known extension: its first bytes, or --format.
  const std::string bare = dir.write("noisy", read_bytes(noisy));
  EXPECT_EQ(json::parse(run_tpdm({"compare", "--json", kBimba, bare}, dir).out)["tpdm"], file["tpdm"]);
  EXPECT_EQ(json::parse(run_tpdm({"compare", "--json", "--format", "ply", kBimba, bare}, dir).out)["tpdm"], file["tpdm"]);
  EXPECT_EQ(run_tpdm({"compare", "-", "-"}, dir, in).code, 2);
  // Outputs to standard output: the per-vertex CSV, the CSV row.
  const Outcome pv = run_tpdm({"compare", kBimba, noisy, "--per-vertex", "-"}, dir);
  ASSERT_EQ(pv.code, 0) << pv.err;
  EXPECT_EQ(csv_rows(pv.out).size(), 8858u);
  const Outcome row = run_tpdm({"compare", kBimba, noisy, "--csv", "-"}, dir);
  EXPECT_EQ(csv_rows(row.out).size(), 2u);
  EXPECT_EQ(run_tpdm({"compare", kBimba, noisy, "--csv", "-", "--json"}, dir).code, 2);
}

TEST(CompareCommand, OutputsThatNameAnInputAreRefusedAndIgnoredOptionsSaid) {
  TempDir dir;
  const std::string ref = dir.write("ref.off", read_bytes(kBimba));
  std::filesystem::create_symlink(ref, dir.file("link.ply"));
  for (const std::string& out : {ref, dir.file("./ref.off"), dir.file("link.ply")}) {
    const Outcome r = run_tpdm({"compare", ref, ref, "--map", out}, dir);
    EXPECT_EQ(r.code, 2) << out;
    EXPECT_NE(r.err.find("must not overwrite an input"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read_bytes(ref), read_bytes(kBimba));
  EXPECT_EQ(run_tpdm({"compare", ref, ref, "--map-range", "0", "1"}, dir).code, 2);  // without --map
  const Outcome samples = run_tpdm({"compare", ref, ref, "--samples-per-face", "3"}, dir);
  EXPECT_EQ(samples.code, 0);
  EXPECT_NE(samples.err.find("--samples-per-face is ignored"), std::string::npos) << samples.err;
}

TEST(CompareCommand, FileNamesThatAreNotUtf8AreWrittenSafely) {
  TempDir dir;
  const std::string odd = dir.file("caf\xe9.off");  // Latin-1, not UTF-8
  std::filesystem::copy_file(kBimba, odd);
  const Outcome r = run_tpdm({"compare", "--json", odd, odd}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);  // valid JSON
  EXPECT_EQ(j["tpdm"], 0.0);
  EXPECT_NE(j["reference"]["file"].get<std::string>().find("caf\xEF\xBF\xBD.off"), std::string::npos);
}

TEST(CompareCommand, Msdm2AndFmpdInTheJsonTheRowsAndEval) {
  TempDir dir;
  const std::string deformed = TPDM_TEST_DATA "/bimba_deformed.obj";
  const Outcome r = run_tpdm({"compare", kBimba, deformed, "--metrics", "tpdm,msdm2,fmpd", "--json"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  // The reference values (MEPP2 d977d05 and the authors' MATLAB code under Octave), within 1%.
  EXPECT_NEAR(j["msdm2"]["msdm2"].get<double>(), 0.390897, 0.0039);
  EXPECT_NEAR(j["msdm2"]["reference_to_distorted"].get<double>(), 0.372344, 0.0037);
  EXPECT_NEAR(j["fmpd"]["fmpd"].get<double>(), 0.324829, 0.0032);
  EXPECT_EQ(j["options"]["msdm2"]["scales"], 3);
  EXPECT_EQ(j["options"]["fmpd"]["scale"], 8.0);
  // The CSV row's columns, then a map of each.
  const Outcome row = run_tpdm({"compare", kBimba, deformed, "--metrics", "msdm2,fmpd", "--csv", "-"}, dir);
  const auto rows = csv_rows(row.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NE(std::find(rows[0].begin(), rows[0].end(), "msdm2_symmetric"), rows[0].end());
  EXPECT_NE(std::find(rows[0].begin(), rows[0].end(), "fmpd_unclamped"), rows[0].end());
  for (const char* m : {"msdm2", "fmpd"}) {
    const Outcome map = run_tpdm({"compare", kBimba, deformed, "--metrics", m, "--map-metric", m, "--map", dir.file("m.ply")}, dir);
    EXPECT_EQ(map.code, 0) << map.err;
    EXPECT_EQ(read_mesh(dir.file("m.ply")).points.size(), 8857u);
  }
  EXPECT_EQ(run_tpdm({"compare", kBimba, deformed, "--metrics", "tpdm", "--map-metric", "msdm2", "--map", dir.file("x.ply")}, dir).code, 2);
  // MEPP2's direction alone: the same value, no reverse (null), and no reference-side map.
  const Outcome one = run_tpdm({"compare", kBimba, deformed, "--metrics", "msdm2", "--msdm2-one-direction", "--json"}, dir);
  ASSERT_EQ(one.code, 0) << one.err;
  const json o = json::parse(one.out);
  EXPECT_EQ(o["msdm2"]["msdm2"], j["msdm2"]["msdm2"]);
  EXPECT_TRUE(o["msdm2"]["reference_to_distorted"].is_null());
  EXPECT_TRUE(o["msdm2"]["symmetric"].is_null());
  EXPECT_EQ(o["options"]["msdm2"]["both_directions"], false);
  const Outcome bad = run_tpdm({"compare", kBimba, deformed, "--metrics", "msdm2", "--msdm2-one-direction", "--map-metric",
                                "msdm2", "--map", dir.file("y.ply")}, dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--msdm2-one-direction"), std::string::npos) << bad.err;
  EXPECT_EQ(run_tpdm({"compare", kBimba, deformed, "--metrics", "msdm2", "--msdm2-scales", "0"}, dir).code, 2);
  // eval: a column per metric.
  std::string manifest = "model,reference,distorted,mos\n";
  manifest += "bimba," + kBimba + "," + deformed + ",1\nbimba," + kBimba + "," + kBimba + ",0\n";
  const Outcome e = run_tpdm({"eval", dir.write("m.csv", manifest), "--metrics", "tpdm,msdm2,fmpd", "--json"}, dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const json k = json::parse(e.out);
  for (const char* m : {"tpdm", "msdm2", "fmpd"}) EXPECT_DOUBLE_EQ(k["table"]["bimba"][m]["srocc"].get<double>(), 1.0) << m;
  EXPECT_EQ(k["rows"][1]["msdm2"], 0.0);
  EXPECT_EQ(k["rows"][1]["fmpd"], 0.0);
}
