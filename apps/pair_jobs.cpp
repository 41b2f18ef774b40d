#include "pair_jobs.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tpdm/error.hpp"
#include "tpdm/records.hpp"
#include "tpdm/report.hpp"

namespace tpdm::app {

namespace {

using json = nlohmann::ordered_json;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

// The first line of a journal: what the rows were computed with.
std::string journal_header(const RowsJob& job) {
  json h = {{"journal", "tpdm"},
            {"version", std::string(version())},
            {"columns", pair_columns(job.extra_columns, job.options.metrics)},
            {"options", json::parse(compare_json(PairResult{}, job.options, 0, -1))["options"]}};
  return dump(h);
}

// Appends lines to the journal, each flushed to disk before the next row.
class Journal {
 public:
  Journal(const std::string& path, const std::string& header, bool append) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
    if (fd_ < 0) throw Error(ErrorCode::output, path + ": cannot write the journal: " + std::strerror(errno));
    if (!append) line(header);
  }
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  void line(const std::string& text) {
    const std::string l = text + "\n";
    if (::write(fd_, l.data(), l.size()) != static_cast<ssize_t>(l.size()) || ::fdatasync(fd_) != 0)
      throw Error(ErrorCode::output, path_ + ": cannot write the journal: " + std::strerror(errno));
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace

std::vector<RowRecord> run_rows(const RowsJob& job, const Context& ctx) {
  const std::size_t n = job.rows.size();
  std::vector<RowRecord> records(n);
  std::vector<char> done(n, 0);
  const std::string header = journal_header(job);
  bool append = false;
  if (!job.journal.empty() && job.resume) {
    std::ifstream in(job.journal);
    std::string line;
    if (in && std::getline(in, line)) {
      if (line != header)
        usage_error("--resume: " + job.journal + " was made with other columns or options; run without --resume");
      append = true;
      std::size_t restored = 0;
      while (std::getline(in, line)) {
        json e;
        try {
          e = json::parse(line);
        } catch (const std::exception&) {
          continue;  // a line cut by the interruption
        }
        const std::size_t i = e.value("row", std::size_t{0});
        if (i >= n || e.value("reference", "") != job.rows[i].reference || e.value("distorted", "") != job.rows[i].distorted)
          continue;
        records[i] = {e.value("csv", ""), e.value("json", ""), e.value("ok", false)};
        done[i] = 1;
        ++restored;
      }
      if (!ctx.quiet) std::fprintf(stderr, "tpdm %s: resuming: %zu of %zu rows done already\n", ctx.command.c_str(), restored, n);
    }
  }
  std::unique_ptr<Journal> journal;
  if (!job.journal.empty()) journal = std::make_unique<Journal>(job.journal, header, append);
  Progress progress(ctx);
  PairRun run;
  run.skip = [&](std::size_t i) { return done[i] != 0; };
  run.progress = [&](std::size_t i, std::size_t total, const PairRow& row) { progress.item(i, total, row.distorted); };
  run.done = [&](std::size_t i, const PairResult& r, const Mesh*, const Mesh*) {
    records[i] = {pair_csv_row(job.rows[i], r, job.options.metrics),
                  pair_json_line(job.rows[i], job.extra_columns, r, job.options.metrics), r.error.empty()};
    // Each message with the table's line of its row.
    const std::string where = job.table + ":" + std::to_string(job.rows[i].line) + ": ";
    if (!r.error.empty()) {
      progress.clear();
      std::fprintf(stderr, "tpdm: warning: %srow skipped: %s\n", where.c_str(), r.error.c_str());
    } else {
      if (!r.warnings.empty()) progress.clear();
      for (const std::string& w : r.warnings) warn(ctx, where + w);
    }
    if (journal) {
      std::string csv = records[i].csv, js = records[i].json;
      if (!csv.empty() && csv.back() == '\n') csv.pop_back();
      if (!js.empty() && js.back() == '\n') js.pop_back();
      journal->line(dump({{"row", i}, {"reference", job.rows[i].reference}, {"distorted", job.rows[i].distorted},
                          {"ok", records[i].ok}, {"csv", csv + "\n"}, {"json", js + "\n"}}));
    }
  };
  run_pairs(job.rows, job.options, run);
  return records;
}

std::vector<EvaluatedRow> evaluated_rows(const Manifest& manifest, const std::vector<RowRecord>& records,
                                         const std::vector<MetricKind>& metrics) {
  std::vector<EvaluatedRow> rows(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    rows[i].row = manifest.rows[i];
    const json j = json::parse(records[i].json);
    if (!records[i].ok) {
      rows[i].result.error = j.value("error", std::string("failed"));
      continue;
    }
    for (MetricKind m : metrics) rows[i].value[m] = j[evaluated_column(m)].get<double>();
  }
  return rows;
}

std::string rows_report(const RowsJob& job, const std::vector<RowRecord>& records, const CorrelationTable* table) {
  TableReport r;
  r.title = job.table;
  r.columns = pair_columns(job.extra_columns, job.options.metrics);
  for (const RowRecord& rec : records) r.rows.push_back(rec.json);
  const auto has = [&](const char* c) {
    return std::find(job.extra_columns.begin(), job.extra_columns.end(), c) != job.extra_columns.end();
  };
  if (has("model")) r.model_column = "model";
  if (table && has("mos")) {
    r.mos_column = "mos";
    for (std::size_t mi = 0; mi < table->metrics.size(); ++mi) {
      const MetricKind m = table->metrics[mi];
      r.scatters.push_back({evaluated_column(m), evaluated_label(m), table->fits[mi], table->overall[mi].plcc,
                            table->overall[mi].srocc});
    }
  }
  return table_report_html(r);
}

}  // namespace tpdm::app
