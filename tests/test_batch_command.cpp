// tpdm batch (apps/batch_command.cpp, apps/pair_jobs.cpp).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "command_runner.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;
using namespace tpdm::test;
using json = nlohmann::json;

namespace {

// The JSON lines of a text.
std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

void write_noisy(const TempDir& dir, const std::vector<int>& ks) {
  const Mesh ref = read_mesh(kBimba);
  write_mesh(ref, dir.file("ref.ply"));
  for (int k : ks) {
    NoiseOptions o;
    o.amplitude = 0.001 * k;
    write_mesh(add_noise(ref, o), dir.file("noisy_" + std::to_string(k) + ".ply"));
  }
}

}  // namespace

TEST(BatchCommand, RowsInTheTablesOrderWithItsColumnsAndTheirErrors) {
  TempDir dir;
  write_noisy(dir, {1, 2});
  // A BOM, quoted fields (a comma inside one), relative paths, a missing file.
  const std::string table = dir.write("pairs.csv",
                                      "\xEF\xBB\xBFreference,distorted,codec\r\n"
                                      "ref.ply,noisy_1.ply,\"q, 10 bits\"\r\n"
                                      "ref.ply,missing.ply,x\r\n"
                                      "ref.ply,noisy_2.ply,\"say \"\"hi\"\"\"\r\n");
  const Outcome r = run_tpdm({"batch", table, "--jsonl", "-", "--metrics", "tpdm,hausdorff"}, dir);
  EXPECT_EQ(r.code, 3) << r.err;  // a row failed; the others are there
  const std::vector<json> rows = json_lines(r.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0]["codec"], "q, 10 bits");
  EXPECT_EQ(rows[2]["codec"], "say \"hi\"");
  EXPECT_TRUE(rows[1]["tpdm"].is_null());
  EXPECT_NE(rows[1]["error"].get<std::string>().find("missing.ply"), std::string::npos);
  EXPECT_NE(r.err.find("pairs.csv:3: row skipped"), std::string::npos) << r.err;
  for (std::size_t i : {0u, 2u}) {
    EXPECT_TRUE(rows[i]["error"].is_null());
    const Outcome one = run_tpdm({"compare", "--json", "--metrics", "tpdm,hausdorff", dir.file("ref.ply"),
                                  rows[i]["distorted"].get<std::string>()}, dir);
    const json j = json::parse(one.out);
    EXPECT_EQ(rows[i]["tpdm"], j["tpdm"]);
    EXPECT_EQ(rows[i]["hausdorff"], j["distances"]["hausdorff"]);
  }
  EXPECT_LT(rows[0]["tpdm"].get<double>(), rows[2]["tpdm"].get<double>());
}

TEST(BatchCommand, EachRowsWarningsInItsRowAndOnStandardErrorWithItsLine) {
  TempDir dir;
  write_noisy(dir, {1});
  // The reference moved far away, with a vertex that no face uses: two warnings.
  Mesh moved = read_mesh(kBimba);
  const BoundingBox box = bounding_box(moved);
  for (Vec3& p : moved.points) p += 100 * (box.max - box.min);
  moved.points.push_back(moved.points[0]);
  write_mesh(moved, dir.file("moved.ply"));
  const std::string table = dir.write("pairs.csv", "reference,distorted\nref.ply,noisy_1.ply\nref.ply,moved.ply\n");
  const Outcome r = run_tpdm({"batch", table, "--jsonl", "-"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<json> rows = json_lines(r.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0]["warnings"].empty()) << rows[0];
  const std::vector<std::string> w = rows[1]["warnings"].get<std::vector<std::string>>();
  ASSERT_EQ(w.size(), 2u) << rows[1];
  EXPECT_NE(w[0].find("do not look aligned"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("moved.ply: ignoring 1 vertex that no face uses"), std::string::npos) << w[1];
  for (const std::string& x : w) EXPECT_NE(r.err.find("tpdm: warning: " + table + ":3: " + x + "\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(table + ":2: "), std::string::npos) << r.err;
  // In CSV, one field: the warnings separated by " | ".
  const Outcome csv = run_tpdm({"batch", table, "--csv", "-"}, dir);
  ASSERT_EQ(csv.code, 0) << csv.err;
  const std::string header = csv.out.substr(0, csv.out.find('\n'));
  EXPECT_EQ(header.substr(header.size() - 15), ",error,warnings") << header;
  EXPECT_NE(csv.out.find(",\"" + w[0] + " | " + w[1] + "\"\n"), std::string::npos) << csv.out;
}

TEST(BatchCommand, AnInterruptedRunResumesWhereItStopped) {
  // The third row's distorted file is a pipe that nobody writes: the run
  // blocks there and is interrupted. The output is not written (atomic), the
  // journal holds the two rows done; --resume computes only the third.
  TempDir dir;
  write_noisy(dir, {1, 2, 3});
  std::filesystem::rename(dir.file("noisy_3.ply"), dir.file("real_3.ply"));
  ASSERT_EQ(::mkfifo(dir.file("noisy_3.ply").c_str(), 0600), 0);
  const std::string table = dir.write("pairs.csv",
                                      "reference,distorted\nref.ply,noisy_1.ply\nref.ply,noisy_2.ply\nref.ply,noisy_3.ply\n");
  const std::string out = dir.file("out.csv"), journal = out + ".partial";
  RunOptions o;
  o.while_running = [&](pid_t pid) {
    for (int i = 0; i < 40000; ++i) {
      std::ifstream in(journal);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (std::count(text.begin(), text.end(), '\n') >= 3) break;  // header + two rows
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::kill(pid, SIGTERM);
  };
  const Outcome stopped = run_tpdm({"batch", table, "--csv", out}, dir, o);
  EXPECT_EQ(stopped.signal, SIGTERM) << stopped.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  ASSERT_TRUE(std::filesystem::exists(journal));
  std::filesystem::remove(dir.file("noisy_3.ply"));
  std::filesystem::rename(dir.file("real_3.ply"), dir.file("noisy_3.ply"));
  const Outcome resumed = run_tpdm({"batch", table, "--csv", out, "--resume", "--progress"}, dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: 2 of 3 rows done already"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("[1/1] "), std::string::npos) << "one row run: " << resumed.err;
  EXPECT_FALSE(std::filesystem::exists(journal));
  // The same rows as a run that was never interrupted (but for the seconds).
  const Outcome fresh = run_tpdm({"batch", table, "--csv", "-"}, dir);
  auto without_seconds = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string out, line;
    std::size_t at = 0;  // the seconds' column (no field here holds a comma)
    for (bool header = true; std::getline(in, line); header = false) {
      std::vector<std::string> f;
      std::istringstream l(line);
      for (std::string x; std::getline(l, x, ',');) f.push_back(x);
      if (header) at = std::find(f.begin(), f.end(), "seconds") - f.begin();
      if (at < f.size()) f.erase(f.begin() + at);
      for (const std::string& x : f) out += x + ",";
      out += "\n";
    }
    return out;
  };
  EXPECT_EQ(without_seconds(read_bytes(out)), without_seconds(fresh.out));
}
