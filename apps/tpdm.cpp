// tpdm: the Tensor-based Perceptual Distance Measure of Torkhani, Wang and
// Chassery (2014) on the command line. Exit codes: 0 success, 1 internal
// error, 2 usage, 3 bad input file, 4 output not writable.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>

#include "commands.hpp"
#include "tpdm/error.hpp"
#include "tpdm/parallel.hpp"

using namespace tpdm;

namespace {

void add_common_options(CLI::App* cmd, app::Common& common) {
  cmd->add_option("--threads", common.threads, "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", common.quiet, "no warnings or progress on stderr");
}

void add_curvature_options(CLI::App* cmd, Options& o) {
  cmd->add_option("--radius-ratio", o.radius_ratio, "curvature ball radius / reference bbox diagonal (Sec. 3.2)")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--axis-aligned-box", [&o] { o.box = BoxKind::axis_aligned; },
      "take the radius from the axis-aligned box, as the paper (default: principal-axes box, rotation-invariant)");
  cmd->add_flag_callback(
      "--no-border-compensation", [&o] { o.compensate_borders = false; },
      "plain eq. 1 at borders (default: compensate the strip that has no dihedral angle)");
}

void add_metric_options(CLI::App* cmd, Options& o) {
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "tpdm: usage error: %s (see tpdm --help)\n", e.what());
    return static_cast<int>(ErrorCode::usage);
  }

  try {
    set_thread_count(common.threads);
    if (*c) return app::run_compare(cmp, common);
    if (*k) return app::run_curvature(cur, common);
    if (*d) return app::run_demo(demo, common);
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
