// tpdm degrade IN OUT [distortions]: the standard distortions of the
// subjective databases, applied in the order given.
#include "commands.hpp"
#include "tpdm/distortion.hpp"

namespace tpdm::app {

namespace {

struct DegradeArgs {
  std::string input, output;
  std::string out_format;
  bool ascii = false;
  NoiseOptions noise;
  TaubinOptions taubin;
  double noise_amplitude = 0, simplify_ratio = 1;
  int taubin_iterations = 0, quantize_bits = 0;
  std::string region = "all", noise_direction = "normal", noise_scale = "diagonal", quantize_grid = "axis";
  CLI::Option *o_noise = nullptr, *o_taubin = nullptr, *o_quantize = nullptr, *o_simplify = nullptr;
  CLI::App* cmd = nullptr;
};

Region to_region(const std::string& r) { return r == "smooth" ? Region::smooth : r == "rough" ? Region::rough : Region::all; }

// The distortions in the order given on the command line.
std::vector<DistortionStep> steps_of(const DegradeArgs& a) {
  NoiseOptions noise = a.noise;
  noise.region = to_region(a.region);
  noise.direction = a.noise_direction == "random" ? NoiseDirection::random
                    : a.noise_direction == "xyz"  ? NoiseDirection::xyz
                                                  : NoiseDirection::normal;
  noise.scale = a.noise_scale == "centroid" ? NoiseScale::centroid : NoiseScale::diagonal;
  TaubinOptions taubin = a.taubin;
  taubin.region = noise.region;
  std::vector<DistortionStep> steps;
  for (CLI::Option* opt : a.cmd->parse_order()) {
    DistortionStep step{};
    step.noise = noise;
    step.taubin = taubin;
    step.grid = a.quantize_grid == "cube" ? QuantizeGrid::cube : QuantizeGrid::per_axis;
    if (opt == a.o_noise) {
      step.kind = DistortionStep::Kind::noise;
      step.noise.amplitude = a.noise_amplitude;
    } else if (opt == a.o_taubin) {
      step.kind = DistortionStep::Kind::taubin;
      step.taubin.iterations = a.taubin_iterations;
    } else if (opt == a.o_quantize) {
      step.kind = DistortionStep::Kind::quantize;
      step.bits = a.quantize_bits;
    } else if (opt == a.o_simplify) {
      step.kind = DistortionStep::Kind::simplify;
      step.ratio = a.simplify_ratio;
    } else {
      continue;
    }
    steps.push_back(step);
  }
  return steps;
}

const char* step_name(const DistortionStep& s) {
  switch (s.kind) {
    case DistortionStep::Kind::noise: return "noise";
    case DistortionStep::Kind::taubin: return "Taubin smoothing";
    case DistortionStep::Kind::quantize: return "quantization";
    case DistortionStep::Kind::simplify: return "simplification";
  }
  return "?";
}

int run_degrade(const DegradeArgs& a, const Context& ctx) {
  const std::vector<DistortionStep> steps = steps_of(a);
  if (steps.empty()) usage_error("degrade: give at least one of --noise, --taubin, --quantize, --simplify");
  WriteOptions wo{!a.ascii, std::nullopt};
  if (!a.out_format.empty()) wo.format = parse_format_name(a.out_format);
  else if (!format_from_extension(a.output))
    usage_error(a.output + ": unknown output format (give .off, .obj, .ply or .stl, or --out-format)");
  check_outputs({{"OUT", a.output}}, {a.input});
  Progress progress(ctx);
  progress.show("reading");
  ReadReport report;
  Mesh m = read_mesh(a.input, &report, ctx.read_options());
  progress.clear();
  warn_all(ctx, report.warnings);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    progress.item(i, steps.size(), step_name(steps[i]));
    m = apply(m, steps[i]);
    // A distortion that diverges (a wild Taubin pair) must not write a file tpdm cannot read back.
    Vec3 lo = m.points[0], hi = m.points[0];
    bool finite = true;
    for (const Vec3& p : m.points) {
      finite &= p.allFinite();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (!finite || !(hi - lo).allFinite())
      usage_error(std::string(step_name(steps[i])) + " made non-finite coordinates: choose smaller factors");
  }
  progress.clear();
  write_mesh(m, a.output, wo);
  if (!ctx.quiet && a.output != "-")
    std::fprintf(stderr, "tpdm: wrote %s (%zu vertices, %zu triangles)\n", a.output.c_str(), m.vertex_count(),
                 m.triangle_count());
  return kOk;
}

}  // namespace

Runner add_degrade(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<DegradeArgs>();
  CLI::App* g = app.add_subcommand("degrade", "apply standard distortions (noise, smoothing, quantization, simplification)");
  a->cmd = g;
  g->add_option("IN", a->input, "input mesh ('-' for standard input)")->required();
  g->add_option("OUT", a->output, "output mesh (.off .obj .ply .stl by extension; '-' with --out-format)")->required();
  g->add_option("--out-format", a->out_format, "format of OUT when it is '-' or has no known extension")
      ->check(CLI::IsMember({"off", "obj", "ply", "stl"}));
  a->o_noise = g->add_option("--noise", a->noise_amplitude, "uniform noise: u * A * d, u in [-1, 1]; A in [0, 1]")
                   ->check(finite_range(0, 1));
  g->add_option("--noise-direction", a->noise_direction, "normal, random or xyz")
      ->check(CLI::IsMember({"normal", "random", "xyz"}))->capture_default_str();
  g->add_option("--noise-scale", a->noise_scale, "d: bounding-box diagonal, or mean distance to the centroid")
      ->check(CLI::IsMember({"diagonal", "centroid"}))->capture_default_str();
  a->o_taubin = g->add_option("--taubin", a->taubin_iterations, "Taubin lambda/mu smoothing iterations, 0 to 100000")
                    ->check(int_range(0, 100000));
  g->add_option("--taubin-lambda", a->taubin.lambda, "Taubin lambda, [-10, 10]")->check(finite_range(-10, 10))->capture_default_str();
  g->add_option("--taubin-mu", a->taubin.mu, "Taubin mu, [-10, 10]")->check(finite_range(-10, 10))->capture_default_str();
  g->add_option("--region", a->region, "restrict noise and smoothing: all, smooth or rough half")
      ->check(CLI::IsMember({"all", "smooth", "rough"}))->capture_default_str();
  a->o_quantize = g->add_option("--quantize", a->quantize_bits, "bits per coordinate, 1 to 40")->check(int_range(1, 40));
  g->add_option("--quantize-grid", a->quantize_grid, "axis: step per axis extent (MEPP); cube: longest side")
      ->check(CLI::IsMember({"axis", "cube"}))->capture_default_str();
  a->o_simplify = g->add_option("--simplify", a->simplify_ratio, "keep this ratio of the triangles, (0, 1] (quadric error)")
                      ->check(finite_range(0, 1, true));
  g->add_option("--seed", a->noise.seed, "random seed of the noise")->capture_default_str();
  g->add_flag("--ascii", a->ascii, "ascii PLY or STL output (default binary)");
  return [a, &ctx] { return run_degrade(*a, ctx); };
}

}  // namespace tpdm::app
