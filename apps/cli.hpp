// What every sub-command of `tpdm` shares: the common options, progress on
// stderr, checked outputs, JSON and CSV printing, numeric ranges.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tpdm/batch.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/io.hpp"
#include "tpdm/render.hpp"

namespace tpdm::app {

// Exit codes (README, "Exit codes").
enum Exit : int { kOk = 0, kInternal = 1, kUsage = 2, kBadInput = 3, kOutput = 4, kNotReached = 5, kMemory = 6 };

// The options every sub-command takes.
struct Context {
  int threads = 0;           // 0: all cores
  bool quiet = false;        // no warnings, no progress
  bool progress = false;     // progress on stderr even when it is not a terminal
  std::string format;        // input format for '-' or files without a known extension
  std::string stream_limit = "4G";  // pipes and devices are refused past this size
  std::string command;       // the sub-command, for messages ("compare")

  ReadOptions read_options() const;
};

void add_common_options(CLI::App* cmd, Context& ctx);

// Progress on stderr, the same look in every command: "tpdm eval: [12/40] d3.ply".
// On a terminal the line is rewritten in place, from the first second on;
// with --progress (logs) each update is a line of its own; --quiet: nothing.
class Progress {
 public:
  explicit Progress(const Context& ctx);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void show(const std::string& text);  // "[i/n] what" after "tpdm <command>: "
  void item(std::size_t i, std::size_t n, const std::string& what);
  // For CompareOptions::progress: the stages of one comparison.
  std::function<void(const char*, int, int)> stages(const std::string& prefix = "");
  void clear();

 private:
  bool enabled_, terminal_, shown_ = false;
  std::string command_;
  std::chrono::steady_clock::time_point start_;
};

void warn(const Context& ctx, const std::string& message);
void warn_all(const Context& ctx, const std::vector<std::string>& messages);

// A usage error (exit 2) with the message.
[[noreturn]] void usage_error(const std::string& message);

// Outputs checked before any work: none may be one of the inputs (also
// through a link or "./"), nor two the same file; "-" (standard output) at
// most once. Throws a usage error naming both.
void check_outputs(const std::vector<std::pair<std::string, std::string>>& outputs,  // option, path
                   const std::vector<std::string>& inputs);

// Writes text to a file atomically, or to standard output for "-".
void emit(const std::string& path, const std::string& text);

// The JSON value of a field as text, for JSON built here (invalid UTF-8 replaced).
std::string json_text(const std::string& key, const std::string& value);

// A path pattern for one output per row: "%d" or "%0Nd" replaced by the number.
bool has_number_pattern(const std::string& pattern);
std::string number_path(const std::string& pattern, long long number);

// Validators: finite numbers within [lo, hi] (an open end with open_low,
// open_high); integers within [lo, hi].
CLI::Validator finite_range(double lo, double hi, bool open_low = false, bool open_high = false);
CLI::Validator int_range(long long lo, long long hi);

// The metric's constants as options (--radius-ratio ... --no-component-fix).
void add_curvature_options(CLI::App* cmd, CompareOptions& o);
void add_metric_options(CLI::App* cmd, CompareOptions& o);
// MSDM2's and FMPD's constants (--msdm2-*, --fmpd-*), their references' values as defaults.
void add_msdm2_fmpd_options(CLI::App* cmd, Msdm2Options& msdm2, FmpdOptions& fmpd);

// Pictures (tpdm render, compare --png): view, size, colour map, title, supersampling.
struct PictureArgs {
  std::string view = "iso", size, colormap = "perceptual", title;
  int supersample = 2;
  bool no_colour_bar = false;
  bool title_given = false;
};
void add_picture_options(CLI::App* cmd, PictureArgs& a, bool colormap = true);
// The render options of the arguments; `width, height` when --size is not given.
RenderOptions render_options(const PictureArgs& a, int width, int height);
Colormap colormap_of(const PictureArgs& a);

// Shortest form that reads back to the same double.
void put_number(std::string& out, double x);

}  // namespace tpdm::app
