// tpdm curvature (apps/curvature_command.cpp).
#include <gtest/gtest.h>

#include <algorithm>

#include "command_runner.hpp"

using namespace tpdm::test;

TEST(CurvatureCommand, CsvHasOneRowPerVertex) {
  TempDir dir;
  const std::string csv = dir.file("k.csv");
  ASSERT_EQ(run_tpdm({"curvature", kBimba, "--csv", csv}, dir).code, 0);
  const std::string text = read_bytes(csv);
  EXPECT_EQ(text.rfind("vertex,kmin,kmax,dmin_x,dmin_y,dmin_z,dmax_x,dmax_y,dmax_z\n", 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8857 + 1);
  EXPECT_EQ(run_tpdm({"curvature", kBimba}, dir).out, text);  // standard output by default
}

TEST(CurvatureCommand, TheMeshAsItsOwnOutputIsRefused) {
  TempDir dir;
  const std::string mesh = dir.write("c.off", read_bytes(kBimba));
  const Outcome r = run_tpdm({"curvature", mesh, "--csv", mesh}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(read_bytes(mesh), read_bytes(kBimba));
}
