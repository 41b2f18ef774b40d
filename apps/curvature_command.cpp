// tpdm curvature MESH: the principal curvatures and directions of eq. 1 at
// every vertex, as CSV.
#include "commands.hpp"
#include "tpdm/curvature_tensor.hpp"

namespace tpdm::app {

namespace {

struct CurvatureArgs {
  std::string mesh;
  std::string csv = "-";
  CompareOptions options;  // radius ratio, box and border compensation are used
};

int run_curvature(const CurvatureArgs& a, const Context& ctx) {
  check_outputs({{"--csv", a.csv}}, {a.mesh});
  Progress progress(ctx);
  progress.show("reading");
  ReadReport report;
  const Mesh mesh = read_mesh(a.mesh, &report, ctx.read_options());
  progress.clear();
  warn_all(ctx, report.warnings);
  progress.show("curvature");
  CurvatureField f;
  try {
    f = curvature_tensors(mesh, a.options.radius_ratio * box_diagonal(mesh, a.options.box),
                          CurvatureOptions{a.options.compensate_borders});
  } catch (const Error& e) {
    if (e.code() != ErrorCode::bad_input) throw;
    throw_input_error(a.mesh, 0, e.what());  // balls that hold the whole mesh: this file's
  }
  progress.clear();
  std::string out = "vertex,kmin,kmax,dmin_x,dmin_y,dmin_z,dmax_x,dmax_y,dmax_z\n";
  out.reserve(out.size() + f.size() * 120);
  for (std::size_t v = 0; v < f.size(); ++v) {
    out += std::to_string(v);
    for (double x : {f.kmin[v], f.kmax[v], f.dmin[v][0], f.dmin[v][1], f.dmin[v][2], f.dmax[v][0], f.dmax[v][1],
                     f.dmax[v][2]}) {
      out += ',';
      put_number(out, x);
    }
    out += '\n';
  }
  emit(a.csv, out);
  if (a.csv != "-" && !ctx.quiet)
    std::fprintf(stderr, "tpdm: wrote %zu row%s to %s\n", f.size(), f.size() == 1 ? "" : "s", a.csv.c_str());
  return kOk;
}

}  // namespace

Runner add_curvature(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<CurvatureArgs>();
  CLI::App* k = app.add_subcommand("curvature", "principal curvatures and directions of every vertex, as CSV");
  k->add_option("MESH", a->mesh, "mesh (.off .obj .ply .stl, '-' for standard input)")->required();
  k->add_option("--csv", a->csv, "output CSV file (- or none: standard output)");
  add_curvature_options(k, a->options);
  return [a, &ctx] { return run_curvature(*a, ctx); };
}

}  // namespace tpdm::app
