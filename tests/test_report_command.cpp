// tpdm report and --report of compare, eval and batch (apps/): the page is
// written with the command's JSON in it, several meshes number it, and the
// outputs that cannot be are refused before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "command_runner.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;
using json = nlohmann::json;

namespace {

// The page's data (the script tpdm-data).
json page_data(const std::string& page) {
  const std::string open = "id=\"tpdm-data\">";
  const std::size_t at = page.find(open);
  if (at == std::string::npos) return nullptr;
  const std::size_t begin = at + open.size();
  return json::parse(page.substr(begin, page.find("</script>", begin) - begin));
}

std::string noisy(const TempDir& dir, int k) {
  NoiseOptions o;
  o.amplitude = 0.001 * k;
  const std::string path = dir.file("noisy_" + std::to_string(k) + ".ply");
  write_mesh(add_noise(read_mesh(kBimba), o), path);
  return path;
}

}  // namespace

TEST(ReportCommand, ThePageHoldsTheJsonOfCompare) {
  TempDir dir;
  const std::string d = noisy(dir, 2);
  const Outcome r = run_tpdm({"compare", kBimba, d, "--metrics", "tpdm,hausdorff", "--json", "--report", dir.file("r.html")}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  json printed = json::parse(r.out);
  const json page = page_data(read_bytes(dir.file("r.html")));
  ASSERT_TRUE(page.is_object());
  EXPECT_EQ(page["result"]["tpdm"], printed["tpdm"]);
  EXPECT_EQ(page["result"]["distances"], printed["distances"]);
  EXPECT_EQ(printed["report"], dir.file("r.html"));
  // tpdm report: the same page (stage times aside).
  ASSERT_EQ(run_tpdm({"report", kBimba, d, "--metrics", "tpdm,hausdorff", "-o", dir.file("s.html")}, dir).code, 0);
  EXPECT_EQ(page_data(read_bytes(dir.file("s.html")))["result"]["tpdm"], printed["tpdm"]);
}

TEST(ReportCommand, SeveralMeshesNumberThePages) {
  TempDir dir;
  const std::string a = noisy(dir, 1), b = noisy(dir, 3);
  const Outcome r = run_tpdm({"compare", kBimba, a, b, "--report", dir.file("page_%d.html")}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(page_data(read_bytes(dir.file("page_1.html")))["result"]["tpdm"].get<double>(),
            page_data(read_bytes(dir.file("page_2.html")))["result"]["tpdm"].get<double>());
  EXPECT_EQ(run_tpdm({"compare", kBimba, a, b, "--report", dir.file("page.html")}, dir).code, 2);  // no %d
}

TEST(ReportCommand, RefusedOutputsLeaveTheFilesAlone) {
  TempDir dir;
  const std::string ref = dir.write("ref.off", read_bytes(kBimba));
  EXPECT_EQ(run_tpdm({"report", ref, ref, "-o", "-"}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"report", ref, ref, "-o", ref}, dir).code, 2);
  EXPECT_EQ(read_bytes(ref), read_bytes(kBimba));
  EXPECT_EQ(run_tpdm({"report", ref, ref}, dir).code, 2);  // -o is required
  EXPECT_EQ(run_tpdm({"report", ref, ref, "-o", dir.file("x.html"), "--display-triangles", "-1"}, dir).code, 2);
  const std::string table = dir.write("t.csv", "reference,distorted,mos\nref.off,ref.off,1\n");
  EXPECT_EQ(run_tpdm({"eval", table, "--report", "-"}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"batch", table, "--report", table}, dir).code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.html")));
}

TEST(ReportCommand, EvalAndBatchPagesHaveTheRowsAndTheScatters) {
  TempDir dir;
  std::string manifest = "model,reference,distorted,mos\n";
  for (int k = 1; k <= 3; ++k) manifest += "bimba," + kBimba + "," + noisy(dir, k) + "," + std::to_string(k) + "\n";
  manifest += "bimba," + kBimba + ",absent.ply,4\n";
  const std::string path = dir.write("m.csv", manifest);
  const Outcome e = run_tpdm({"eval", path, "--metrics", "tpdm,rms", "--report", dir.file("e.html")}, dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const json page = page_data(read_bytes(dir.file("e.html")));
  ASSERT_EQ(page["rows"].size(), 4u);
  EXPECT_EQ(page["mos_column"], "mos");
  ASSERT_EQ(page["scatters"].size(), 2u);
  EXPECT_EQ(page["scatters"][0]["column"], "tpdm");
  EXPECT_EQ(page["scatters"][1]["column"], "mrms_relative");
  EXPECT_DOUBLE_EQ(page["scatters"][0]["srocc"].get<double>(), 1.0);
  EXPECT_TRUE(page["rows"][3].contains("error"));
  // batch: the same rows; a mos column gives the scatters, none gives none.
  const Outcome b = run_tpdm({"batch", path, "--report", dir.file("b.html")}, dir);
  EXPECT_EQ(b.code, 3);  // a row failed
  EXPECT_EQ(page_data(read_bytes(dir.file("b.html")))["scatters"].size(), 1u);
  const std::string pairs = dir.write("p.csv", "reference,distorted\n" + kBimba + "," + dir.file("noisy_1.ply") + "\n");
  ASSERT_EQ(run_tpdm({"batch", pairs, "--report", dir.file("p.html")}, dir).code, 0);
  const json p = page_data(read_bytes(dir.file("p.html")));
  EXPECT_EQ(p["scatters"].size(), 0u);
  EXPECT_EQ(p["rows"].size(), 1u);
}
