// tpdm compare REF DIST [DIST ...]: TPDM (and Hausdorff, RMS) of one or many
// distorted meshes against a reference, or of a sequence of frames; and
// tpdm report REF DIST -o PAGE.html, the same comparison written as a page.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "tpdm/distance_map.hpp"
#include "tpdm/error.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/records.hpp"
#include "tpdm/output.hpp"
#include "tpdm/render.hpp"
#include "tpdm/report.hpp"
#include "tpdm/statistics.hpp"

namespace tpdm::app {

namespace {

using json = nlohmann::ordered_json;

struct CompareArgs {
  std::vector<std::string> meshes;  // REF DIST [DIST ...]; patterns with --frames
  std::string metrics = "tpdm";
  SamplingOptions sampling;
  bool json = false;
  std::string csv, map, per_vertex, frames;
  std::string map_metric = "tpdm";
  bool map_metric_given = false;
  std::vector<double> map_range;  // empty or {lo, hi}, for --map and --png
  std::string png, report;
  std::size_t display_triangles = PairReportOptions{}.display_triangles;
  PictureArgs picture;
  CompareOptions options;
  Msdm2Options msdm2;
  FmpdOptions fmpd;
  CLI::Option* samples_option = nullptr;
};

struct Frames {
  long long first = 0, last = 0, step = 1;
};

Frames parse_frames(const std::string& text) {
  Frames f;
  long long v[3] = {0, 0, 1};
  int n = 0;
  std::size_t at = 0;
  while (n < 3) {
    const std::size_t colon = text.find(':', at);
    const std::string part = text.substr(at, colon == std::string::npos ? std::string::npos : colon - at);
    try {
      std::size_t used = 0;
      v[n++] = std::stoll(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      usage_error("--frames " + text + ": expected FIRST:LAST or FIRST:LAST:STEP (integers)");
    }
    if (colon == std::string::npos) break;
    at = colon + 1;
  }
  if (n < 2) usage_error("--frames " + text + ": expected FIRST:LAST or FIRST:LAST:STEP");
  f.first = v[0], f.last = v[1], f.step = v[2];
  if (f.step <= 0 || f.last < f.first) usage_error("--frames " + text + ": need FIRST <= LAST and STEP > 0");
  if ((f.last - f.first) / f.step >= 1000000) usage_error("--frames " + text + ": more than a million frames");
  return f;
}

// The value the map colours, per reference vertex.
const std::vector<double>& map_values(const PairResult& r, const std::string& metric, const std::vector<double>& distances) {
  if (metric == "hausdorff") return r.tpdm ? r.tpdm->distance : distances;
  if (metric == "msdm2") {
    if (r.msdm2->local_reverse.empty()) throw Error(ErrorCode::usage, "--map-metric msdm2 needs both MSDM2 directions");
    return r.msdm2->local_reverse;
  }
  if (metric == "fmpd") return r.fmpd->local_reference;
  return r.tpdm->ltpdm;
}

// What the map shows, in words (long: under a picture's colour bar).
std::string value_name(const std::string& metric, bool long_name) {
  if (metric == "hausdorff") return long_name ? "distance to the distorted surface" : "distance";
  if (metric == "msdm2") return long_name ? "local MSDM2 (reference onto distorted)" : "MSDM2";
  if (metric == "fmpd") return long_name ? "local roughness of the reference (FMPD)" : "roughness";
  return "LTPDM";
}

// One row per reference vertex: what the metric computed there.
std::string per_vertex_csv(const Mesh& ref, const PairResult& r, const std::vector<double>& distances) {
  const std::vector<std::uint8_t> used = referenced_vertices(ref);
  const bool tpdm = r.tpdm.has_value();
  std::string out = tpdm ? "vertex,used,x,y,z,ltpdm,ltd,rw_gamma,rw_kappa,distance\n" : "vertex,used,x,y,z,distance\n";
  out.reserve(out.size() + ref.points.size() * (tpdm ? 160 : 80));
  const std::vector<double>& d = tpdm ? r.tpdm->distance : distances;
  for (std::size_t v = 0; v < ref.points.size(); ++v) {
    out += std::to_string(v);
    out += used[v] ? ",1" : ",0";
    for (int k = 0; k < 3; ++k) {
      out += ',';
      put_number(out, ref.points[v][k]);
    }
    if (tpdm) {
      const CompareResult& c = *r.tpdm;
      for (double x : {c.ltpdm[v], c.ltd[v], c.rw_gamma[v], c.rw_kappa[v]}) {
        out += ',';
        put_number(out, x);
      }
    }
    out += ',';
    put_number(out, d[v]);
    out += '\n';
  }
  return out;
}

void print_distances(const SurfaceDistance& d) {
  std::printf("Hausdorff %.6g (%.4g of the diagonal), one-sided %.6g / %.6g\n", d.hausdorff, d.hausdorff / d.diagonal,
              d.ab.hausdorff, d.ba.hausdorff);
  std::printf("RMS       %.6g (%.4g of the diagonal), MRMS %.6g, one-sided %.6g / %.6g\n", d.rms, d.rms / d.diagonal,
              d.mrms, d.ab.rms, d.ba.rms);
}

void print_summary(const PairResult& r, const CompareArgs& a, const std::map<std::string, std::string>& written) {
  const CompareOptions& o = a.options;
  if (r.tpdm) {
    const CompareResult& c = *r.tpdm;
    std::printf("TPDM    %.6g   (eq. 6: 0 = no visible difference)\n", c.tpdm);
    std::printf("score   %.6g   (eq. 7: psychometric scale, Phi(%g + %g * TPDM))\n", c.score, o.score_a, o.score_b);
    std::printf("LTPDM   p%g %.6g, max %.6g", o.local_percentile, c.ltpdm_p95, c.ltpdm_max);
    if (r.ltpdm_summary) std::printf(", mean %.6g (std %.6g)", r.ltpdm_summary->mean, r.ltpdm_summary->std);
    std::printf("\n");
  }
  std::printf("reference  %s: %zu vertices, %zu triangles\n", r.reference.file.c_str(), r.reference.vertices,
              r.reference.faces);
  std::printf("distorted  %s: %zu vertices, %zu triangles\n", r.distorted.file.c_str(), r.distorted.vertices,
              r.distorted.faces);
  if (r.tpdm) {
    const CompareResult& c = *r.tpdm;
    std::printf("radius  %.6g (%g x reference diagonal), %.1f vertices per ball\n", c.radius, o.radius_ratio,
                c.mean_ball_vertices);
    if (c.misprojected)
      std::printf("repaired %zu %s onto another component\n", c.misprojected,
                  c.misprojected == 1 ? "vertex that projects" : "vertices that project");
    if (o.weld) std::printf("welded  %zu + %zu coincident vertices\n", c.welded_reference, c.welded_distorted);
  }
  if (r.msdm2 && std::isnan(r.msdm2->reverse))
    std::printf("MSDM2   %.6g   (distorted onto reference, as MEPP2)\n", r.msdm2->msdm2);
  else if (r.msdm2)
    std::printf("MSDM2   %.6g   (distorted onto reference, as MEPP2; reverse %.6g, mean %.6g)\n", r.msdm2->msdm2,
                r.msdm2->reverse, r.msdm2->symmetric);
  if (r.fmpd)
    std::printf("FMPD    %.6g   (unclamped %.6g; global roughness %.6g / %.6g)\n", r.fmpd->fmpd, r.fmpd->unclamped,
                r.fmpd->global_reference, r.fmpd->global_distorted);
  if (r.distances) print_distances(*r.distances);
  for (const auto& [what, path] : written) std::printf("%-7s %s\n", what.c_str(), path.c_str());
  std::printf("time    %.3f s\n", r.seconds);
}

// Extra JSON fields naming the files written.
std::string written_json(const std::map<std::string, std::string>& written) {
  json j = json::object();
  for (const auto& [what, path] : written) j[what == "per-vertex" ? "per_vertex" : what] = path;
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

class CompareCommand {
 public:
  // `report`: the command `tpdm report REF DIST -o PAGE.html` (one pair,
  // the page required), otherwise `tpdm compare`.
  CompareCommand(CLI::App& app, Context& ctx, bool report) : ctx_(ctx), report_command_(report) {
    CLI::App* c = report ? app.add_subcommand("report", "a self-contained HTML page of one comparison (3D views, numbers, plots)")
                         : app.add_subcommand("compare", "TPDM between a reference mesh and one or more distorted ones");
    if (report) {
      c->add_option("MESHES", a_.meshes, "REF DIST: the reference and the distorted mesh (.off .obj .ply .stl, '-' for standard input)")
          ->required()
          ->expected(2);
      c->add_option("-o,--output", a_.report, "the page to write (HTML; opens in a browser with no network)")->required();
    } else {
      c->add_option("MESHES", a_.meshes,
                    "REF DIST [DIST ...]: the reference, then distorted meshes (.off .obj .ply .stl, '-' for standard "
                    "input); with --frames, patterns such as ref_%04d.ply dist_%04d.ply")
          ->required()
          ->expected(2, -1);
      c->add_option("--report", a_.report, "write a self-contained HTML page (3D views, numbers, plots); %d numbers it per row");
    }
    c->add_option("--display-triangles", a_.display_triangles,
                  "report: meshes above this many triangles are simplified for display only (0: never)")
        ->check(int_range(0, 1000000000))->capture_default_str();
    c->add_flag("--json", a_.json, "print JSON instead of the summary (an array with several distorted meshes)");
    c->add_option("--csv", a_.csv, "write one CSV row per distorted mesh (the columns of tpdm batch); - for standard output");
    c->add_option("--map", a_.map, "write the map on the reference as PLY (quality + colours); %d numbers it per row");
    c->add_option("--map-range", a_.map_range, "values of the ends of the colour ramp (default 0 to the maximum)")
        ->expected(2);
    c->add_option("--map-metric", a_.map_metric, "what the map colours: tpdm (LTPDM), hausdorff (distance to the distorted surface), "
                  "msdm2 (local MSDM2 of the reference's vertices) or fmpd (the reference's local roughness)")
        ->check(CLI::IsMember({"tpdm", "hausdorff", "msdm2", "fmpd"}))
        ->each([this](const std::string&) { a_.map_metric_given = true; });
    c->add_option("--png", a_.png, "write a picture: reference, distorted and map side by side (--view all: the map from seven sides); %d numbers it per row");
    add_picture_options(c, a_.picture);
    c->add_option("--per-vertex", a_.per_vertex,
                  "write one CSV row per reference vertex: LTPDM, LTD, RW_gamma, RW_kappa, distance; - for standard output");
    c->add_option("--metrics", a_.metrics, "any of tpdm,msdm2,fmpd,hausdorff,rms")->capture_default_str();
    a_.samples_option = c->add_option("--samples-per-face", a_.sampling.samples_per_face,
                                      "Hausdorff/RMS: points per triangle besides the vertices, 0 to 1000")
                            ->check(int_range(0, 1000))
                            ->capture_default_str();
    c->add_option("--frames", a_.frames, "FIRST:LAST[:STEP]: REF and DIST are patterns (%d, %04d); one row per frame");
    add_metric_options(c, a_.options);
    add_msdm2_fmpd_options(c, a_.msdm2, a_.fmpd);
  }

  int run();

 private:
  void check_combinations();
  // The outputs of one row (map, per-vertex values) once it is computed.
  void write_row_outputs(const PairResult& r, const Mesh& ref, const Mesh& dist, long long number,
                         std::map<std::string, std::string>& written);
  int run_one();
  int run_many();

  Context& ctx_;
  bool report_command_ = false;
  CompareArgs a_;
  std::vector<MetricKind> metrics_;
  PairOptions po_;
  bool many_ = false;
};

void CompareCommand::check_combinations() {
  metrics_ = parse_metrics(a_.metrics);
  const bool tpdm = wants(metrics_, MetricKind::tpdm);
  const bool geometric = wants(metrics_, MetricKind::hausdorff) || wants(metrics_, MetricKind::rms);
  if (!a_.frames.empty() && a_.meshes.size() != 2) usage_error("--frames takes two patterns: REF DIST");
  many_ = a_.meshes.size() > 2 || !a_.frames.empty();
  if (!a_.frames.empty() && !has_number_pattern(a_.meshes[1]))
    usage_error("--frames: DIST " + a_.meshes[1] + " has no frame number pattern (%d, %04d)");
  if (many_) {
    for (const auto& [option, path] : {std::pair<std::string, std::string>{"--map", a_.map}, {"--per-vertex", a_.per_vertex},
                                       {"--png", a_.png}, {"--report", a_.report}})
      if (!path.empty() && path != "-" && !has_number_pattern(path))
        usage_error(option + " " + path + ": with several distorted meshes, give a pattern with %d (one file per row)");
    if (a_.per_vertex == "-") usage_error("--per-vertex -: with several distorted meshes, give a file pattern with %d");
  }
  if (std::count(a_.meshes.begin(), a_.meshes.end(), "-") > 1) usage_error("standard input ('-') can be read once only");
  if (a_.report == "-") usage_error("--report -: give the page a file name");
  const bool pictures = !a_.map.empty() || !a_.png.empty() || !a_.report.empty();
  if (!a_.map_range.empty()) {
    if (!pictures) usage_error("--map-range is given without --map, --png or --report");
    if (!(std::isfinite(a_.map_range[0]) && std::isfinite(a_.map_range[1]) && a_.map_range[0] < a_.map_range[1]))
      usage_error("--map-range LO HI needs finite LO < HI");
  }
  if (pictures && a_.map_metric == "tpdm" && !tpdm) {
    if (a_.map_metric_given) usage_error("--map-metric tpdm needs tpdm in --metrics");
    a_.map_metric = "hausdorff";
    warn(ctx_, "--map colours the distance to the distorted surface (tpdm is not among --metrics)");
  }
  for (const char* m : {"msdm2", "fmpd"})
    if (pictures && a_.map_metric == m && !wants(metrics_, parse_metrics(m)[0]))
      usage_error(std::string("--map-metric ") + m + " needs " + m + " in --metrics");
  if (pictures && a_.map_metric == "msdm2" && !a_.msdm2.both_directions)
    usage_error("--map-metric msdm2 (the reference's vertices matched onto the distorted mesh) needs both directions: "
                "drop --msdm2-one-direction");
  if (a_.map_metric_given && !pictures) warn(ctx_, "--map-metric is ignored without --map, --png or --report");
  if (a_.png.empty() && (a_.picture.title_given || !a_.picture.size.empty() || a_.picture.view != "iso"))
    warn(ctx_, "--view, --size and --title are ignored without --png");
  if (a_.samples_option->count() > 0 && !geometric)
    warn(ctx_, "--samples-per-face is ignored without hausdorff or rms in --metrics");
  if (a_.json && a_.csv == "-") usage_error("--json and --csv - both print to standard output: give --csv a file");
  if (a_.json && a_.per_vertex == "-") usage_error("--json and --per-vertex - both print to standard output");
  if (a_.csv == "-" && a_.per_vertex == "-") usage_error("--csv - and --per-vertex - both print to standard output");
  po_.metrics = metrics_;
  po_.compare = a_.options;
  po_.compare.details = tpdm && (!a_.per_vertex.empty() || (pictures && a_.map_metric == "hausdorff"));
  if (!a_.png.empty()) validate(render_options(a_.picture, 1536, 720));
  po_.sampling = a_.sampling;
  po_.msdm2 = a_.msdm2;
  po_.fmpd = a_.fmpd;
  po_.read = ctx_.read_options();
}

void CompareCommand::write_row_outputs(const PairResult& r, const Mesh& ref, const Mesh& dist, long long number,
                                       std::map<std::string, std::string>& written) {
  if (!r.error.empty()) return;
  std::vector<double> distances;  // per reference vertex, when TPDM's matching did not give them
  const bool pictures = !a_.map.empty() || !a_.png.empty() || !a_.report.empty();
  const bool need_distances = !r.tpdm && (!a_.per_vertex.empty() || pictures);
  if (need_distances) distances = vertex_distances(ref, dist);
  const std::vector<double>* values = pictures ? &map_values(r, a_.map_metric, distances) : nullptr;
  double top = 0;
  if (values)
    for (double x : *values) top = std::max(top, x);
  const double lo = a_.map_range.empty() ? 0.0 : a_.map_range[0];
  const double hi = a_.map_range.empty() ? (top > 0 ? top : 1.0) : a_.map_range[1];
  if (!a_.map.empty()) {
    const std::string path = many_ ? number_path(a_.map, number) : a_.map;
    write_distance_map(ref, *values, lo, hi, path, colormap_of(a_.picture));
    written["map"] = path;
  }
  if (!a_.png.empty()) {
    const std::string path = many_ ? number_path(a_.png, number) : a_.png;
    const bool grid = a_.picture.view == "all";
    RenderOptions o = render_options(a_.picture, grid ? 1536 : 1536, grid ? 900 : 720);
    o.lo = lo, o.hi = hi;
    o.value_name = value_name(a_.map_metric, true);
    if (!a_.picture.title_given) {
      char numbers[160] = "";
      if (r.tpdm) std::snprintf(numbers, sizeof numbers, ": TPDM %.4g, score %.3f", r.tpdm->tpdm, r.tpdm->score);
      else if (r.distances) std::snprintf(numbers, sizeof numbers, ": Hausdorff %.4g", r.distances->hausdorff);
      o.title = r.reference.file + " | " + r.distorted.file + numbers;
    }
    write_png(grid ? render_map(ref, *values, o) : render_side_by_side(ref, dist, *values, o), path);
    written["png"] = path;
  }
  if (!a_.per_vertex.empty()) {
    const std::string path = many_ ? number_path(a_.per_vertex, number) : a_.per_vertex;
    emit(path, per_vertex_csv(ref, r, distances));
    if (path != "-") written["per-vertex"] = path;
  }
  if (!a_.report.empty()) {
    const std::string path = many_ ? number_path(a_.report, number) : a_.report;
    written["report"] = path;
    PairReportOptions o;
    o.display_triangles = a_.display_triangles;
    o.colormap = colormap_of(a_.picture);
    if (!a_.map_range.empty()) o.lo = lo, o.hi = hi;
    if (a_.picture.title_given) o.title = a_.picture.title;
    o.value_name = value_name(a_.map_metric, false);
    write_file_atomic(path, pair_report_html(ref, dist, *values, compare_json(r, po_, thread_count(), -1, written_json(written)), o));
  }
}

int CompareCommand::run() {
  check_combinations();
  std::vector<std::string> inputs(a_.meshes.begin(), a_.meshes.end());
  check_outputs({{"--csv", a_.csv}, {"--map", a_.map}, {"--per-vertex", a_.per_vertex}, {"--png", a_.png},
                 {report_command_ ? "--output" : "--report", a_.report}}, inputs);
  return many_ ? run_many() : run_one();
}

int CompareCommand::run_one() {
  Progress progress(ctx_);
  progress.show("reading");
  MeshPair m = read_mesh_pair(a_.meshes[0], a_.meshes[1], po_.read);
  const std::string ref_name = a_.meshes[0] == "-" ? "standard input" : a_.meshes[0];
  const std::string dist_name = a_.meshes[1] == "-" ? "standard input" : a_.meshes[1];
  PairOptions po = po_;
  po.compare.progress = progress.stages();
  PairResult r = compare_pair_in_place(m.first, m.second, po);  // no copy of a pair it renumbers
  r.reference = {ref_name, m.first.vertex_count(), m.first.triangle_count()};
  r.distorted = {dist_name, m.second.vertex_count(), m.second.triangle_count()};
  std::vector<std::string> warnings = m.first_report.warnings;
  warnings.insert(warnings.end(), m.second_report.warnings.begin(), m.second_report.warnings.end());
  for (const std::string& w : r.warnings)
    if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
  r.warnings = warnings;
  progress.clear();
  warn_all(ctx_, r.warnings);
  std::map<std::string, std::string> written;
  write_row_outputs(r, m.first, m.second, 1, written);
  if (!a_.csv.empty()) {
    const PairRow row{ref_name, dist_name, {}, 0};
    emit(a_.csv, pair_csv_header({}, metrics_) + pair_csv_row(row, r, metrics_));
    if (a_.csv != "-") written["csv"] = a_.csv;
  }
  if (a_.json) {
    emit("-", compare_json(r, po_, thread_count(), 2, written_json(written)) + "\n");
  } else if (a_.csv != "-" && a_.per_vertex != "-") {
    print_summary(r, a_, written);
  }
  return kOk;
}

int CompareCommand::run_many() {
  // The rows: one reference and many distorted meshes, or the frames.
  std::vector<PairRow> rows;
  std::vector<long long> numbers;
  if (!a_.frames.empty()) {
    const Frames f = parse_frames(a_.frames);
    for (long long k = f.first; k <= f.last; k += f.step) {
      rows.push_back({number_path(a_.meshes[0], k), number_path(a_.meshes[1], k), {}, 0});
      numbers.push_back(k);
    }
  } else {
    for (std::size_t k = 1; k < a_.meshes.size(); ++k) {
      rows.push_back({a_.meshes[0], a_.meshes[k], {}, 0});
      numbers.push_back(static_cast<long long>(k));
    }
  }
  Progress progress(ctx_);
  PairRun run;
  run.progress = [&](std::size_t i, std::size_t n, const PairRow& row) { progress.item(i, n, row.distorted); };
  std::vector<std::map<std::string, std::string>> written(rows.size());
  run.done = [&](std::size_t i, const PairResult& r, const Mesh* ref, const Mesh* dist) {
    if (ref && dist) write_row_outputs(r, *ref, *dist, numbers[i], written[i]);
  };
  const std::vector<PairResult> results = run_pairs(rows, po_, run);
  progress.clear();
  int code = kOk;
  for (std::size_t i = 0; i < results.size(); ++i) {
    // Which pair, unless the warning names a file of it already (of reading).
    for (const std::string& w : results[i].warnings)
      warn(ctx_, w.rfind(rows[i].reference + ": ", 0) == 0 || w.rfind(rows[i].distorted + ": ", 0) == 0
                     ? w
                     : rows[i].distorted + ": " + w);
    if (!results[i].error.empty()) {
      std::fprintf(stderr, "tpdm: error: %s\n", results[i].error.c_str());
      if (code == kOk) code = static_cast<int>(results[i].error_code);
    }
  }
  // Mean and maximum over the rows that were computed, per value.
  json summary = json::object();
  {
    std::map<std::string, std::vector<double>> by_column;
    std::vector<std::string> order;
    std::size_t failed = 0;
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!results[i].error.empty()) {
        ++failed;
        continue;
      }
      const json v = json::parse(pair_json_line(rows[i], {}, results[i], metrics_));
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!it->is_number_float() || it.key() == "seconds") continue;
        if (!by_column.count(it.key())) order.push_back(it.key());
        by_column[it.key()].push_back(it->get<double>());
      }
    }
    summary["rows"] = results.size();
    summary["failed"] = failed;
    for (const std::string& k : order) {
      const std::vector<double>& x = by_column[k];
      double sum = 0, top = -std::numeric_limits<double>::infinity();
      for (double v : x) sum += v, top = std::max(top, v);
      summary[k] = {{"mean", sum / static_cast<double>(x.size())}, {"max", top}};
    }
  }
  if (!a_.csv.empty()) {
    std::string out = pair_csv_header({}, metrics_);
    for (std::size_t i = 0; i < rows.size(); ++i) out += pair_csv_row(rows[i], results[i], metrics_);
    emit(a_.csv, out);
  }
  if (a_.json) {
    std::vector<std::string> objects;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      json extra = json::parse(written_json(written[i]));
      if (!a_.frames.empty()) extra["frame"] = numbers[i];
      if (!results[i].error.empty()) extra["error"] = results[i].error;
      objects.push_back(compare_json(results[i], po_, thread_count(), -1, extra.dump(-1, ' ', false, json::error_handler_t::replace)));
    }
    if (a_.frames.empty()) {
      emit("-", json_array(objects) + "\n");
    } else {
      json j = {{"version", std::string(version())}, {"frames", json::parse(json_array(objects, -1))}, {"summary", summary}};
      emit("-", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    }
    return code;
  }
  if (a_.csv == "-") return code;
  // The table.
  const bool tpdm = wants(metrics_, MetricKind::tpdm);
  const bool hd = wants(metrics_, MetricKind::hausdorff), rms = wants(metrics_, MetricKind::rms);
  const bool msdm2 = wants(metrics_, MetricKind::msdm2), fmpd = wants(metrics_, MetricKind::fmpd);
  std::printf("%6s  %-40s", a_.frames.empty() ? "row" : "frame", "distorted");
  if (tpdm) std::printf(" %10s %8s %10s", "tpdm", "score", "ltpdm_p95");
  if (msdm2) std::printf(" %10s", "msdm2");
  if (fmpd) std::printf(" %10s", "fmpd");
  if (hd) std::printf(" %12s", "hausdorff/d");
  if (rms) std::printf(" %12s", "mrms/d");
  std::printf("\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PairResult& r = results[i];
    std::string name = rows[i].distorted;
    if (name.size() > 40) name = "..." + name.substr(name.size() - 37);
    std::printf("%6lld  %-40s", numbers[i], name.c_str());
    if (!r.error.empty()) {
      std::printf(" error (see above)\n");
      continue;
    }
    if (tpdm) std::printf(" %10.5g %8.4f %10.5g", r.tpdm->tpdm, r.tpdm->score, r.tpdm->ltpdm_p95);
    if (msdm2) std::printf(" %10.5g", r.msdm2->msdm2);
    if (fmpd) std::printf(" %10.5g", r.fmpd->fmpd);
    if (hd) std::printf(" %12.5g", r.distances->hausdorff / r.distances->diagonal);
    if (rms) std::printf(" %12.5g", r.distances->mrms / r.distances->diagonal);
    std::printf("\n");
  }
  if (!a_.frames.empty()) {
    std::printf("%6s  %-40s", "", "mean over frames");
    if (tpdm && summary.contains("tpdm"))
      std::printf(" %10.5g %8.4f %10.5g", summary["tpdm"]["mean"].get<double>(), summary["score"]["mean"].get<double>(),
                  summary["ltpdm_p95"]["mean"].get<double>());
    std::printf("\n%6s  %-40s", "", "max over frames");
    if (tpdm && summary.contains("tpdm"))
      std::printf(" %10.5g %8.4f %10.5g", summary["tpdm"]["max"].get<double>(), summary["score"]["max"].get<double>(),
                  summary["ltpdm_p95"]["max"].get<double>());
    std::printf("\n");
  }
  return code;
}

}  // namespace

Runner add_compare(CLI::App& app, Context& ctx) {
  auto command = std::make_shared<CompareCommand>(app, ctx, false);
  return [command] { return command->run(); };
}

Runner add_report(CLI::App& app, Context& ctx) {
  auto command = std::make_shared<CompareCommand>(app, ctx, true);
  return [command] { return command->run(); };
}

}  // namespace tpdm::app
