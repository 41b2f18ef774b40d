// tpdm quantization MESH: TPDM against coordinate quantization, and the
// optimum level of Section 4.2.
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "tpdm/records.hpp"
#include "tpdm/applications.hpp"

namespace tpdm::app {

namespace {

struct QuantizationArgs {
  std::string mesh;
  QuantizationOptions options;
  std::string local_scale = "fitted", quantize_grid = "axis";
  std::string csv;  // path, or "-" for stdout
  bool json = false;
};

int run_quantization(QuantizationArgs& a, const Context& ctx) {
  if (a.options.min_bits > a.options.max_bits) usage_error("--min-bits must not exceed --max-bits");
  if (a.json && a.csv == "-") usage_error("--json and --csv - both print to standard output: give --csv a file");
  a.options.local_scale = a.local_scale == "raw" ? LocalScale::raw : LocalScale::fitted;
  a.options.grid = a.quantize_grid == "cube" ? QuantizeGrid::cube : QuantizeGrid::per_axis;
  validate(a.options.metric);
  check_outputs({{"--csv", a.csv}}, {a.mesh});
  ReadReport report;
  const Mesh mesh = read_mesh(a.mesh, &report, ctx.read_options());
  warn_all(ctx, report.warnings);
  Progress progress(ctx);
  a.options.progress = [&](int bits, int i, int n) { progress.item(static_cast<std::size_t>(i), static_cast<std::size_t>(n), std::to_string(bits) + " bits per coordinate"); };
  const QuantizationStudy st = quantization_study(mesh, a.options);
  progress.clear();
  auto choice = [](const std::optional<int>& c) { return c ? nlohmann::ordered_json(*c) : nlohmann::ordered_json(nullptr); };
  if (!a.csv.empty()) {
    std::string out = "bits,tpdm,score,ltpdm_p95,local_score,rms_displacement\n";
    for (const QuantizationRow& r : st.rows) {
      out += std::to_string(r.bits);
      for (double x : {r.tpdm, r.score, r.ltpdm_p95, r.local_score, r.rms_displacement}) {
        out += ',';
        put_number(out, x);
      }
      out += '\n';
    }
    emit(a.csv, out);
  }
  if (a.json) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const QuantizationRow& r : st.rows)
      rows.push_back({{"bits", r.bits}, {"tpdm", r.tpdm}, {"score", r.score}, {"ltpdm_p95", r.ltpdm_p95},
                      {"local_score", r.local_score}, {"rms_displacement", r.rms_displacement}});
    nlohmann::ordered_json j = {{"version", std::string(version())},
                                {"mesh", a.mesh},
                                {"rows", rows},
                                {"tau", a.options.tau},
                                {"local_tau", a.options.local_tau},
                                {"local_scale", a.options.local_scale == LocalScale::fitted ? "fitted" : "raw"},
                                {"global_choice", choice(st.global_choice)},
                                {"local_choice", choice(st.local_choice)}};
    emit("-", j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
    return kOk;
  }
  if (a.csv == "-") return kOk;
  std::printf("%4s %10s %8s %10s %10s %12s\n", "Q", "tpdm", "score", "ltpdm_p95", "local", "rms");
  for (const QuantizationRow& r : st.rows)
    std::printf("%4d %10.5f %8.4f %10.5f %10.4f %12.4g\n", r.bits, r.tpdm, r.score, r.ltpdm_p95,
                a.options.local_scale == LocalScale::fitted ? r.local_score : r.ltpdm_p95, r.rms_displacement);
  auto say = [](const std::optional<int>& c) { return c ? std::to_string(*c) + " bits per coordinate" : std::string("none in range"); };
  std::printf("\nglobal threshold (score <= %g): %s\n", a.options.tau, say(st.global_choice).c_str());
  std::printf("local threshold (%s 95th percentile of LTPDM <= %g): %s\n",
              a.options.local_scale == LocalScale::fitted ? "fitted" : "raw", a.options.local_tau,
              say(st.local_choice).c_str());
  return kOk;
}

}  // namespace

Runner add_quantization(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<QuantizationArgs>();
  CLI::App* q = app.add_subcommand("quantization", "TPDM against coordinate quantization; the optimum level (Sec. 4.2)");
  q->add_option("MESH", a->mesh, "mesh ('-' for standard input)")->required();
  q->add_option("--min-bits", a->options.min_bits, "smallest bits per coordinate, 1 to 40")->check(int_range(1, 40))->capture_default_str();
  q->add_option("--max-bits", a->options.max_bits, "largest bits per coordinate, 1 to 40")->check(int_range(1, 40))->capture_default_str();
  q->add_option("--tau", a->options.tau, "threshold on the global score, [0, 1]")->check(finite_range(0, 1))->capture_default_str();
  q->add_option("--local-tau", a->options.local_tau, "threshold on the 95th percentile of LTPDM, [0, 1e6]")
      ->check(finite_range(0, 1e6))->capture_default_str();
  q->add_option("--local-scale", a->local_scale, "fitted: Phi(a + b p95), as the global score; raw: p95 itself")
      ->check(CLI::IsMember({"fitted", "raw"}))->capture_default_str();
  q->add_option("--quantize-grid", a->quantize_grid, "axis or cube")->check(CLI::IsMember({"axis", "cube"}))->capture_default_str();
  q->add_option("--csv", a->csv, "write the table as CSV (- for standard output)");
  q->add_flag("--json", a->json, "print JSON");
  add_metric_options(q, a->options.metric);
  return [a, &ctx] { return run_quantization(*a, ctx); };
}

}  // namespace tpdm::app
