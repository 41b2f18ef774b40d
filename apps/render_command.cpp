// tpdm render MESH [DISTORTED] --png OUT.png: a picture of a map without a
// display (the map's per-vertex values, shaded; side by side with a
// distorted mesh).
#include <cmath>

#include "commands.hpp"
#include "tpdm/render.hpp"

namespace tpdm::app {

namespace {

struct RenderArgs {
  std::string mesh, distorted, png, values = "quality";
  std::vector<double> range;
  bool plain = false;
  PictureArgs picture;
};

int run_render(const RenderArgs& a, const Context& ctx) {
  if (a.png.empty()) usage_error("render: give --png OUT.png");
  if (!a.range.empty() && !(std::isfinite(a.range[0]) && std::isfinite(a.range[1]) && a.range[0] < a.range[1]))
    usage_error("--range LO HI needs finite LO < HI");
  if (a.plain && !a.distorted.empty()) usage_error("--no-values and a distorted mesh: the third panel needs values");
  std::vector<std::string> inputs = {a.mesh};
  if (!a.distorted.empty()) inputs.push_back(a.distorted);
  check_outputs({{"--png", a.png}}, inputs);
  const bool pair = !a.distorted.empty();
  RenderOptions o = render_options(a.picture, pair ? 1536 : 1024, pair ? 720 : 1024);
  if (!a.range.empty()) o.lo = a.range[0], o.hi = a.range[1];
  o.value_name = a.values;
  if (!a.picture.title_given) o.title = a.mesh + (pair ? " | " + a.distorted : "");
  validate(o);
  Progress progress(ctx);
  progress.show("reading");
  ReadOptions ro = ctx.read_options();
  if (!a.plain) ro.vertex_values = a.values;
  ReadReport report;
  const Mesh mesh = read_mesh(a.mesh, &report, ro);
  warn_all(ctx, report.warnings);
  progress.show("rendering");
  Image img;
  if (pair) {
    ReadReport dist_report;
    const Mesh dist = read_mesh(a.distorted, &dist_report, ctx.read_options());
    warn_all(ctx, dist_report.warnings);
    img = render_side_by_side(mesh, dist, report.vertex_values, o);
  } else {
    img = render_map(mesh, a.plain ? std::vector<double>{} : report.vertex_values, o);
  }
  progress.clear();
  write_png(img, a.png);
  if (!ctx.quiet) std::fprintf(stderr, "tpdm: wrote %s (%dx%d)\n", a.png.c_str(), img.width, img.height);
  return kOk;
}

}  // namespace

Runner add_render(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* r = app.add_subcommand("render", "a picture (PNG) of a map or any mesh with per-vertex values, without a display");
  r->add_option("MESH", a->mesh, "a map written by compare --map, or any PLY with a per-vertex value")->required();
  r->add_option("DISTORTED", a->distorted, "a distorted mesh: reference, distorted and map side by side");
  r->add_option("--png", a->png, "the picture to write")->required();
  r->add_option("--values", a->values, "the PLY vertex property that colours the mesh")->capture_default_str();
  r->add_flag("--no-values", a->plain, "the mesh shaded grey, without values");
  r->add_option("--range", a->range, "values of the colour bar's ends (default 0, or the minimum, to the maximum)")->expected(2);
  add_picture_options(r, a->picture);
  return [a, &ctx] { return run_render(*a, ctx); };
}

}  // namespace tpdm::app
