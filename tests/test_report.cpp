// HTML reports (src/report.cpp): the page is self-contained, its data is the
// comparison's JSON as given, its arrays are the meshes, a display-only
// simplification keeps each shown vertex's exact value, the same input gives
// the same bytes. What a browser shows is tests/python/test_report.py's.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "surfaces.hpp"
#include "tpdm/error.hpp"
#include "tpdm/report.hpp"

using namespace tpdm;
using tpdm::test::torus;
using json = nlohmann::json;

namespace {

// The text between `open` and the next "</script>", after the first `open`.
std::string script(const std::string& page, const std::string& open) {
  const std::size_t at = page.find(open);
  EXPECT_NE(at, std::string::npos) << open;
  if (at == std::string::npos) return "";
  const std::size_t begin = at + open.size(), end = page.find("</script>", begin);
  return page.substr(begin, end - begin);
}

std::vector<unsigned char> unbase64(const std::string& s) {
  auto digit = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::vector<unsigned char> out;
  unsigned v = 0;
  int bits = 0;
  for (char c : s) {
    const int d = digit(c);
    if (d < 0) continue;  // '=' padding
    v = (v << 6) | unsigned(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((v >> bits) & 255));
    }
  }
  return out;
}

template <class T>
std::vector<T> array(const std::string& page, const std::string& id) {
  const std::vector<unsigned char> bytes = unbase64(script(page, "id=\"" + id + "\">"));
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  return out;
}

json page_data(const std::string& page) { return json::parse(script(page, "id=\"tpdm-data\">")); }

struct Pair {
  Mesh reference = torus(1.0, 0.4, 60, 30);
  Mesh distorted = torus(1.0, 0.4, 60, 30, 0.01);
  std::vector<double> values;
  std::string result = R"({"version":"x","tpdm":0.0123,"score":0.25,"ltpdm_p95":0.031,"ltpdm_max":0.05,)"
                       R"("options":{"score_a":-1.14,"score_b":11.47}})";
  Pair() {
    for (std::size_t v = 0; v < reference.points.size(); ++v) values.push_back(0.05 * double(v % 97) / 96.0);
  }
};

}  // namespace

TEST(Report, PageFetchesNothing) {
  const Pair p;
  const std::string page = pair_report_html(p.reference, p.distorted, p.values, p.result);
  for (const char* s : {"<script src", "<link", "src=\"http", "href=\"http", "@import", "fetch(", "XMLHttpRequest"})
    EXPECT_EQ(page.find(s), std::string::npos) << s;
}

