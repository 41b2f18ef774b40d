#include "cli.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>

#include "tpdm/error.hpp"
#include "tpdm/output.hpp"
#include "tpdm/parallel.hpp"

namespace tpdm::app {

namespace {

// "4G", "512M", "100k", "12345": bytes.
std::size_t parse_size(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    usage_error("--stream-limit: not a size: '" + text + "' (e.g. 4G, 512M)");
  }
  const std::string unit = text.substr(used);
  double factor = 1;
  if (unit == "k" || unit == "K") factor = 1024.0;
  else if (unit == "M") factor = 1024.0 * 1024;
  else if (unit == "G") factor = 1024.0 * 1024 * 1024;
  else if (unit == "T") factor = 1024.0 * 1024 * 1024 * 1024;
  else if (!unit.empty()) usage_error("--stream-limit: unknown unit '" + unit + "' (k, M, G or T)");
  if (!(value * factor >= 1 && value * factor < 1e18)) usage_error("--stream-limit must be at least 1 byte");
  return static_cast<std::size_t>(value * factor);
}

}  // namespace

ReadOptions Context::read_options() const {
  ReadOptions o;
  if (!format.empty()) o.format = parse_format_name(format);
  o.stream_limit = parse_size(stream_limit);
  return o;
}

void add_common_options(CLI::App* cmd, Context& ctx) {
  cmd->add_option("--threads", ctx.threads, "worker threads, 0 to 1024 (0: all cores); results do not depend on it")
      ->check(int_range(0, 1024));
  cmd->add_flag("--quiet,-q", ctx.quiet, "no warnings or progress on stderr");
  cmd->add_flag("--progress", ctx.progress, "show progress on stderr even when it is not a terminal (logs)");
  cmd->add_option("--format", ctx.format, "format of input meshes that are '-' (standard input) or have no known extension")
      ->check(CLI::IsMember({"off", "obj", "ply", "stl"}));
  cmd->add_option("--stream-limit", ctx.stream_limit, "refuse to read more from a pipe or device (e.g. 4G, 512M)")
      ->capture_default_str();
}

Progress::Progress(const Context& ctx)
    : enabled_(!ctx.quiet && (ctx.progress || isatty(STDERR_FILENO))),
      terminal_(isatty(STDERR_FILENO) && !ctx.progress),
      command_(ctx.command),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { clear(); }

void Progress::show(const std::string& text) {
  if (!enabled_) return;
  if (terminal_) {
    if (std::chrono::steady_clock::now() - start_ < std::chrono::seconds(1)) return;
    std::fprintf(stderr, "\r\033[Ktpdm %s: %s", command_.c_str(), text.c_str());
    shown_ = true;
  } else {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "tpdm %s: %s (%.1f s)\n", command_.c_str(), text.c_str(), t);
  }
  std::fflush(stderr);
}

void Progress::item(std::size_t i, std::size_t n, const std::string& what) {
  show("[" + std::to_string(i + 1) + "/" + std::to_string(n) + "] " + what);
}

std::function<void(const char*, int, int)> Progress::stages(const std::string& prefix) {
  if (!enabled_) return {};
  return [this, prefix](const char* stage, int index, int count) {
    show(prefix + "[" + std::to_string(index + 1) + "/" + std::to_string(count) + "] " + stage);
  };
}

void Progress::clear() {
  if (shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
}

void warn(const Context& ctx, const std::string& message) {
  if (!ctx.quiet) std::fprintf(stderr, "tpdm: warning: %s\n", message.c_str());
}

void warn_all(const Context& ctx, const std::vector<std::string>& messages) {
  for (const std::string& m : messages) warn(ctx, m);
}

void usage_error(const std::string& message) { throw Error(ErrorCode::usage, message); }

void check_outputs(const std::vector<std::pair<std::string, std::string>>& outputs, const std::vector<std::string>& inputs) {
  int to_stdout = 0;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [option, path] = outputs[i];
    if (path.empty()) continue;
    if (path == "-") {
      if (++to_stdout > 1) usage_error(option + " -: another output already goes to standard output");
      continue;
    }
    for (const std::string& in : inputs)
      if (in == path || same_file(path, in))
        usage_error(option + " " + path + ": is the input " + in + " (an output must not overwrite an input)");
    for (std::size_t j = 0; j < i; ++j)
      if (outputs[j].second == path || same_file(outputs[j].second, path))
        usage_error(option + " " + path + ": is also the output of " + outputs[j].first);
  }
}

void emit(const std::string& path, const std::string& text) { write_file_atomic(path, text); }

