// tpdm render and compare --png (apps/render_command.cpp).
#include <gtest/gtest.h>

#include "command_runner.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;

namespace {

std::pair<unsigned, unsigned> png_size(const std::string& png) {
  auto be32 = [&](std::size_t at) {
    return (unsigned(std::uint8_t(png[at])) << 24) | (unsigned(std::uint8_t(png[at + 1])) << 16) |
           (unsigned(std::uint8_t(png[at + 2])) << 8) | unsigned(std::uint8_t(png[at + 3]));
  };
  if (png.size() < 24 || png.substr(1, 3) != "PNG") return {0, 0};
  return {be32(16), be32(20)};
}

}  // namespace

TEST(RenderCommand, MapsAndPairsToPngWithoutADisplay) {
  TempDir dir;
  NoiseOptions n;
  n.amplitude = 0.002;
  write_mesh(add_noise(read_mesh(kBimba), n), dir.file("noisy.ply"));
  const std::string map = dir.file("map.ply"), a = dir.file("a.png"), b = dir.file("b.png");
  ASSERT_EQ(run_tpdm({"compare", kBimba, dir.file("noisy.ply"), "--map", map, "--png", dir.file("c.png")}, dir).code, 0);
  EXPECT_EQ(png_size(read_bytes(dir.file("c.png"))), (std::pair<unsigned, unsigned>{1536, 720}));
  ASSERT_EQ(run_tpdm({"render", map, "--png", a, "--size", "640x480", "--view", "front"}, dir).code, 0);
  ASSERT_EQ(run_tpdm({"render", map, "--png", b, "--size", "640x480", "--view", "front", "--threads", "1"}, dir).code, 0);
  EXPECT_EQ(png_size(read_bytes(a)), (std::pair<unsigned, unsigned>{640, 480}));
  EXPECT_EQ(read_bytes(a), read_bytes(b));  // the same bytes, any thread count
  ASSERT_EQ(run_tpdm({"render", map, dir.file("noisy.ply"), "--png", b, "--view", "all"}, dir).code, 0);
  EXPECT_EQ(png_size(read_bytes(b)).first, 1536u);
  // Errors: a mesh without the values, a bad size, the PNG as an input.
  const Outcome none = run_tpdm({"render", kBimba, "--png", a}, dir);
  EXPECT_EQ(none.code, 3);
  EXPECT_NE(none.err.find("PLY files only"), std::string::npos) << none.err;
  EXPECT_EQ(run_tpdm({"render", map, "--png", a, "--size", "10x10"}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"render", map, "--png", map}, dir).code, 2);
  EXPECT_EQ(run_tpdm({"render", kBimba, "--no-values", "--png", a}, dir).code, 0);
}
