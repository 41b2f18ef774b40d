// tpdm quantization (apps/quantization_command.cpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "command_runner.hpp"

using namespace tpdm::test;

TEST(QuantizationCommand, JsonRowsAndTheChosenLevel) {
  TempDir dir;
  const Outcome q = run_tpdm({"quantization", kBimba, "--min-bits", "9", "--max-bits", "12", "--json"}, dir);
  ASSERT_EQ(q.code, 0) << q.err;
  const auto j = nlohmann::json::parse(q.out);
  EXPECT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["global_choice"], 11);
  // Progress, forced into a log: one line per level.
  const Outcome logged = run_tpdm({"quantization", kBimba, "--min-bits", "9", "--max-bits", "10", "--progress"}, dir);
  EXPECT_NE(logged.err.find("tpdm quantization: [1/2] 9 bits per coordinate"), std::string::npos) << logged.err;
  EXPECT_NE(logged.err.find("tpdm quantization: [2/2] 10 bits per coordinate"), std::string::npos) << logged.err;
  EXPECT_EQ(run_tpdm({"quantization", kBimba, "--min-bits", "9", "--max-bits", "10"}, dir).err, "");  // not a terminal
}