std::string json_text(const std::string& key, const std::string& value) {
  return nlohmann::json{{key, value}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool has_number_pattern(const std::string& pattern) {
  static const std::regex re("%0?[0-9]*d");
  return std::regex_search(pattern, re);
}

std::string number_path(const std::string& pattern, long long number) {
  static const std::regex re("%(0?)([0-9]*)d");
  std::smatch m;
  if (!std::regex_search(pattern, m, re)) return pattern;
  std::string digits = std::to_string(number < 0 ? -number : number);
  const std::size_t width = m[2].length() ? std::stoul(m[2].str()) : 0;
  if (digits.size() < width) digits.insert(0, width - digits.size(), m[1].length() ? '0' : ' ');
  if (number < 0) digits.insert(0, "-");
  return m.prefix().str() + digits + m.suffix().str();
}

CLI::Validator finite_range(double lo, double hi, bool open_low, bool open_high) {
  char name[64];
  std::snprintf(name, sizeof name, "in %c%g, %g%c", open_low ? '(' : '[', lo, hi, open_high ? ')' : ']');
  const std::string range = name + 3;
  return CLI::Validator(
      [lo, hi, open_low, open_high, range](std::string& input) -> std::string {
        const char* b = input.c_str();
        char* e = nullptr;
        const double x = std::strtod(b, &e);
        if (e == b || *e != '\0') return "not a number: '" + input + "'";
        if (!std::isfinite(x) || x < lo || x > hi || (open_low && x == lo) || (open_high && x == hi))
          return input + " is out of range: expected a finite number in " + range;
        return {};
      },
      name);
}

CLI::Validator int_range(long long lo, long long hi) {
  const std::string name = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi](std::string& input) -> std::string {
        long long x = 0;
        const auto r = std::from_chars(input.data(), input.data() + input.size(), x);
        if (r.ec != std::errc() || r.ptr != input.data() + input.size())
          return "not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]: '" + input + "'";
        if (x < lo || x > hi)
          return input + " is out of range: expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        return {};
      },
      name);
}

void add_curvature_options(CLI::App* cmd, CompareOptions& o) {
  cmd->add_option("--radius-ratio", o.radius_ratio, "curvature ball radius / reference bbox diagonal (Sec. 3.2), (0, 0.25]")
      ->check(finite_range(0, 0.25, true))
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
  cmd->add_option("--epsilon-ratio", o.epsilon_ratio, "eps of eq. 3 and 5 / mean curvature of the reference, [0, 100]")
      ->check(finite_range(0, 100))
      ->capture_default_str();
  cmd->add_option("--anisotropy-threshold", o.anisotropy_threshold, "rho below which RW_gamma = 1 (eq. 5), [0, 1]")
      ->check(finite_range(0, 1))
      ->capture_default_str();
  cmd->add_option("--weight-min", o.weight_min, "smallest roughness weight (eq. 4), [0, 1e6]")
      ->check(finite_range(0, 1e6))
      ->capture_default_str();
  cmd->add_option("--weight-max", o.weight_max, "largest roughness weight (eq. 4), [weight-min, 1e6]")
      ->check(finite_range(0, 1e6))
      ->capture_default_str();
  cmd->add_option("--roughness-low", o.low_percentile, "roughness percentile mapped to --weight-max, [0, 100)")
      ->check(finite_range(0, 100))
      ->capture_default_str();
  cmd->add_option("--roughness-high", o.high_percentile, "roughness percentile mapped to --weight-min, (low, 100]")
      ->check(finite_range(0, 100))
      ->capture_default_str();
  cmd->add_option("--minkowski-p", o.minkowski_p, "exponent of the pooling (eq. 6), [1, 100]")
      ->check(finite_range(1, 100))
      ->capture_default_str();
  cmd->add_option("--score-a", o.score_a, "a of the psychometric score (eq. 7)")->check(finite_range(-1e6, 1e6))->capture_default_str();
  cmd->add_option("--score-b", o.score_b, "b of the psychometric score (eq. 7)")->check(finite_range(-1e6, 1e6))->capture_default_str();
  cmd->add_option("--local-percentile", o.local_percentile, "percentile of LTPDM reported as ltpdm_p95, [0, 100]")
      ->check(finite_range(0, 100))
      ->capture_default_str();
  cmd->add_flag_callback(
      "--no-component-fix", [&o] { o.fix_components = false; },
      "do not repair vertices that project onto another touching component (Sec. 4.1)");
  cmd->add_flag("--weld", o.weld, "merge coincident vertices of both meshes first (as Metro's -L); off by default");
}

