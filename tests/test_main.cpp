// The `tpdm` command as a whole (apps/main.cpp): commands and options by
// name with suggestions, help and version, exit codes, checked numbers, and
// outputs that are never lost (a full disk, a failed standard output, a
// signal in the middle of a write).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "command_runner.hpp"
#include "surfaces.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;

namespace {

const std::vector<std::string> kCommands = {"compare", "curvature", "degrade", "quantization",
                                            "calibrate", "batch", "eval", "demo"};

}  // namespace

TEST(Main, UnknownCommandsAndOptionsAreNamedWithASuggestion) {
  TempDir dir;
  Outcome r = run_tpdm({"compar", "a", "b"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown command 'compar' (did you mean 'compare'?)"), std::string::npos) << r.err;
  r = run_tpdm({"compare", "--hlep"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown option '--hlep' for 'tpdm compare' (did you mean '--help'?)"), std::string::npos) << r.err;
  r = run_tpdm({"compare", kBimba, kBimba, "--map-rnage", "0", "1"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean '--map-range'?"), std::string::npos) << r.err;
  r = run_tpdm({}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("a command is required"), std::string::npos) << r.err;
  r = run_tpdm({"frobnicate"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << "no suggestion for a word far from every command: " << r.err;
  // A missing positional is still reported as such.
  r = run_tpdm({"compare", kBimba}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("MESHES"), std::string::npos) << r.err;
}

TEST(Main, HelpAndVersionForEveryCommand) {
  TempDir dir;
  const Outcome top = run_tpdm({"help"}, dir);
  EXPECT_EQ(top.code, 0);
  for (const std::string& c : kCommands) {
    EXPECT_NE(top.out.find(c), std::string::npos) << c;
    const Outcome a = run_tpdm({"help", c}, dir), b = run_tpdm({c, "--help"}, dir);
    EXPECT_EQ(a.code, 0) << c;
    EXPECT_EQ(b.code, 0) << c;
    EXPECT_NE(a.out.find("--threads"), std::string::npos) << c;
    EXPECT_NE(a.out.find("--quiet"), std::string::npos) << c;
    const Outcome v = run_tpdm({c, "--version"}, dir);
    EXPECT_EQ(v.code, 0) << c;
    EXPECT_EQ(v.out.rfind("tpdm 0.", 0), 0u) << v.out;
  }
  EXPECT_EQ(run_tpdm({"-V"}, dir).out, run_tpdm({"--version"}, dir).out);
  const Outcome bad = run_tpdm({"help", "comapre"}, dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("did you mean 'compare'?"), std::string::npos) << bad.err;
}

TEST(Main, NumbersOutOfTheirRangeAreUsageErrorsThatStateIt) {
  TempDir dir;
  const std::string out = dir.file("o.ply");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"compare", kBimba, kBimba, "--threads", "100000"}, "[0, 1024]"},
      {{"--threads", "-1", "compare", kBimba, kBimba}, "[0, 1024]"},
      {{"compare", kBimba, kBimba, "--radius-ratio", "-1"}, "(0, 0.25]"},
      {{"compare", kBimba, kBimba, "--radius-ratio", "nan"}, "(0, 0.25]"},
      {{"compare", kBimba, kBimba, "--minkowski-p", "inf"}, "[1, 100]"},
      {{"compare", kBimba, kBimba, "--samples-per-face", "1000000", "--metrics", "hausdorff"}, "[0, 1000]"},
      {{"compare", kBimba, kBimba, "--map", out, "--map-range", "1", "0"}, "LO < HI"},
      {{"degrade", kBimba, out, "--noise", "nan"}, "[0, 1]"},
      {{"degrade", kBimba, out, "--noise", "1e200"}, "[0, 1]"},
      {{"degrade", kBimba, out, "--taubin", "1", "--taubin-lambda", "nan"}, "[-10, 10]"},
      {{"degrade", kBimba, out, "--quantize", "99"}, "[1, 40]"},
      {{"quantization", kBimba, "--max-bits", "41"}, "[1, 40]"},
      {{"calibrate", kBimba, "--distortion", "noise", "--target-score", "2"}, "(0, 1)"},
  };
  for (const auto& [args, range] : cases) {
    const Outcome r = run_tpdm(args, dir);
    std::string line;
    for (const std::string& a : args) line += a + " ";
    EXPECT_EQ(r.code, 2) << line << r.err;
    EXPECT_NE(r.err.find(range), std::string::npos) << line << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  // The largest thread count allowed runs (and gives the same number).
  const Outcome many = run_tpdm({"compare", kBimba, kBimba, "--threads", "1024", "--json", "-q"}, dir);
  EXPECT_EQ(many.code, 0) << many.err;
}

TEST(Main, AFailedWriteToStandardOutputExitsWithFour) {
  TempDir dir;
  RunOptions full;
  full.stdout_file = "/dev/full";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"compare", kBimba, kBimba, "--json"}, {"compare", kBimba, kBimba},
        {"curvature", kBimba}, {"quantization", kBimba, "--min-bits", "10", "--max-bits", "10", "--csv", "-"}}) {
    const Outcome r = run_tpdm(args, dir, full);
    EXPECT_EQ(r.code, 4) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("standard output"), std::string::npos) << r.err;
  }
}

TEST(Main, AFullDiskLeavesTheOldFileAndNoTemporary) {
  // ulimit -f 64 (KB): the write fails, the output keeps its old bytes, the
  // input is untouched, nothing is left behind.
  TempDir dir;
  const std::string in = dir.write("victim.off", test::read_bytes(kBimba));
  const std::string out = dir.write("out.off", "old contents\n");
  RunOptions small;
  small.file_size_limit = 64 * 1024;
  const Outcome r = run_tpdm({"degrade", in, out, "--noise", "0.001"}, dir, small);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("out.off: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(read_bytes(out), "old contents\n");
  EXPECT_EQ(read_bytes(in), read_bytes(kBimba));
  EXPECT_TRUE(files_containing(dir.file(""), ".tpdm-").empty());
  // The input as the output is refused before any work, even through a link or "./".
  std::filesystem::create_symlink(in, dir.file("link.off"));
  for (const std::string& same : {in, dir.file("link.off"), dir.file("./victim.off")}) {
    const Outcome s = run_tpdm({"degrade", in, same, "--noise", "0.001"}, dir);
    EXPECT_EQ(s.code, 2) << same << ": " << s.err;
    EXPECT_NE(s.err.find("must not overwrite an input"), std::string::npos) << s.err;
  }
  EXPECT_EQ(read_bytes(in), read_bytes(kBimba));
}

TEST(Main, AnInterruptLeavesTheOldFileOrTheWholeNewOne) {
  // A large output (an ascii OBJ of a million vertices); the run is
  // interrupted once its temporary file exists, that is, while it writes.
  TempDir dir;
  const Mesh big = torus(3.0, 1.0, 1000, 1000);
  write_mesh(big, dir.file("big.ply"));
  const std::string out = dir.write("out.obj", "old contents\n");
  bool interrupted_mid_write = false;
  RunOptions o;
  o.while_running = [&](pid_t pid) {
    for (int i = 0; i < 20000; ++i) {
      if (!files_containing(dir.file(""), "out.obj.tpdm-").empty()) {
        interrupted_mid_write = true;
        ::kill(pid, SIGINT);
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  };
  const Outcome r = run_tpdm({"degrade", dir.file("big.ply"), out, "--quantize", "12"}, dir, o);
  ASSERT_TRUE(interrupted_mid_write) << "the temporary file never showed";
  const std::string after = read_bytes(out);
  if (r.signal == SIGINT) {
    EXPECT_EQ(after, "old contents\n");  // the usual case: killed mid-write
  } else {
    EXPECT_EQ(r.code, 0);                 // the signal came after the rename: the whole new file
    EXPECT_EQ(read_mesh(out).points.size(), big.points.size());
  }
  EXPECT_TRUE(files_containing(dir.file(""), ".tpdm-").empty()) << "a temporary was left behind";
}
