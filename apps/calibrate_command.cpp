// tpdm calibrate REF: the strength of a distortion whose score is a target
// (Fig. 8: two algorithms compared at the same perceptual distortion).
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "tpdm/records.hpp"
#include "tpdm/applications.hpp"

namespace tpdm::app {

namespace {

struct CalibrateArgs {
  std::string reference, out;
  CalibrationOptions options;
  std::string distortion = "noise", region = "all", noise_direction = "normal", quantize_grid = "axis";
  std::uint64_t seed = 1;
  bool json = false;
};

int run_calibrate(CalibrateArgs& a, const Context& ctx) {
  CalibrationOptions& o = a.options;
  o.distortion = a.distortion == "taubin" ? CalibratedDistortion::taubin
                 : a.distortion == "quantize" ? CalibratedDistortion::quantize
                 : a.distortion == "simplify" ? CalibratedDistortion::simplify
                                              : CalibratedDistortion::noise;
  const Region region = a.region == "smooth" ? Region::smooth : a.region == "rough" ? Region::rough : Region::all;
  o.base.noise.region = o.base.taubin.region = region;
  o.base.noise.seed = a.seed;
  o.base.noise.direction = a.noise_direction == "random" ? NoiseDirection::random
                           : a.noise_direction == "xyz"  ? NoiseDirection::xyz
                                                         : NoiseDirection::normal;
  o.base.grid = a.quantize_grid == "cube" ? QuantizeGrid::cube : QuantizeGrid::per_axis;
  if (!a.out.empty() && !format_from_extension(a.out)) usage_error("--out " + a.out + ": unknown output format (.off, .obj, .ply or .stl)");
  check_outputs({{"--out", a.out}}, {a.reference});
  ReadReport report;
  const Mesh ref = read_mesh(a.reference, &report, ctx.read_options());
  warn_all(ctx, report.warnings);
  Progress progress(ctx);
  o.progress = [&](int k, double strength, double score) {
    char text[96];
    std::snprintf(text, sizeof text, "[%d] strength %.5g: score %.4f (target %.4f)", k, strength, score, o.target_score);
    progress.show(text);
  };
  const CalibrationResult r = calibrate(ref, o);
  progress.clear();
  if (!a.out.empty()) write_mesh(r.mesh, a.out);
  if (a.json) {
    nlohmann::ordered_json j = {{"version", std::string(version())}, {"reference", a.reference},
                                {"distortion", a.distortion},        {"target_score", o.target_score},
                                {"strength", r.strength},            {"score", r.score},
                                {"tpdm", r.tpdm},                    {"reached", r.reached},
                                {"evaluations", r.evaluations}};
    if (!a.out.empty()) j["out"] = a.out;
    emit("-", j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
  } else {
    std::printf("strength %.6g: score %.4f (target %.4f, tolerance %g), TPDM %.5f, %d evaluations%s\n", r.strength,
                r.score, o.target_score, o.tolerance, r.tpdm, r.evaluations,
                r.reached ? "" : " -- target not reached within the tolerance");
    if (!a.out.empty()) std::printf("wrote %s\n", a.out.c_str());
  }
  return r.reached ? kOk : kNotReached;
}

}  // namespace

Runner add_calibrate(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cal = app.add_subcommand("calibrate", "find the distortion strength that gives a target score (Fig. 8)");
  cal->add_option("REF", a->reference, "reference mesh ('-' for standard input)")->required();
  cal->add_option("--distortion", a->distortion, "noise, taubin, quantize or simplify")
      ->check(CLI::IsMember({"noise", "taubin", "quantize", "simplify"}))->required();
  cal->add_option("--target-score", a->options.target_score, "score to reach, in (0, 1)")->check(finite_range(0, 1, true, true))->required();
  cal->add_option("--tolerance", a->options.tolerance, "accepted |score - target|, (0, 0.5)")->check(finite_range(0, 0.5, true, true))->capture_default_str();
  cal->add_option("--out", a->out, "write the calibrated mesh");
  cal->add_option("--region", a->region, "all, smooth or rough (noise, taubin)")->check(CLI::IsMember({"all", "smooth", "rough"}))->capture_default_str();
  cal->add_option("--noise-direction", a->noise_direction, "normal, random or xyz")->check(CLI::IsMember({"normal", "random", "xyz"}))->capture_default_str();
  cal->add_option("--quantize-grid", a->quantize_grid, "axis or cube")->check(CLI::IsMember({"axis", "cube"}))->capture_default_str();
  cal->add_option("--seed", a->seed, "random seed of the noise")->capture_default_str();
  cal->add_flag("--json", a->json, "print JSON");
  add_metric_options(cal, a->options.metric);
  return [a, &ctx] { return run_calibrate(*a, ctx); };
}

}  // namespace tpdm::app