void add_msdm2_fmpd_options(CLI::App* cmd, Msdm2Options& m, FmpdOptions& f) {
  cmd->add_option("--msdm2-scales", m.scales, "MSDM2: number of scales, 1 to 100")->check(int_range(1, 100))->capture_default_str();
  cmd->add_option("--msdm2-radius", m.radius_first, "MSDM2: curvature radius of the first scale / largest side of the box, (0, 1]")
      ->check(finite_range(1e-9, 1))->capture_default_str();
  cmd->add_option("--msdm2-radius-step", m.radius_step, "MSDM2: the radius's step from one scale to the next, [0, 1]")
      ->check(finite_range(0, 1))->capture_default_str();
  cmd->add_option("--msdm2-neighbourhood", m.neighbourhood_factor, "MSDM2: statistics radius / curvature radius, (0, 100]")
      ->check(finite_range(1e-9, 100))->capture_default_str();
  cmd->add_option("--msdm2-structure-weight", m.structure_weight, "MSDM2: weight of the structure term f3, [0, 100]")
      ->check(finite_range(0, 100))->capture_default_str();
  cmd->add_option("--msdm2-pooling", m.pooling_exponent, "MSDM2: exponent of the pooling, [1, 100]")
      ->check(finite_range(1, 100))->capture_default_str();
  cmd->add_flag_callback("--msdm2-one-direction", [&m] { m.both_directions = false; },
                         "MSDM2: MEPP2's direction alone (the distorted mesh's vertices), in half the time; no reverse or mean");
  cmd->add_flag("--msdm2-barycentric", m.barycentric,
                "MSDM2: interpolate at the closest point by its barycentric coordinates (MEPP2 weights by the unprojected vertex)");
  cmd->add_option("--fmpd-exponent", f.exponent, "FMPD: a of the power model, (0, 1]")->check(finite_range(1e-9, 1))->capture_default_str();
  cmd->add_option("--fmpd-slope", f.slope, "FMPD: b, the slope above the turning point, [0, 100]")
      ->check(finite_range(0, 100))->capture_default_str();
  cmd->add_option("--fmpd-floor", f.floor, "FMPD: least local roughness, (0, 1]")->check(finite_range(1e-12, 1))->capture_default_str();
  cmd->add_option("--fmpd-ceiling", f.ceiling, "FMPD: greatest local roughness, at least, (floor, 1e6]")
      ->check(finite_range(1e-12, 1e6))->capture_default_str();
  cmd->add_option("--fmpd-ceiling-factor", f.ceiling_factor, "FMPD: ... or this many times the smaller mean roughness, (0, 1e6]")
      ->check(finite_range(1e-12, 1e6))->capture_default_str();
  cmd->add_option("--fmpd-scale", f.scale, "FMPD: c of min(1, c |R1 - R2|), (0, 1e6]")->check(finite_range(1e-12, 1e6))->capture_default_str();
}

void add_picture_options(CLI::App* cmd, PictureArgs& a, bool colormap) {
  cmd->add_option("--view", a.view, "front, back, left, right, top, bottom, iso or all (a grid of the seven)")
      ->check(CLI::IsMember({"front", "back", "left", "right", "top", "bottom", "iso", "all"}))
      ->capture_default_str();
  cmd->add_option("--size", a.size, "WIDTHxHEIGHT of the picture, 64 to 8192 each (default by layout)");
  if (colormap)
    cmd->add_option("--colormap", a.colormap, "perceptual (the default: lightness rising steadily), jet (the paper's) or gray")
        ->check(CLI::IsMember({"perceptual", "jet", "gray"}))
        ->capture_default_str();
  cmd->add_option("--title", a.title, "the title line (default: the files and the numbers)")
      ->each([&a](const std::string&) { a.title_given = true; });
  cmd->add_option("--supersample", a.supersample, "samples per pixel along each axis (anti-aliasing), 1 to 4")
      ->check(int_range(1, 4))
      ->capture_default_str();
  cmd->add_flag("--no-colour-bar", a.no_colour_bar, "no colour bar under the picture");
}

Colormap colormap_of(const PictureArgs& a) { return *parse_colormap(a.colormap); }

RenderOptions render_options(const PictureArgs& a, int width, int height) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  if (!a.size.empty()) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 64 ||
        w > 8192 || h < 64 || h > 8192)
      usage_error("--size " + a.size + ": expected WIDTHxHEIGHT, each 64 to 8192 (e.g. 1024x1024)");
    o.width = w;
    o.height = h;
  }
  o.view = *parse_view(a.view);
  o.colormap = colormap_of(a);
  o.title = a.title;
  o.supersample = a.supersample;
  o.colour_bar = !a.no_colour_bar;
  return o;
}

void put_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

}  // namespace tpdm::app
