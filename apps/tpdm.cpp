// tpdm: the Tensor-based Perceptual Distance Measure of Torkhani, Wang and
// Chassery (2014) on the command line. Exit codes: 0 success, 1 internal
// error, 2 usage, 3 bad input file, 4 output not writable.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>

#include "commands.hpp"
#include "tpdm/error.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/huge_pages.hpp"
#include "tpdm/parallel.hpp"

using namespace tpdm;

namespace {

void add_common_options(CLI::App* cmd, app::Common& common) {
  cmd->add_option("--threads", common.threads, "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", common.quiet, "no warnings or progress on stderr");
}

void add_curvature_options(CLI::App* cmd, CompareOptions& o) {
  cmd->add_option("--radius-ratio", o.radius_ratio, "curvature ball radius / reference bbox diagonal (Sec. 3.2)")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--axis-aligned-box", [&o] { o.box = BoxKind::axis_aligned; },
      "take the radius from the axis-aligned box, as the paper (default: principal-axes box, rotation-invariant)");
  cmd->add_flag_callback(
      "--no-border-compensation", [&o] { o.compensate_borders = false; },
      "plain eq. 1 at borders (default: compensate the strip that has no dihedral angle)");
}

void add_metric_options(CLI::App* cmd, CompareOptions& o) {
  add_curvature_options(cmd, o);
  cmd->add_option("--epsilon-ratio", o.epsilon_ratio, "eps of eq. 3 and 5 / mean curvature of the reference")
      ->capture_default_str();
  cmd->add_option("--anisotropy-threshold", o.anisotropy_threshold, "rho below which RW_gamma = 1 (eq. 5)")
      ->capture_default_str();
  cmd->add_option("--weight-min", o.weight_min, "smallest roughness weight (eq. 4)")->capture_default_str();
  cmd->add_option("--weight-max", o.weight_max, "largest roughness weight (eq. 4)")->capture_default_str();
  cmd->add_option("--roughness-low", o.low_percentile, "roughness percentile mapped to --weight-max")
      ->capture_default_str();
  cmd->add_option("--roughness-high", o.high_percentile, "roughness percentile mapped to --weight-min")
      ->capture_default_str();
  cmd->add_option("--minkowski-p", o.minkowski_p, "exponent of the pooling (eq. 6)")->capture_default_str();
  cmd->add_option("--score-a", o.score_a, "a of the psychometric score (eq. 7)")->capture_default_str();
  cmd->add_option("--score-b", o.score_b, "b of the psychometric score (eq. 7)")->capture_default_str();
  cmd->add_option("--local-percentile", o.local_percentile, "percentile of LTPDM reported as ltpdm_p95")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--no-component-fix", [&o] { o.fix_components = false; },
      "do not repair vertices that project onto another touching component (Sec. 4.1)");
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_huge_pages(argv);
  CLI::App app{"tpdm: how visible is the difference between a reference mesh and a processed one?\n"
               "Tensor-based Perceptual Distance Measure (Torkhani, Wang and Chassery, 2014)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tpdm 0.1.0");
  app::Common common;
  add_common_options(&app, common);

  app::CompareArgs cmp;
  auto* c = app.add_subcommand("compare", "TPDM between a reference mesh and a distorted one");
  c->add_option("REF", cmp.reference, "reference mesh (.off .obj .ply .stl)")->required();
  c->add_option("DIST", cmp.distorted, "distorted mesh (.off .obj .ply .stl)")->required();
  c->add_flag("--json", cmp.json, "print one JSON object instead of the summary");
  c->add_option("--map", cmp.map, "write the LTPDM map on the reference as PLY (quality + colours)");
  c->add_option("--map-range", cmp.map_range, "LTPDM values for the ends of the colour ramp (default 0 to max)")
      ->expected(2);
  c->add_option("--metrics", cmp.metrics, "any of tpdm,hausdorff,rms")->capture_default_str();
  c->add_option("--samples-per-face", cmp.sampling.samples_per_face, "Hausdorff/RMS: points per triangle besides the vertices")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  add_metric_options(c, cmp.options);
  add_common_options(c, common);

  app::CurvatureArgs cur;
  auto* k = app.add_subcommand("curvature", "principal curvatures and directions of every vertex, as CSV");
  k->add_option("MESH", cur.mesh, "mesh (.off .obj .ply .stl)")->required();
  k->add_option("--csv", cur.csv, "output CSV file (default: standard output)");
  add_curvature_options(k, cur.options);
  add_common_options(k, common);

  app::DemoArgs demo;
  auto* d = app.add_subcommand("demo", "visual masking on the Bimba model (paper Fig. 1)");
  d->add_option("--mesh", demo.mesh, "another mesh to run the demo on");
  d->add_option("--amplitude", demo.amplitude, "noise amplitude / bounding-box diagonal")->capture_default_str();
  d->add_option("--out-dir", demo.out_dir, "write the distorted meshes and their maps here");
  d->add_flag("--json", demo.json, "print JSON");
  add_common_options(d, common);

  // degrade: distortions applied in the order given; the modifiers apply to all.
  app::DegradeArgs deg;
  NoiseOptions noise;
  TaubinOptions taubin;
  QuantizeGrid grid = QuantizeGrid::per_axis;
  double noise_amplitude = 0, simplify_ratio = 1;
  int taubin_iterations = 0, quantize_bits = 0;
  std::string region = "all", noise_direction = "normal", noise_scale = "diagonal", quantize_grid = "axis";
  auto* g = app.add_subcommand("degrade", "apply standard distortions (noise, smoothing, quantization, simplification)");
  g->add_option("IN", deg.input, "input mesh")->required();
  g->add_option("OUT", deg.output, "output mesh (.off .obj .ply .stl, by extension)")->required();
  auto* o_noise = g->add_option("--noise", noise_amplitude, "uniform noise: u * A * d, u in [-1, 1]")->check(CLI::NonNegativeNumber);
  g->add_option("--noise-direction", noise_direction, "normal, random or xyz")
      ->check(CLI::IsMember({"normal", "random", "xyz"}))->capture_default_str();
  g->add_option("--noise-scale", noise_scale, "d: bounding-box diagonal, or mean distance to the centroid")
      ->check(CLI::IsMember({"diagonal", "centroid"}))->capture_default_str();
  auto* o_taubin = g->add_option("--taubin", taubin_iterations, "Taubin lambda/mu smoothing iterations")->check(CLI::NonNegativeNumber);
  g->add_option("--taubin-lambda", taubin.lambda, "Taubin lambda")->capture_default_str();
  g->add_option("--taubin-mu", taubin.mu, "Taubin mu")->capture_default_str();
  g->add_option("--region", region, "restrict noise and smoothing: all, smooth or rough half")
      ->check(CLI::IsMember({"all", "smooth", "rough"}))->capture_default_str();
  auto* o_quantize = g->add_option("--quantize", quantize_bits, "bits per coordinate")->check(CLI::Range(1, 40));
  g->add_option("--quantize-grid", quantize_grid, "axis: step per axis extent (MEPP); cube: longest side")
      ->check(CLI::IsMember({"axis", "cube"}))->capture_default_str();
  auto* o_simplify = g->add_option("--simplify", simplify_ratio, "keep this ratio of the triangles (quadric error)")
      ->check(CLI::Range(0.0, 1.0));
  g->add_option("--seed", noise.seed, "random seed of the noise")->capture_default_str();
  g->add_flag("--ascii", deg.ascii, "ascii PLY or STL output (default binary)");
  add_common_options(g, common);

  app::QuantizationArgs qa;
  std::string local_scale = "fitted";
  auto* q = app.add_subcommand("quantization", "TPDM against coordinate quantization; the optimum level (Sec. 4.2)");
  q->add_option("MESH", qa.mesh, "mesh")->required();
  q->add_option("--min-bits", qa.options.min_bits, "smallest bits per coordinate")->capture_default_str();
  q->add_option("--max-bits", qa.options.max_bits, "largest bits per coordinate")->capture_default_str();
  q->add_option("--tau", qa.options.tau, "threshold on the global score")->capture_default_str();
  q->add_option("--local-tau", qa.options.local_tau, "threshold on the 95th percentile of LTPDM")->capture_default_str();
  q->add_option("--local-scale", local_scale, "fitted: Phi(a + b p95), as the global score; raw: p95 itself")
      ->check(CLI::IsMember({"fitted", "raw"}))->capture_default_str();
  q->add_option("--quantize-grid", quantize_grid, "axis or cube")->check(CLI::IsMember({"axis", "cube"}));
  q->add_option("--csv", qa.csv, "write the table as CSV (- for standard output)");
  q->add_flag("--json", qa.json, "print JSON");
  add_metric_options(q, qa.options.metric);
  add_common_options(q, common);

  app::CalibrateArgs ca;
  std::string distortion = "noise";
  auto* cal = app.add_subcommand("calibrate", "find the distortion strength that gives a target score (Fig. 8)");
  cal->add_option("REF", ca.reference, "reference mesh")->required();
  cal->add_option("--distortion", distortion, "noise, taubin, quantize or simplify")
      ->check(CLI::IsMember({"noise", "taubin", "quantize", "simplify"}))->required();
  cal->add_option("--target-score", ca.options.target_score, "score to reach, in (0, 1)")->required();
  cal->add_option("--tolerance", ca.options.tolerance, "accepted |score - target|")->capture_default_str();
  cal->add_option("--out", ca.out, "write the calibrated mesh");
  cal->add_option("--region", region, "all, smooth or rough (noise, taubin)")->check(CLI::IsMember({"all", "smooth", "rough"}));
  cal->add_option("--noise-direction", noise_direction, "normal, random or xyz")->check(CLI::IsMember({"normal", "random", "xyz"}));
  cal->add_option("--seed", noise.seed, "random seed of the noise");
  cal->add_flag("--json", ca.json, "print JSON");
  add_metric_options(cal, ca.options.metric);
  add_common_options(cal, common);

  app::EvalArgs ev;
  std::string fit_mode = "fitted", overall_mode = "pooled";
  auto* e = app.add_subcommand("eval", "correlation of metrics with subjective scores over a manifest (Tables 2 to 5)");
  e->add_option("MANIFEST", ev.manifest, "CSV with columns model,reference,distorted,mos (paths relative to it)")->required();
  e->add_option("--metrics", ev.metrics, "any of tpdm,hausdorff,rms")->capture_default_str();
  e->add_option("--fit", fit_mode, "fitted (per database), paper (a = -1.14, b = 11.47 for TPDM) or none")
      ->check(CLI::IsMember({"fitted", "paper", "none"}))->capture_default_str();
  e->add_option("--overall", overall_mode, "pooled over all rows, or per-model-average")
      ->check(CLI::IsMember({"pooled", "per-model-average"}))->capture_default_str();
  e->add_option("--csv", ev.csv, "write the per-row values as CSV (- for standard output)");
  e->add_flag("--json", ev.json, "print the rows and the table as JSON");
  e->add_option("--samples-per-face", ev.sampling.samples_per_face, "Hausdorff/RMS: points per triangle")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  add_metric_options(e, ev.options);
  add_common_options(e, common);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "tpdm: usage error: %s (see tpdm --help)\n", e.what());
    return static_cast<int>(ErrorCode::usage);
  }

  auto to_region = [](const std::string& r) { return r == "smooth" ? Region::smooth : r == "rough" ? Region::rough : Region::all; };
  noise.region = taubin.region = to_region(region);
  noise.direction = noise_direction == "random" ? NoiseDirection::random
                    : noise_direction == "xyz"  ? NoiseDirection::xyz
                                                : NoiseDirection::normal;
  noise.scale = noise_scale == "centroid" ? NoiseScale::centroid : NoiseScale::diagonal;
  grid = quantize_grid == "cube" ? QuantizeGrid::cube : QuantizeGrid::per_axis;
  if (*g) {
    for (CLI::Option* opt : g->parse_order()) {
      DistortionStep step{};
      step.noise = noise;
      step.taubin = taubin;
      step.grid = grid;
      if (opt == o_noise) {
        step.kind = DistortionStep::Kind::noise;
        step.noise.amplitude = noise_amplitude;
      } else if (opt == o_taubin) {
        step.kind = DistortionStep::Kind::taubin;
        step.taubin.iterations = taubin_iterations;
      } else if (opt == o_quantize) {
        step.kind = DistortionStep::Kind::quantize;
        step.bits = quantize_bits;
      } else if (opt == o_simplify) {
        step.kind = DistortionStep::Kind::simplify;
        step.ratio = simplify_ratio;
      } else {
        continue;
      }
      deg.steps.push_back(step);
    }
  }
  qa.options.grid = grid;
  ev.fit = fit_mode == "paper" ? FitMode::paper : fit_mode == "none" ? FitMode::none : FitMode::fitted;
  ev.overall = overall_mode == "per-model-average" ? Overall::per_model_average : Overall::pooled;
  qa.options.local_scale = local_scale == "raw" ? LocalScale::raw : LocalScale::fitted;
  ca.options.distortion = distortion == "taubin" ? CalibratedDistortion::taubin
                          : distortion == "quantize" ? CalibratedDistortion::quantize
                          : distortion == "simplify" ? CalibratedDistortion::simplify
                                                     : CalibratedDistortion::noise;
  ca.options.base.noise = noise;
  ca.options.base.taubin = taubin;
  ca.options.base.grid = grid;

  try {
    set_thread_count(common.threads);
    if (*c) return app::run_compare(cmp, common);
    if (*k) return app::run_curvature(cur, common);
    if (*d) return app::run_demo(demo, common);
    if (*g) return app::run_degrade(deg, common);
    if (*q) return app::run_quantization(qa, common);
    if (*cal) return app::run_calibrate(ca, common);
    if (*e) return app::run_eval(ev, common);
  } catch (const Error& e) {
    std::fprintf(stderr, "tpdm: error: %s\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tpdm: error: out of memory\n");
    return static_cast<int>(ErrorCode::internal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tpdm: internal error: %s\n", e.what());
    return static_cast<int>(ErrorCode::internal);
  }
  return static_cast<int>(ErrorCode::usage);
}
