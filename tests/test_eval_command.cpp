// tpdm eval (apps/eval_command.cpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "command_runner.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;
using json = nlohmann::json;

TEST(EvalCommand, SyntheticManifestWithAMissingRow) {
  TempDir dir;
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
  const std::string path = dir.write("synthetic.csv", manifest);
  const Outcome e = run_tpdm({"eval", path, "--metrics", "tpdm,rms", "--json"}, dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const json k = json::parse(e.out);
  EXPECT_EQ(k["evaluated"], 3);
  EXPECT_EQ(k["skipped"], 1);
  EXPECT_DOUBLE_EQ(k["table"]["bimba"]["tpdm"]["srocc"].get<double>(), 1.0);
  EXPECT_NE(e.err.find(":5: row skipped"), std::string::npos) << e.err;
  EXPECT_EQ(k["rows"][0]["model"], "bimba");
  EXPECT_EQ(k["rows"][0]["mos"], "1");
  EXPECT_EQ(run_tpdm({"eval", dir.file("none.csv")}, dir).code, 3);
}

TEST(EvalCommand, NoUsableRowIsADataErrorAndUndefinedCorrelationsAreNotZero) {
  TempDir dir;
  write_mesh(read_mesh(kBimba), dir.file("ref.ply"));
  const std::string none = dir.write("none.csv", "model,reference,distorted,mos\nb,ref.ply,gone.ply,1\nb,ref.ply,gone2.ply,2\n");
  const Outcome r = run_tpdm({"eval", none}, dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("no row could be evaluated"), std::string::npos) << r.err;
  // One usable row: computed, its correlations undefined (null), exit 0.
  const std::string one = dir.write("one.csv", "model,reference,distorted,mos\nb,ref.ply,ref.ply,1\nb,ref.ply,gone.ply,2\n");
  const Outcome o = run_tpdm({"eval", one, "--json"}, dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_TRUE(j["table"]["all models"]["tpdm"]["plcc"].is_null());
  EXPECT_TRUE(j["table"]["all models"]["tpdm"]["srocc"].is_null());
  const Outcome text = run_tpdm({"eval", one}, dir);
  EXPECT_NE(text.out.find("undef"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find(" 0.0 "), std::string::npos) << text.out;
}
