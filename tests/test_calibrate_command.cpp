// tpdm calibrate (apps/calibrate_command.cpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "command_runner.hpp"
#include "tpdm/io.hpp"

using namespace tpdm::test;

TEST(CalibrateCommand, ReachesTheTargetAndWritesTheMesh) {
  TempDir dir;
  const std::string out = dir.file("cal.ply");
  const Outcome c = run_tpdm({"calibrate", kBimba, "--distortion", "noise", "--target-score", "0.5", "--out", out, "--json"}, dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const auto k = nlohmann::json::parse(c.out);
  EXPECT_NEAR(k["score"].get<double>(), 0.5, 0.01);
  EXPECT_EQ(tpdm::read_mesh(out).points.size(), 8857u);
}

TEST(CalibrateCommand, AnUnreachableTargetIsSaidBeforeTheWork) {
  TempDir dir;
  const Outcome low = run_tpdm({"calibrate", kBimba, "--distortion", "noise", "--target-score", "0.05"}, dir);
  EXPECT_EQ(low.code, 2);
  EXPECT_NE(low.err.find("identical meshes already score 0.1271"), std::string::npos) << low.err;
  // Above the strongest smoothing in range: one evaluation, not forty.
  const Outcome high = run_tpdm({"calibrate", kBimba, "--distortion", "taubin", "--target-score", "0.95", "--progress"}, dir);
  EXPECT_EQ(high.code, 2);
  EXPECT_NE(high.err.find("the strongest smoothing (200 Taubin iterations) scores"), std::string::npos) << high.err;
  EXPECT_EQ(high.err.find("[2]"), std::string::npos) << high.err;
}
