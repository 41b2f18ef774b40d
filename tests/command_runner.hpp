// Runs the `tpdm` command in a child process, for the command's tests: its
// exit code or signal, its standard output and error, with a file size limit
// (a full disk), standard output sent to a file (/dev/full), standard input
// from a file, and a hook while it runs (to interrupt it).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace tpdm::test {

struct Outcome {
  int code = -1;    // exit code, -1 when killed
  int signal = 0;   // the signal that ended it
  std::string out, err;
};

struct RunOptions {
  std::string stdin_file;            // empty: /dev/null
  std::string stdout_file;           // empty: captured
  long long file_size_limit = -1;    // RLIMIT_FSIZE in bytes; -1: none
  std::function<void(pid_t)> while_running;  // called once the child runs
};

inline Outcome run_tpdm(const std::vector<std::string>& args, const TempDir& dir, const RunOptions& o = {}) {
  const std::string out = o.stdout_file.empty() ? dir.file("stdout.txt") : o.stdout_file;
  const std::string err = dir.file("stderr.txt");
  std::vector<std::string> argv_s = {TPDM_EXECUTABLE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string in = o.stdin_file.empty() ? "/dev/null" : o.stdin_file;
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls before exec.
    if (o.file_size_limit >= 0) {
      rlimit r{static_cast<rlim_t>(o.file_size_limit), static_cast<rlim_t>(o.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &r);
    }
    const int fi = ::open(in.c_str(), O_RDONLY);
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fi < 0 || fo < 0 || fe < 0) ::_exit(126);
    ::dup2(fi, 0);
    ::dup2(fo, 1);
    ::dup2(fe, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Outcome r;
  if (pid < 0) return r;
  if (o.while_running) o.while_running(pid);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  if (o.stdout_file.empty()) r.out = read_bytes(out);
  r.err = read_bytes(err);
  return r;
}

// The files of a folder whose names contain `part` (leftover temporaries).
inline std::vector<std::string> files_containing(const std::string& folder, const std::string& part) {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(folder))
    if (e.path().filename().string().find(part) != std::string::npos) found.push_back(e.path().string());
  return found;
}

inline const std::string kBimba = TPDM_REPO_DATA "/bimba.off";

}  // namespace tpdm::test
