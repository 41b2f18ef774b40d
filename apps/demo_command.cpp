// tpdm demo: visual masking on the Bimba model (paper Fig. 1).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "tpdm/records.hpp"
#include "tpdm/distance_map.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"

#ifndef TPDM_DATA_DIR
#define TPDM_DATA_DIR "data"
#endif

namespace tpdm::app {

namespace {

struct DemoArgs {
  std::string mesh;     // empty: the Bimba model shipped with tpdm
  std::string out_dir;  // empty: write nothing
  double amplitude = 0.0025;
  bool json = false;
};

int run_demo(const DemoArgs& a, const Context& ctx) {
  std::string path = a.mesh;
  if (path.empty()) {
    // Installed (PREFIX/share/tpdm, beside PREFIX/bin/tpdm), or the source tree's data/.
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    for (const std::filesystem::path& p : {exe.parent_path() / "../share/tpdm/bimba.off",
                                           std::filesystem::path(TPDM_DATA_DIR) / "bimba.off",
                                           std::filesystem::path("data/bimba.off")})
      if (std::filesystem::exists(p, ec)) {
        path = p.lexically_normal().string();
        break;
      }
    if (path.empty()) throw Error(ErrorCode::bad_input, "the demo's mesh bimba.off is not installed (give --mesh)");
  }
  ReadReport report;
  const Mesh ref = read_mesh(path, &report, ctx.read_options());
  warn_all(ctx, report.warnings);
  Progress progress(ctx);
  NoiseOptions noise;
  noise.amplitude = a.amplitude;
  noise.seed = 2014;
  noise.region = Region::smooth;
  progress.item(0, 4, "noise in the smooth half");
  const Mesh smooth = add_noise(ref, noise);
  noise.region = Region::rough;
  progress.item(1, 4, "noise in the rough half");
  const Mesh rough = add_noise(ref, noise);
  progress.item(2, 4, "TPDM of the smooth-half noise");
  const CompareResult rs = compare(ref, smooth);
  progress.item(3, 4, "TPDM of the rough-half noise");
  const CompareResult rr = compare(ref, rough);
  progress.clear();
  auto rms = [&](const Mesh& m) { return rms_displacement(ref, m); };
  if (!a.out_dir.empty()) {
    std::filesystem::create_directories(a.out_dir);
    write_mesh(smooth, a.out_dir + "/noise_smooth.ply");
    write_mesh(rough, a.out_dir + "/noise_rough.ply");
    const double hi = std::max(rs.ltpdm_max, rr.ltpdm_max);
    write_distance_map(ref, rs.ltpdm, 0, hi, a.out_dir + "/map_smooth.ply");
    write_distance_map(ref, rr.ltpdm, 0, hi, a.out_dir + "/map_rough.ply");
  }
  if (a.json) {
    nlohmann::ordered_json j = {{"version", std::string(version())},
                                {"model", path},
                                {"amplitude", a.amplitude},
                                {"smooth", {{"tpdm", rs.tpdm}, {"score", rs.score}, {"rms_displacement", rms(smooth)}}},
                                {"rough", {{"tpdm", rr.tpdm}, {"score", rr.score}, {"rms_displacement", rms(rough)}}}};
    emit("-", j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
    return kOk;
  }
  std::printf("Visual masking, as in Fig. 1 of the paper: the same noise (amplitude %g of the\n"
              "bounding-box diagonal, along the normals) on half of the vertices of %s.\n\n",
              a.amplitude, path.c_str());
  std::printf("  noise in smooth regions:  TPDM %.4f  score %.3f  RMS displacement %.3g\n", rs.tpdm, rs.score, rms(smooth));
  std::printf("  noise in rough regions:   TPDM %.4f  score %.3f  RMS displacement %.3g\n\n", rr.tpdm, rr.score, rms(rough));
  std::printf("The geometric error is about the same; TPDM is %.1fx larger for the smooth-region\n"
              "noise, which is the more visible one (rough regions mask it).\n",
              rr.tpdm > 0 ? rs.tpdm / rr.tpdm : 0.0);
  if (!a.out_dir.empty())
    std::printf("\nWrote noise_smooth.ply, noise_rough.ply and their distance maps map_*.ply to %s\n", a.out_dir.c_str());
  return kOk;
}

}  // namespace

Runner add_demo(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* d = app.add_subcommand("demo", "visual masking on the Bimba model (paper Fig. 1)");
  d->add_option("--mesh", a->mesh, "another mesh to run the demo on");
  d->add_option("--amplitude", a->amplitude, "noise amplitude / bounding-box diagonal, [0, 1]")
      ->check(finite_range(0, 1))
      ->capture_default_str();
  d->add_option("--out-dir", a->out_dir, "write the distorted meshes and their maps here");
  d->add_flag("--json", a->json, "print JSON");
  return [a, &ctx] { return run_demo(*a, ctx); };
}

}  // namespace tpdm::app