TEST(Report, DataIsTheResultJsonAndTheArraysAreTheMeshes) {
  const Pair p;
  const std::string page = pair_report_html(p.reference, p.distorted, p.values, p.result);
  const json d = page_data(page);
  EXPECT_EQ(d["kind"], "pair");
  EXPECT_EQ(d["result"], json::parse(p.result));
  EXPECT_EQ(d["curve"]["a"], -1.14);
  EXPECT_EQ(d["curve"]["b"], 11.47);
  EXPECT_DOUBLE_EQ(d["range"]["lo"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(d["range"]["hi"].get<double>(), 0.05);
  const json& ref = d["meshes"]["reference"];
  EXPECT_FALSE(ref["simplified"].get<bool>());
  const auto positions = array<float>(page, ref["positions"].get<std::string>());
  const auto indices = array<std::uint32_t>(page, ref["indices"].get<std::string>());
  const auto values = array<float>(page, ref["values"].get<std::string>());
  ASSERT_EQ(positions.size(), 3 * p.reference.points.size());
  ASSERT_EQ(indices.size(), 3 * p.reference.triangles.size());
  ASSERT_EQ(values.size(), p.values.size());
  for (std::size_t v = 0; v < values.size(); ++v) EXPECT_EQ(values[v], static_cast<float>(p.values[v]));
  for (std::size_t t = 0; t < p.reference.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(indices[3 * t + k], p.reference.triangles[t][k]);
  // Positions: centred on the reference's box, over its diagonal.
  Vec3 lo = p.reference.points[0], hi = lo;
  for (const Vec3& q : p.reference.points) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Vec3 centre = (lo + hi) / 2;
  for (std::size_t v = 0; v < p.reference.points.size(); v += 37)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(positions[3 * v + k], (p.reference.points[v][k] - centre[k]) / (hi - lo).norm(), 1e-6);
}

TEST(Report, DisplaySimplificationKeepsExactValues) {
  const Pair p;
  PairReportOptions o;
  o.display_triangles = 500;
  const std::string page = pair_report_html(p.reference, p.distorted, p.values, p.result, o);
  const json d = page_data(page);
  const json& ref = d["meshes"]["reference"];
  EXPECT_TRUE(ref["simplified"].get<bool>());
  EXPECT_EQ(ref["triangles"], p.reference.triangles.size());
  EXPECT_LE(ref["shown_triangles"].get<std::size_t>(), 500u);
  EXPECT_GT(ref["shown_triangles"].get<std::size_t>(), 100u);
  EXPECT_TRUE(d["meshes"]["distorted"]["simplified"].get<bool>());
  // Each shown vertex is a vertex of the mesh, with its value.
  std::set<float> exact;
  for (double v : p.values) exact.insert(static_cast<float>(v));
  const auto values = array<float>(page, ref["values"].get<std::string>());
  ASSERT_EQ(values.size(), ref["shown_vertices"].get<std::size_t>());
  for (float v : values) EXPECT_TRUE(exact.count(v)) << v;
  // The range still comes from the whole mesh.
  EXPECT_DOUBLE_EQ(d["range"]["max"].get<double>(), 0.05);
}

TEST(Report, SameInputSameBytes) {
  const Pair p;
  PairReportOptions o;
  o.display_triangles = 1000;
  EXPECT_EQ(pair_report_html(p.reference, p.distorted, p.values, p.result, o),
            pair_report_html(p.reference, p.distorted, p.values, p.result, o));
}

TEST(Report, TextCannotCloseTheScripts) {
  const Pair p;
  PairReportOptions o;
  o.title = "</script><script>alert(1)</script> & <b>";
  const std::string result = R"x({"tpdm":0.1,"warnings":["</script><script>alert(2)"]})x";
  const std::string page = pair_report_html(p.reference, p.distorted, p.values, result, o);
  EXPECT_EQ(page.find("alert(1)</script>"), std::string::npos);
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  const json d = page_data(page);
  EXPECT_EQ(d["title"], o.title);  // the same text, once parsed
  EXPECT_EQ(d["result"]["warnings"][0], "</script><script>alert(2)");
  EXPECT_NE(page.find("<title>&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt; &amp; &lt;b&gt;</title>"),
            std::string::npos);
}

TEST(Report, RangeAndErrors) {
  const Pair p;
  PairReportOptions o;
  o.lo = 0.01;
  o.hi = 0.02;
  const json d = page_data(pair_report_html(p.reference, p.distorted, p.values, p.result, o));
  EXPECT_DOUBLE_EQ(d["range"]["lo"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(d["range"]["hi"].get<double>(), 0.02);
  o.hi = 0.005;  // below lo
  EXPECT_THROW(validate(o), Error);
  std::vector<double> short_values(p.values.begin(), p.values.begin() + 10);
  EXPECT_THROW(pair_report_html(p.reference, p.distorted, short_values, p.result), Error);
  EXPECT_THROW(pair_report_html(p.reference, p.distorted, p.values, "{not json"), Error);
}

TEST(Report, TableHasItsRowsAndEachMetricsCurve) {
  TableReport t;
  t.title = "db.csv";
  t.columns = {"reference", "distorted", "model", "mos", "tpdm"};
  t.mos_column = "mos";
  t.model_column = "model";
  for (int i = 0; i < 5; ++i)
    t.rows.push_back(json{{"line", i + 2}, {"reference", "r.off"}, {"distorted", "d" + std::to_string(i)},
                          {"model", "m"}, {"mos", std::to_string(1 + i)}, {"tpdm", 0.1 * i}}
                         .dump());
  t.rows.push_back(json{{"line", 7}, {"reference", "r.off"}, {"distorted", "gone"}, {"model", "m"}, {"mos", "3"},
                        {"tpdm", nullptr}, {"error", "gone: cannot open"}}
                       .dump());
  PsychometricFit fit;
  fit.a = -1, fit.b = 5;
  t.scatters.push_back({"tpdm", "TPDM", fit, 0.9, 0.8});
  const std::string page = table_report_html(t);
  const json d = page_data(page);
  EXPECT_EQ(d["kind"], "table");
  ASSERT_EQ(d["rows"].size(), 6u);
  EXPECT_EQ(d["rows"][3]["mos"], 4.0);  // a number, from the CSV's text
  EXPECT_EQ(d["columns"].back(), "error");  // a failed row says why
  const json& s = d["scatters"][0];
  EXPECT_EQ(s["plcc"], 0.9);
  // The curve: MOS = lo + (hi - lo) Phi(a + b x), lo and hi the MOS range (1 and 5).
  ASSERT_EQ(s["curve"].size(), 101u);
  for (const json& q : s["curve"]) {
    const double x = q[0], y = q[1];
    EXPECT_NEAR(y, 1 + 4 * 0.5 * std::erfc(-(fit.a + fit.b * x) / std::sqrt(2.0)), 1e-12);
  }
  EXPECT_EQ(page, table_report_html(t));
}
