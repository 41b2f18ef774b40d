// Self-contained HTML reports: the page's own code (src/report/, embedded at
// build time), its data as JSON and the meshes as base64 binary arrays.
#include "tpdm/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <nlohmann/json.hpp>

#include "simplification.hpp"
#include "tpdm/error.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/version.hpp"

namespace tpdm {

namespace {

#include "report_assets.inc"  // kPageHtml, kReportCss, kCommonJs, kPairJs, kTableJs

using json = nlohmann::ordered_json;

std::string base64(const void* data, std::size_t size) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += kDigits[(v >> s) & 63];
  }
  if (i < size) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string html_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// JSON inside <script>: '<' only occurs in strings, where \u003c is the same.
std::string script_json(const json& j) {
  const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

// The page: the template's @NAME@ fields filled in one pass (what is put in
// is never scanned again).
std::string fill_page(std::string_view kind, std::string_view title, const json& data, std::string_view arrays,
                      std::string_view script) {
  const std::string data_text = script_json(data), title_text = html_escape(title);
  const std::string scripts = std::string(kCommonJs) + "\n" + std::string(script);
  std::string out;
  out.reserve(kPageHtml.size() + kReportCss.size() + data_text.size() + arrays.size() + scripts.size() + 256);
  std::size_t at = 0;
  while (at < kPageHtml.size()) {
    const std::size_t open = kPageHtml.find('@', at);
    if (open == std::string_view::npos) break;
    const std::size_t close = kPageHtml.find('@', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view name = kPageHtml.substr(open + 1, close - open - 1);
    std::string_view value;
    bool known = true;
    if (name == "VERSION") value = version();
    else if (name == "TITLE") value = title_text;
    else if (name == "KIND") value = kind;
    else if (name == "STYLE") value = kReportCss;
    else if (name == "DATA") value = data_text;
    else if (name == "ARRAYS") value = arrays;
    else if (name == "SCRIPT") value = scripts;
    else known = false;
    if (!known) {  // a lone '@' of the template's text
      out.append(kPageHtml.substr(at, open + 1 - at));
      at = open + 1;
      continue;
    }
    out.append(kPageHtml.substr(at, open - at));
    out.append(value);
    at = close + 1;
  }
  out.append(kPageHtml.substr(at));
  return out;
}

json parse_object(std::string_view text, const char* what) {
  json j = json::parse(text, nullptr, false);
  if (!j.is_object()) throw Error(ErrorCode::usage, std::string("report: ") + what + " is not a JSON object");
  return j;
}

template <class T>
std::string array_script(const std::string& id, const std::vector<T>& values) {
  return "<script type=\"application/octet-stream\" id=\"" + id + "\">" +
         base64(values.data(), values.size() * sizeof(T)) + "</script>\n";
}

struct DisplayMesh {
  std::vector<float> positions;  // 3 per vertex, centred on the reference's box and over its diagonal
  std::vector<std::uint32_t> indices;
  std::vector<float> values;     // per vertex, when the mesh has values
  bool simplified = false;
};

DisplayMesh display_mesh(const Mesh& mesh, std::span<const double> values, const Vec3& centre, double scale,
                         std::size_t limit) {
  DisplayMesh d;
  Mesh simplified;
  std::vector<Index> kept;
  const Mesh* shown = &mesh;
  if (limit > 0 && mesh.triangles.size() > limit) {
    try {
      simplified = detail::simplify_to(mesh, limit, &kept);
      shown = &simplified;
      d.simplified = true;
    } catch (const Error&) {
      kept.clear();  // nothing left to show of a simplified copy: the whole mesh
    }
  }
  d.positions.resize(3 * shown->points.size());
  for (std::size_t v = 0; v < shown->points.size(); ++v)
    for (int k = 0; k < 3; ++k) d.positions[3 * v + k] = static_cast<float>((shown->points[v][k] - centre[k]) * scale);
  d.indices.resize(3 * shown->triangles.size());
  for (std::size_t f = 0; f < shown->triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) d.indices[3 * f + k] = shown->triangles[f][k];
  if (!values.empty()) {
    d.values.resize(shown->points.size());
    for (std::size_t v = 0; v < shown->points.size(); ++v)
      d.values[v] = static_cast<float>(values[d.simplified ? kept[v] : v]);
  }
  return d;
}

json mesh_entry(const Mesh& mesh, const DisplayMesh& d, const std::string& side) {
  json j = {{"vertices", mesh.points.size()}, {"triangles", mesh.triangles.size()},
            {"shown_vertices", d.positions.size() / 3}, {"shown_triangles", d.indices.size() / 3},
            {"simplified", d.simplified}, {"positions", side + "-positions"}, {"indices", side + "-indices"}};
  j["values"] = d.values.empty() ? json(nullptr) : json(side + "-values");
  return j;
}

json colour_table(Colormap map) {
  json c = json::array();
  for (int i = 0; i < 256; ++i)
    for (std::uint8_t x : colour_of(map, i / 255.0)) c.push_back(x);
  return c;
}

// A field holding a number as text (a table's carried column) as the number.
void numbers_from_text(json& row) {
  for (auto it = row.begin(); it != row.end(); ++it) {
    if (!it->is_string() || it.key() == "reference" || it.key() == "distorted" || it.key() == "error") continue;
    const std::string& s = it->get_ref<const std::string&>();
    double x = 0;
    const char* end = s.data() + s.size();
    const auto [p, ec] = std::from_chars(s.data(), end, x);
    if (ec == std::errc() && p == end && !s.empty() && std::isfinite(x)) *it = x;
  }
}

}  // namespace

void validate(const PairReportOptions& o) {
  if ((o.lo && !std::isfinite(*o.lo)) || (o.hi && !std::isfinite(*o.hi)) || (o.lo && o.hi && !(*o.lo < *o.hi)))
    throw Error(ErrorCode::usage, "invalid option: the report's range needs finite LO < HI");
}

std::string pair_report_html(const Mesh& reference, const Mesh& distorted, std::span<const double> values,
                             std::string_view result_json, const PairReportOptions& o) {
  validate(o);
  if (!values.empty() && values.size() != reference.points.size())
    throw Error(ErrorCode::usage, "report: " + std::to_string(values.size()) + " values for " +
                                      std::to_string(reference.points.size()) + " reference vertices");
  const json result = parse_object(result_json, "the comparison's JSON");
  const BoundingBox box = bounding_box(reference);
  const Vec3 centre = box.center();
  const double diagonal = box.diagonal();
  const double scale = diagonal > 0 && std::isfinite(1 / diagonal) ? 1 / diagonal : 1.0;
  // Both display copies at once (each simplification runs on one thread).
  DisplayMesh ref, dist;
  std::exception_ptr failed[2];
#pragma omp parallel sections num_threads(2)
  {
#pragma omp section
    try {
      ref = display_mesh(reference, values, centre, scale, o.display_triangles);
    } catch (...) {
      failed[0] = std::current_exception();
    }
#pragma omp section
    try {
      dist = display_mesh(distorted, {}, centre, scale, o.display_triangles);
    } catch (...) {
      failed[1] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);

  // The range: the referenced vertices' values.
  std::vector<std::uint8_t> used(reference.points.size(), 0);
  for (const Triangle& t : reference.triangles)
    for (Index v : t) used[v] = 1;
  double vmin = 0, vmax = 0;
  for (std::size_t v = 0; v < values.size(); ++v)
    if (used[v] && std::isfinite(values[v])) vmin = std::min(vmin, values[v]), vmax = std::max(vmax, values[v]);
  const double lo = o.lo.value_or(0.0), hi = o.hi.value_or(vmax > lo ? vmax : lo + 1);
  json data = {{"kind", "pair"}, {"result", result}, {"value_name", o.value_name},
               {"colormap", colormap_name(o.colormap)}, {"colours", colour_table(o.colormap)},
               {"range", {{"lo", lo}, {"hi", hi}, {"min", std::min(vmin, lo)}, {"max", std::max(vmax, hi)}}},
               {"display_triangles", o.display_triangles},
               {"meshes", {{"reference", mesh_entry(reference, ref, "reference")}, {"distorted", mesh_entry(distorted, dist, "distorted")}}}};
  if (result.contains("tpdm")) {
    const json opts = result.value("options", json::object());
    const double a = opts.value("score_a", kPaperScoreA), b = opts.value("score_b", kPaperScoreB);
    const double top = std::max(0.35, 1.15 * result["tpdm"].get<double>());
    json points = json::array();
    for (int i = 0; i <= 100; ++i) {
      const double x = top * i / 100.0;
      points.push_back({x, psychometric_score(x, a, b)});
    }
    data["curve"] = {{"a", a}, {"b", b}, {"points", points}};
  }
  std::string title = o.title;
  const auto file = [&](const char* side) {
    const auto it = result.find(side);
    return it != result.end() && it->is_object() ? it->value("file", std::string(side)) : std::string(side);
  };
  if (title.empty()) title = "tpdm: " + file("reference") + " | " + file("distorted");
  data["title"] = title;
  std::string arrays = array_script("reference-positions", ref.positions) + array_script("reference-indices", ref.indices) +
                       array_script("distorted-positions", dist.positions) + array_script("distorted-indices", dist.indices);
  if (!ref.values.empty()) arrays += array_script("reference-values", ref.values);
  return fill_page("pair", title, data, arrays, kPairJs);
}

std::string table_report_html(const TableReport& r) {
  json rows = json::array();
  for (const std::string& text : r.rows) {
    json row = parse_object(text, "a row's JSON");
    numbers_from_text(row);
    rows.push_back(std::move(row));
  }
  double mos_lo = INFINITY, mos_hi = -INFINITY;
  if (!r.mos_column.empty())
    for (const json& row : rows)
      if (row.contains(r.mos_column) && row[r.mos_column].is_number()) {
        const double m = row[r.mos_column].get<double>();
        mos_lo = std::min(mos_lo, m), mos_hi = std::max(mos_hi, m);
      }
  json scatters = json::array();
  for (const ReportScatter& s : r.scatters) {
    json curve = json::array();
    double x0 = 0, x1 = 0;
    for (const json& row : rows)
      if (row.contains(s.column) && row[s.column].is_number()) x1 = std::max(x1, row[s.column].get<double>()), x0 = std::min(x0, row[s.column].get<double>());
    if (s.fit && mos_hi >= mos_lo && x1 > x0)
      for (int i = 0; i <= 100; ++i) {
        const double x = x0 + (x1 - x0) * i / 100.0;
        curve.push_back({x, mos_lo + (mos_hi - mos_lo) * normal_cdf(s.fit->a + s.fit->b * x)});
      }
    auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    json fit = s.fit ? json{{"a", s.fit->a}, {"b", s.fit->b}, {"residual", s.fit->residual}} : json(nullptr);
    scatters.push_back({{"column", s.column}, {"label", s.label.empty() ? s.column : s.label}, {"fit", fit},
                        {"plcc", number(s.plcc)}, {"srocc", number(s.srocc)}, {"curve", curve}});
  }
  std::vector<std::string> columns = r.columns;  // and a failed row's error
  if (std::any_of(rows.begin(), rows.end(), [](const json& row) { return row.contains("error"); }) &&
      std::find(columns.begin(), columns.end(), "error") == columns.end())
    columns.push_back("error");
  json data = {{"kind", "table"}, {"title", r.title}, {"columns", columns}, {"rows", rows},
               {"mos_column", r.mos_column}, {"model_column", r.model_column}, {"scatters", scatters}};
  return fill_page("table", r.title, data, "", kTableJs);
}

}  // namespace tpdm
