#include "commands.hpp"

#include <unistd.h>

#include <chrono>
#include <functional>
#include <algorithm>
#include <charconv>
#include <optional>
#include <utility>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tpdm/tpdm.hpp"

#ifndef TPDM_DATA_DIR
#define TPDM_DATA_DIR "data"
#endif

namespace tpdm::app {

namespace {

struct Loaded {
  Mesh mesh;
  ReadReport report;
};

Loaded load(const std::string& path, const Common& common) {
  Loaded l;
  l.mesh = read_mesh(path, &l.report);
  print_warnings(l.report.warnings, common);
  return l;
}

// Both files at once (read_mesh_pair); warnings in the files' order.
std::pair<Loaded, Loaded> load_two(const std::string& first, const std::string& second, const Common& common) {
  MeshPair m = read_mesh_pair(first, second);
  print_warnings(m.first_report.warnings, common);
  print_warnings(m.second_report.warnings, common);
  return {Loaded{std::move(m.first), std::move(m.first_report)}, Loaded{std::move(m.second), std::move(m.second_report)}};
}

nlohmann::json mesh_json(const std::string& path, const Mesh& m) {
  return {{"file", path}, {"vertices", m.vertex_count()}, {"faces", m.triangle_count()}};
}

nlohmann::json options_json(const CompareOptions& o) {
  return {{"radius_ratio", o.radius_ratio},
          {"box", o.box == BoxKind::principal ? "principal" : "axis_aligned"},
          {"compensate_borders", o.compensate_borders},
          {"epsilon_ratio", o.epsilon_ratio},
          {"anisotropy_threshold", o.anisotropy_threshold},
          {"weight_min", o.weight_min},
          {"weight_max", o.weight_max},
          {"roughness_percentiles", {o.low_percentile, o.high_percentile}},
          {"minkowski_p", o.minkowski_p},
          {"score_a", o.score_a},
          {"score_b", o.score_b},
          {"fix_components", o.fix_components},
          {"local_percentile", o.local_percentile}};
}

nlohmann::json stages_json(const StageSeconds& s) {
  return {{"adjacency", s.adjacency},     {"curvature_reference", s.curvature_reference},
          {"curvature_distorted", s.curvature_distorted}, {"roughness", s.roughness},
          {"matching", s.matching},       {"distance", s.distance},
          {"components", s.components},   {"pooling", s.pooling}};
}

// Writes text to `path`, or to standard output for "-"; tpdm::Error (output) on failure.
void write_text(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if ((f && std::fclose(f) != 0) || !ok) throw Error(ErrorCode::output, path + ": cannot write");
}

void put(std::string& out, double v) {
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// A progress line on stderr, only on a terminal, only once the work has
// taken more than a second; nothing goes to stdout.
class ProgressLine {
 public:
  explicit ProgressLine(const Common& common)
      : enabled_(!common.quiet && isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}
  ~ProgressLine() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }
  std::function<void(const char*, int, int)> callback() {
    if (!enabled_) return {};
    return [this](const char* stage, int index, int count) {
      if (std::chrono::steady_clock::now() - start_ < std::chrono::seconds(1)) return;
      std::fprintf(stderr, "\r\033[Ktpdm: [%d/%d] %s", index + 1, count, stage);
      std::fflush(stderr);
      shown_ = true;
    };
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

void print_warnings(const std::vector<std::string>& warnings, const Common& common) {
  if (common.quiet) return;
  for (const std::string& w : warnings) std::fprintf(stderr, "tpdm: warning: %s\n", w.c_str());
}

nlohmann::json distance_json(const SurfaceDistance& d) {
  auto one = [&](const OneSidedDistance& o) {
    return nlohmann::json{{"hausdorff", o.hausdorff}, {"rms", o.rms}, {"mean", o.mean}, {"samples", o.samples}};
  };
  return {{"reference_to_distorted", one(d.ab)},
          {"distorted_to_reference", one(d.ba)},
          {"hausdorff", d.hausdorff},
          {"hausdorff_relative", d.hausdorff / d.diagonal},
          {"rms", d.rms},
          {"rms_relative", d.rms / d.diagonal},
          {"mrms", d.mrms},
          {"mrms_relative", d.mrms / d.diagonal},
          {"diagonal", d.diagonal}};
}

void print_distances(const SurfaceDistance& d) {
  std::printf("Hausdorff %.6g (%.4g of the diagonal), one-sided %.6g / %.6g\n", d.hausdorff, d.hausdorff / d.diagonal,
              d.ab.hausdorff, d.ba.hausdorff);
  std::printf("RMS       %.6g (%.4g of the diagonal), MRMS %.6g, one-sided %.6g / %.6g\n", d.rms, d.rms / d.diagonal,
              d.mrms, d.ab.rms, d.ba.rms);
}

int run_compare(const CompareArgs& a, const Common& common) {
  const std::vector<MetricKind> metrics = parse_metrics(a.metrics);
  auto wants = [&](MetricKind m) { return std::find(metrics.begin(), metrics.end(), m) != metrics.end(); };
  const auto [ref, dist] = load_two(a.reference, a.distorted, common);
  std::optional<SurfaceDistance> geometric;
  if (wants(MetricKind::hausdorff) || wants(MetricKind::rms)) geometric = surface_distance(ref.mesh, dist.mesh, a.sampling);
  if (!wants(MetricKind::tpdm)) {
    if (a.json) {
      nlohmann::json j = {{"reference", mesh_json(a.reference, ref.mesh)}, {"distorted", mesh_json(a.distorted, dist.mesh)}};
      j["distances"] = distance_json(*geometric);
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      print_distances(*geometric);
    }
    return 0;
  }
  CompareResult r;
  {
    ProgressLine progress(common);
    CompareOptions o = a.options;
    o.progress = progress.callback();
    r = compare(ref.mesh, dist.mesh, o);
  }
  print_warnings(r.warnings, common);
  if (!a.map.empty()) {
    const double lo = a.map_range.empty() ? 0.0 : a.map_range[0];
    const double hi = a.map_range.empty() ? r.ltpdm_max : a.map_range[1];
    write_distance_map(ref.mesh, r.ltpdm, lo, hi, a.map);
  }
  if (a.json) {
    nlohmann::json j = {{"tpdm", r.tpdm},
                        {"score", r.score},
                        {"ltpdm_p95", r.ltpdm_p95},
                        {"ltpdm_max", r.ltpdm_max},
                        {"reference", mesh_json(a.reference, ref.mesh)},
                        {"distorted", mesh_json(a.distorted, dist.mesh)},
                        {"radius", r.radius},
                        {"epsilon", r.epsilon},
                        {"mean_ball_vertices", r.mean_ball_vertices},
                        {"misprojected_vertices", r.misprojected},
                        {"seconds", r.total_seconds},
                        {"stages", stages_json(r.seconds)},
                        {"threads", thread_count()},
                        {"options", options_json(a.options)},
                        {"warnings", r.warnings}};
    if (!a.map.empty()) j["map"] = a.map;
    if (geometric) j["distances"] = distance_json(*geometric);
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("TPDM    %.6g   (eq. 6: 0 = no visible difference)\n", r.tpdm);
  std::printf("score   %.6g   (eq. 7: psychometric scale, Phi(%g + %g * TPDM))\n", r.score, a.options.score_a,
              a.options.score_b);
  std::printf("LTPDM   p%g %.6g, max %.6g\n", a.options.local_percentile, r.ltpdm_p95, r.ltpdm_max);
  std::printf("reference  %s: %zu vertices, %zu triangles\n", a.reference.c_str(), ref.mesh.vertex_count(),
              ref.mesh.triangle_count());
  std::printf("distorted  %s: %zu vertices, %zu triangles\n", a.distorted.c_str(), dist.mesh.vertex_count(),
              dist.mesh.triangle_count());
  std::printf("radius  %.6g (%g x reference diagonal), %.1f vertices per ball\n", r.radius, a.options.radius_ratio,
              r.mean_ball_vertices);
  if (r.misprojected) std::printf("repaired %zu vertices that project onto another component\n", r.misprojected);
  if (!a.map.empty()) std::printf("map     %s\n", a.map.c_str());
  if (geometric) {
    print_distances(*geometric);
  }
  std::printf("time    %.3f s\n", r.total_seconds);
  return 0;
}

int run_curvature(const CurvatureArgs& a, const Common& common) {
  validate(a.options);
  const Loaded in = load(a.mesh, common);
  const CurvatureField f = curvature_tensors(in.mesh, a.options.radius_ratio * box_diagonal(in.mesh, a.options.box),
                                             CurvatureOptions{a.options.compensate_borders});
  std::string out = "vertex,kmin,kmax,dmin_x,dmin_y,dmin_z,dmax_x,dmax_y,dmax_z\n";
  out.reserve(out.size() + f.size() * 120);
  for (std::size_t v = 0; v < f.size(); ++v) {
    out += std::to_string(v);
    for (double x : {f.kmin[v], f.kmax[v], f.dmin[v][0], f.dmin[v][1], f.dmin[v][2], f.dmax[v][0], f.dmax[v][1],
                     f.dmax[v][2]}) {
      out += ',';
        put(out, x);
    }
    out += '\n';
  }
  write_text(a.csv.empty() ? "-" : a.csv, out);
  if (!a.csv.empty() && a.csv != "-" && !common.quiet)
    std::fprintf(stderr, "tpdm: wrote %zu rows to %s\n", f.size(), a.csv.c_str());
  return 0;
}

int run_demo(const DemoArgs& a, const Common& common) {
  std::string path = a.mesh;
  if (path.empty()) {
    path = std::string(TPDM_DATA_DIR) + "/bimba.off";
    if (!std::filesystem::exists(path)) path = "data/bimba.off";
  }
  const Loaded ref = load(path, common);
  NoiseOptions noise;
  noise.amplitude = a.amplitude;
  noise.seed = 2014;
  noise.region = Region::smooth;
  const Mesh smooth = add_noise(ref.mesh, noise);
  noise.region = Region::rough;
  const Mesh rough = add_noise(ref.mesh, noise);
  const CompareResult rs = compare(ref.mesh, smooth);
  const CompareResult rr = compare(ref.mesh, rough);
  auto rms = [&](const Mesh& m) { return rms_displacement(ref.mesh, m); };
  if (!a.out_dir.empty()) {
    std::filesystem::create_directories(a.out_dir);
    write_mesh(smooth, a.out_dir + "/noise_smooth.ply");
    write_mesh(rough, a.out_dir + "/noise_rough.ply");
    const double hi = std::max(rs.ltpdm_max, rr.ltpdm_max);
    write_distance_map(ref.mesh, rs.ltpdm, 0, hi, a.out_dir + "/map_smooth.ply");
    write_distance_map(ref.mesh, rr.ltpdm, 0, hi, a.out_dir + "/map_rough.ply");
  }
  if (a.json) {
    nlohmann::json j = {{"model", path},
                        {"amplitude", a.amplitude},
                        {"smooth", {{"tpdm", rs.tpdm}, {"score", rs.score}, {"rms_displacement", rms(smooth)}}},
                        {"rough", {{"tpdm", rr.tpdm}, {"score", rr.score}, {"rms_displacement", rms(rough)}}}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("Visual masking, as in Fig. 1 of the paper: the same noise (amplitude %g of the\n"
              "bounding-box diagonal, along the normals) on half of the vertices of %s.\n\n",
              a.amplitude, path.c_str());
  std::printf("  noise in smooth regions:  TPDM %.4f  score %.3f  RMS displacement %.3g\n", rs.tpdm, rs.score,
              rms(smooth));
  std::printf("  noise in rough regions:   TPDM %.4f  score %.3f  RMS displacement %.3g\n\n", rr.tpdm, rr.score,
              rms(rough));
  std::printf("The geometric error is about the same; TPDM is %.1fx larger for the smooth-region\n"
              "noise, which is the more visible one (rough regions mask it).\n",
              rr.tpdm > 0 ? rs.tpdm / rr.tpdm : 0.0);
  if (!a.out_dir.empty())
    std::printf("\nWrote noise_smooth.ply, noise_rough.ply and their distance maps map_*.ply to %s\n",
                a.out_dir.c_str());
  return 0;
}

}  // namespace tpdm::app

namespace tpdm::app {

// Fails on an output path of unknown format before any work is done.
void check_output_path(const std::string& path) {
  try {
    format_from_path(path);
  } catch (const Error& e) {
    throw Error(ErrorCode::usage, e.what());
  }
}

int run_degrade(const DegradeArgs& a, const Common& common) {
  if (a.steps.empty()) throw Error(ErrorCode::usage, "degrade: give at least one of --noise, --taubin, --quantize, --simplify");
  check_output_path(a.output);
  Loaded in = load(a.input, common);
  Mesh m = std::move(in.mesh);
  for (const DistortionStep& s : a.steps) m = apply(m, s);
  write_mesh(m, a.output, WriteOptions{!a.ascii});
  if (!common.quiet)
    std::fprintf(stderr, "tpdm: wrote %s (%zu vertices, %zu triangles)\n", a.output.c_str(), m.vertex_count(),
                 m.triangle_count());
  return 0;
}

int run_quantization(const QuantizationArgs& a, const Common& common) {
  validate(a.options.metric);
  const Loaded in = load(a.mesh, common);
  const QuantizationStudy st = quantization_study(in.mesh, a.options);
  auto choice = [](const std::optional<int>& c) { return c ? nlohmann::json(*c) : nlohmann::json(nullptr); };
  if (!a.csv.empty()) {
    std::string out = "bits,tpdm,score,ltpdm_p95,local_score,rms_displacement\n";
    for (const QuantizationRow& r : st.rows) {
      out += std::to_string(r.bits);
      for (double x : {r.tpdm, r.score, r.ltpdm_p95, r.local_score, r.rms_displacement}) {
        out += ',';
        put(out, x);
      }
      out += '\n';
    }
    write_text(a.csv, out);
  }
  if (a.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const QuantizationRow& r : st.rows)
      rows.push_back({{"bits", r.bits}, {"tpdm", r.tpdm}, {"score", r.score}, {"ltpdm_p95", r.ltpdm_p95},
                      {"local_score", r.local_score}, {"rms_displacement", r.rms_displacement}});
    nlohmann::json j = {{"mesh", a.mesh},
                        {"rows", rows},
                        {"tau", a.options.tau},
                        {"local_tau", a.options.local_tau},
                        {"local_scale", a.options.local_scale == LocalScale::fitted ? "fitted" : "raw"},
                        {"global_choice", choice(st.global_choice)},
                        {"local_choice", choice(st.local_choice)}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  if (a.csv == "-") return 0;
  std::printf("%4s %10s %8s %10s %10s %12s\n", "Q", "tpdm", "score", "ltpdm_p95", "local", "rms");
  for (const QuantizationRow& r : st.rows)
    std::printf("%4d %10.5f %8.4f %10.5f %10.4f %12.4g\n", r.bits, r.tpdm, r.score, r.ltpdm_p95,
                a.options.local_scale == LocalScale::fitted ? r.local_score : r.ltpdm_p95, r.rms_displacement);
  auto say = [](const std::optional<int>& c) { return c ? std::to_string(*c) + " bits per coordinate" : std::string("none in range"); };
  std::printf("\nglobal threshold (score <= %g): %s\n", a.options.tau, say(st.global_choice).c_str());
  std::printf("local threshold (%s 95th percentile of LTPDM <= %g): %s\n",
              a.options.local_scale == LocalScale::fitted ? "fitted" : "raw", a.options.local_tau,
              say(st.local_choice).c_str());
  return 0;
}

int run_calibrate(const CalibrateArgs& a, const Common& common) {
  validate(a.options.metric);
  if (!a.out.empty()) check_output_path(a.out);
  const Loaded in = load(a.reference, common);
  const CalibrationResult r = calibrate(in.mesh, a.options);
  if (!a.out.empty()) write_mesh(r.mesh, a.out);
  if (a.json) {
    nlohmann::json j = {{"reference", a.reference}, {"target_score", a.options.target_score},
                        {"strength", r.strength},   {"score", r.score},
                        {"tpdm", r.tpdm},           {"reached", r.reached},
                        {"evaluations", r.evaluations}};
    if (!a.out.empty()) j["out"] = a.out;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("strength %.6g: score %.4f (target %.4f, tolerance %g), TPDM %.5f, %d evaluations%s\n", r.strength,
                r.score, a.options.target_score, a.options.tolerance, r.tpdm, r.evaluations,
                r.reached ? "" : " -- target not reached within the tolerance");
    if (!a.out.empty()) std::printf("wrote %s\n", a.out.c_str());
  }
  return r.reached ? 0 : 5;
}

}  // namespace tpdm::app

namespace tpdm::app {

int run_eval(const EvalArgs& a, const Common& common) {
  validate(a.options);
  EvaluationOptions eo;
  eo.metrics = parse_metrics(a.metrics);
  eo.metric = a.options;
  eo.sampling = a.sampling;
  const std::vector<ManifestRow> rows = read_manifest(a.manifest);
  const std::vector<EvaluatedRow> done = evaluate_manifest(rows, eo, [&](std::size_t i, std::size_t n, const ManifestRow& r) {
    if (!common.quiet) std::fprintf(stderr, "tpdm eval: [%zu/%zu] %s %s\n", i + 1, n, r.model.c_str(), r.distorted.c_str());
  });
  for (const EvaluatedRow& r : done)
    if (!r.error.empty() && !common.quiet)
      std::fprintf(stderr, "tpdm: warning: %s:%zu: row skipped: %s\n", a.manifest.c_str(), r.row.line, r.error.c_str());
  const CorrelationTable t = correlation_table(done, eo.metrics, a.fit, a.overall, a.options);
  if (!a.csv.empty()) {
    std::string out = "model,reference,distorted,mos";
    for (MetricKind m : eo.metrics) out += std::string(",") + metric_name(m);
    out += ",status\n";
    for (const EvaluatedRow& r : done) {
      out += r.row.model + "," + r.row.reference + "," + r.row.distorted + ",";
      put(out, r.row.mos);
      for (MetricKind m : eo.metrics) {
        out += ',';
        if (r.error.empty()) put(out, r.value.at(m));
      }
      out += r.error.empty() ? ",ok\n" : ",skipped\n";
    }
    write_text(a.csv, out);
  }
  if (a.json) {
    nlohmann::json jrows = nlohmann::json::array();
    for (const EvaluatedRow& r : done) {
      nlohmann::json jr = {{"model", r.row.model}, {"reference", r.row.reference}, {"distorted", r.row.distorted},
                           {"mos", r.row.mos}, {"line", r.row.line}};
      if (!r.error.empty()) jr["error"] = r.error;
      for (const auto& [m, v] : r.value) jr[metric_name(m)] = v;
      jrows.push_back(jr);
    }
    auto cell = [](const Correlation& c) { return nlohmann::json{{"plcc", c.plcc}, {"srocc", c.srocc}, {"n", c.n}}; };
    nlohmann::json table = nlohmann::json::object();
    for (std::size_t k = 0; k < t.models.size(); ++k)
      for (std::size_t mi = 0; mi < t.metrics.size(); ++mi) table[t.models[k]][metric_name(t.metrics[mi])] = cell(t.cells[k][mi]);
    for (std::size_t mi = 0; mi < t.metrics.size(); ++mi) table["all models"][metric_name(t.metrics[mi])] = cell(t.overall[mi]);
    nlohmann::json fits = nlohmann::json::object();
    for (std::size_t mi = 0; mi < t.metrics.size(); ++mi)
      if (t.fits[mi]) fits[metric_name(t.metrics[mi])] = {{"a", t.fits[mi]->a}, {"b", t.fits[mi]->b}, {"residual", t.fits[mi]->residual}};
    nlohmann::json j = {{"manifest", a.manifest}, {"rows", jrows}, {"table", table}, {"fits", fits},
                        {"skipped", t.skipped}, {"evaluated", done.size() - t.skipped}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  if (a.csv == "-") return 0;
  std::printf("%-16s %5s", "model", "n");
  for (MetricKind m : t.metrics) std::printf(" | %9s r_p    r_s", metric_name(m));
  std::printf("\n");
  auto line = [&](const std::string& name, const std::vector<Correlation>& cells) {
    std::printf("%-16s %5zu", name.c_str(), cells.empty() ? std::size_t{0} : cells[0].n);
    for (const Correlation& c : cells) std::printf(" | %9s %5.1f  %5.1f", "", 100 * c.plcc, 100 * c.srocc);
    std::printf("\n");
  };
  for (std::size_t k = 0; k < t.models.size(); ++k) line(t.models[k], t.cells[k]);
  line(a.overall == Overall::pooled ? "all models" : "all (per model)", t.overall);
  for (std::size_t mi = 0; mi < t.metrics.size(); ++mi)
    if (t.fits[mi])
      std::printf("fit %s: a = %.4g, b = %.4g, residual %.4g\n", metric_name(t.metrics[mi]), t.fits[mi]->a, t.fits[mi]->b,
                  t.fits[mi]->residual);
  std::printf("%zu rows evaluated, %zu skipped\n", done.size() - t.skipped, t.skipped);
  return 0;
}

}  // namespace tpdm::app
