// Pictures (src/render.cpp, src/colormap.cpp): the map's colours are the
// colour bar's, the picture is the same bytes for any thread count, PNG.
#include <gtest/gtest.h>

#include "tpdm/colormap.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/render.hpp"

using namespace tpdm;

namespace {

// A flat grid in the plane z = 0, facing +z, from x = 0 to 1: values = x.
Mesh grid(int n, std::vector<double>& values) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.points.emplace_back(double(i) / n, double(j) / n, 0);
      values.push_back(double(i) / n);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = static_cast<Index>(j * (n + 1) + i), b = a + 1, c = a + static_cast<Index>(n + 1), d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

int distance(Rgb a, Rgb b) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a[k]) - int(b[k])));
  return d;
}

}  // namespace

TEST(Render, ExtremeVerticesGetTheColourBarsEndColours) {
  std::vector<double> values;
  const Mesh m = grid(20, values);
  for (Colormap map : {Colormap::perceptual, Colormap::jet}) {
    RenderOptions o;
    o.width = 400;
    o.height = 400;
    o.view = View::front;
    o.supersample = 1;
    o.colormap = map;
    const Image img = render_map(m, values, o);
    ASSERT_EQ(img.width, 400);
    ASSERT_EQ(img.height, 400);
    // The row through the middle of the grid: its first and last covered pixels.
    const int y = 175;
    int first = -1, last = -1;
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y) != Rgb{255, 255, 255}) {
        if (first < 0) first = x;
        last = x;
      }
    ASSERT_GT(last - first, 300) << colormap_name(map);
    // The grid faces the headlight: its colours are the colour map's, unshaded.
    EXPECT_LE(distance(img.at(first, y), colour_of(map, 0.0)), 3) << colormap_name(map);
    EXPECT_LE(distance(img.at(last, y), colour_of(map, 1.0)), 3) << colormap_name(map);
    // The colour bar (the bottom strip): its ends are the same colours.
    int bar_y = -1;
    for (int yy = img.height - 1; yy > img.height / 2 && bar_y < 0; --yy)
      if (img.at(img.width / 2, yy) != Rgb{255, 255, 255} && img.at(img.width / 5, yy) == colour_of(map, 0.0)) bar_y = yy;
    ASSERT_GE(bar_y, 0) << colormap_name(map);
    EXPECT_EQ(img.at(img.width / 5, bar_y), colour_of(map, 0.0));
    EXPECT_EQ(img.at(img.width - img.width / 5 - 1, bar_y), colour_of(map, 1.0));
  }
}

TEST(Render, SameBytesWhateverTheThreadCount) {
  const Mesh m = read_mesh(TPDM_TEST_DATA "/cow.off");
  std::vector<double> values(m.points.size());
  for (std::size_t v = 0; v < values.size(); ++v) values[v] = m.points[v][1];
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.title = "cow";
  std::string first;
  for (int threads : {1, 2, 3}) {
    set_thread_count(threads);
    const std::string png = encode_png(render_map(m, values, o));
    if (first.empty()) first = png;
    EXPECT_EQ(png, first) << threads << " threads";
  }
  set_thread_count(0);
  EXPECT_EQ(first.substr(1, 3), "PNG");
  // Width and height in the IHDR chunk, big endian.
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(first[at])) << 24) | (std::uint32_t(std::uint8_t(first[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(first[at + 2])) << 8) | std::uint32_t(std::uint8_t(first[at + 3]));
  };
  EXPECT_EQ(be32(16), 320u);
  EXPECT_EQ(be32(20), 240u);
  o.view = View::all;
  EXPECT_EQ(encode_png(render_map(m, values, o)), encode_png(render_map(m, values, o)));
}

TEST(Render, OptionsAreChecked) {
  std::vector<double> values;
  const Mesh m = grid(2, values);
  RenderOptions o;
  o.width = 10;
  EXPECT_THROW(render_map(m, values, o), Error);
  o = RenderOptions{};
  o.lo = 1;
  o.hi = 0;
  EXPECT_THROW(render_map(m, values, o), Error);
  o = RenderOptions{};
  EXPECT_THROW(render_map(m, std::vector<double>(3, 0.0), o), Error);  // not one per vertex
  EXPECT_EQ(parse_view("top"), View::top);
  EXPECT_FALSE(parse_view("up"));
  EXPECT_EQ(parse_colormap("jet"), Colormap::jet);
}

TEST(Colormap, PerceptualLightnessRisesSteadily) {
  // Relative luminance of the sRGB colours rises from one end to the other.
  auto lum = [](Rgb c) {
    auto lin = [](double u) { u /= 255; return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4); };
    return 0.2126 * lin(c[0]) + 0.7152 * lin(c[1]) + 0.0722 * lin(c[2]);
  };
  double last = -1;
  for (int i = 0; i <= 64; ++i) {
    const double l = lum(colour_of(Colormap::perceptual, i / 64.0));
    EXPECT_GT(l, last) << i;
    last = l;
  }
  EXPECT_EQ(colour_of(Colormap::jet, 0), (Rgb{0, 0, 255}));
  EXPECT_EQ(colour_of(Colormap::jet, 1), (Rgb{255, 0, 0}));
  EXPECT_EQ(colour_of(Colormap::gray, std::nan("")), (Rgb{0, 0, 0}));
}
