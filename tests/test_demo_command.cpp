// tpdm demo (apps/demo_command.cpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "command_runner.hpp"

using namespace tpdm::test;

TEST(DemoCommand, ShowsMasking) {
  TempDir dir;
  const Outcome r = run_tpdm({"demo", "--json"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["smooth"]["tpdm"].get<double>(), j["rough"]["tpdm"].get<double>());
}
