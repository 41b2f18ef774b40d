// tpdm: the Tensor-based Perceptual Distance Measure of Torkhani, Wang and
// Chassery (2014) on the command line. Exit codes: 0 success, 1 internal
// error, 2 usage, 3 bad input file, 4 output not writable, 5 calibration
// target not reached, 6 not enough memory.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>

#include "commands.hpp"
#include "tpdm/error.hpp"
#include "tpdm/huge_pages.hpp"
#include "tpdm/output.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/records.hpp"

using namespace tpdm;
using namespace tpdm::app;

namespace {

// SIGINT, SIGTERM, SIGHUP, SIGQUIT: the outputs being written are removed
// (the old files stay), then the signal does what it would have done.
extern "C" void on_signal(int sig) {
  remove_partial_outputs();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_signal_handlers() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(sig, on_signal);
  // A file size limit (ulimit -f) makes the write fail (EFBIG), handled as
  // any failed write, instead of killing the process mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
}

std::vector<std::string> names_of(const std::vector<CLI::App*>& subs) {
  std::vector<std::string> names;
  for (const CLI::App* s : subs) names.push_back(s->get_name());
  return names;
}

// Every long and short name of a command's options (and --help, --version).
std::vector<std::string> option_names(const CLI::App* cmd) {
  std::vector<std::string> names = {"--help", "-h", "--version", "-V"};
  for (const CLI::Option* o : cmd->get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

bool is_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

// Unknown commands and options, before CLI11 (which would first complain of
// a missing positional): the one that is wrong, and the closest right one.
// Returns an exit code when the run ends here (help printed, or an error).
int precheck(CLI::App& app, const std::vector<std::string>& args) {
  const std::vector<CLI::App*> subs = app.get_subcommands([](CLI::App*) { return true; });
  const std::vector<std::string> commands = names_of(subs);
  std::size_t i = 0;
  // Global options before the command.
  for (; i < args.size() && args[i].size() > 1 && args[i][0] == '-'; ++i) {
    const std::string name = args[i].substr(0, args[i].find('='));
    if (name == "--help" || name == "-h" || name == "--version" || name == "-V") return -1;  // CLI11 prints them
    const std::vector<std::string> known = option_names(&app);
    if (std::find(known.begin(), known.end(), name) == known.end())
      usage_error("unknown option '" + name + "'" + did_you_mean(name, known));
    if (args[i].find('=') == std::string::npos && (name == "--threads" || name == "--format" || name == "--stream-limit")) ++i;
  }
  if (i == args.size()) {
    std::fprintf(stderr, "%s", app.help().c_str());
    usage_error("a command is required (see tpdm help)");
  }
  const std::string& command = args[i];
  if (command == "help") {
    if (i + 1 == args.size()) {
      std::printf("%s", app.help().c_str());
      return 0;
    }
    const std::string& which = args[i + 1];
    for (CLI::App* s : subs)
      if (s->get_name() == which) {
        std::printf("%s", s->help().c_str());
        return 0;
      }
    usage_error("unknown command '" + which + "'" + did_you_mean(which, commands) + " (see tpdm help)");
  }
  CLI::App* sub = nullptr;
  for (CLI::App* s : subs)
    if (s->get_name() == command) sub = s;
  if (!sub) usage_error("unknown command '" + command + "'" + did_you_mean(command, commands) + " (see tpdm help)");
  const std::vector<std::string> known = option_names(sub);
  for (std::size_t k = i + 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--") break;
    if (a.size() < 2 || a[0] != '-' || is_number(a)) continue;
    const std::string name = a.substr(0, a.find('='));
    if (std::find(known.begin(), known.end(), name) == known.end())
      usage_error("unknown option '" + name + "' for 'tpdm " + command + "'" + did_you_mean(name, known) +
                  " (see tpdm " + command + " --help)");
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_huge_pages(argv);
  install_signal_handlers();
  const std::string version_text = "tpdm " + std::string(version());
  CLI::App app{"tpdm " + std::string(version()) +
               ": how visible is the difference between a reference mesh and a processed one?\n"
               "Tensor-based Perceptual Distance Measure (Torkhani, Wang and Chassery, 2014).\n"
               "tpdm help COMMAND shows the options of a command.",
               "tpdm"};
  app.set_version_flag("--version,-V", version_text);
  app.require_subcommand(1);
  Context ctx;
  add_common_options(&app, ctx);
  std::vector<std::pair<CLI::App*, Runner>> commands;
  auto add = [&](Runner (*f)(CLI::App&, Context&)) {
    Runner r = f(app, ctx);
    CLI::App* sub = app.get_subcommands([](CLI::App*) { return true; }).back();
    sub->set_version_flag("--version,-V", version_text);
    add_common_options(sub, ctx);
    commands.emplace_back(sub, std::move(r));
  };
  add(add_compare);
  add(add_curvature);
  add(add_degrade);
  add(add_quantization);
  add(add_calibrate);
  add(add_batch);
  add(add_eval);
  add(add_render);
  add(add_report);
  add(add_demo);

  int code = kOk;
  std::string which;
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (const int early = precheck(app, args); early >= 0) return early;
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
      for (const auto& [sub, run] : commands)
        if (sub->parsed()) which = " " + sub->get_name();
      throw Error(ErrorCode::usage, e.what() + std::string(" (see tpdm") + which + " --help)");
    }
    set_thread_count(ctx.threads);
    for (const auto& [sub, run] : commands)
      if (*sub) {
        ctx.command = sub->get_name();
        code = run();
      }
  } catch (const Error& e) {
    std::fprintf(stderr, "tpdm: %s%s\n", e.code() == ErrorCode::usage ? "usage error: " : "error: ", e.what());
    code = static_cast<int>(e.code());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tpdm: error: out of memory\n");
    code = kMemory;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tpdm: internal error: %s\n", e.what());
    code = kInternal;
  }
  // What was printed must have reached standard output (a full disk, /dev/full).
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "tpdm: error: standard output: write failed: %s\n", std::strerror(errno));
    if (code == kOk) code = kOutput;
  }
  return code;
}
