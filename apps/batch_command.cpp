// tpdm batch PAIRS.csv: many pairs, each reference prepared once, one row each.
#include <algorithm>
#include <optional>

#include "commands.hpp"
#include "pair_jobs.hpp"
#include "tpdm/output.hpp"
#include "tpdm/records.hpp"

namespace tpdm::app {

namespace {

struct BatchArgs {
  std::string table;
  std::string csv, jsonl, report;
  std::string metrics = "tpdm";
  bool resume = false;
  SamplingOptions sampling;
  CompareOptions options;
  Msdm2Options msdm2;
  FmpdOptions fmpd;
};

int run_batch(const BatchArgs& a, const Context& ctx) {
  std::string csv = a.csv;
  if (csv.empty() && a.jsonl.empty() && a.report.empty()) csv = "-";
  if (a.report == "-") usage_error("--report -: give the page a file name");
  check_outputs({{"--csv", csv}, {"--jsonl", a.jsonl}, {"--report", a.report}}, {a.table});
  const std::string file = csv != "-" && !csv.empty() ? csv : a.jsonl != "-" ? a.jsonl : "";
  if (a.resume && file.empty()) usage_error("--resume needs an output file (--csv FILE or --jsonl FILE)");
  RowsJob job;
  job.table = a.table;
  const PairTable table = read_pair_table(a.table);
  job.rows = table.rows;
  // A report with a mos column plots each metric against it: read it first.
  std::optional<Manifest> manifest;
  if (!a.report.empty() && std::find(table.extra_columns.begin(), table.extra_columns.end(), "mos") != table.extra_columns.end())
    manifest = manifest_from(table, a.table);
  job.extra_columns = table.extra_columns;
  job.options.metrics = parse_metrics(a.metrics);
  job.options.compare = a.options;
  job.options.sampling = a.sampling;
  job.options.msdm2 = a.msdm2;
  job.options.fmpd = a.fmpd;
  job.options.read = ctx.read_options();
  validate(job.options.compare);
  if (!file.empty()) job.journal = file + ".partial";
  job.resume = a.resume;
  const std::vector<RowRecord> records = run_rows(job, ctx);
  std::size_t failed = 0;
  std::string out_csv = pair_csv_header(job.extra_columns, job.options.metrics), out_json;
  for (const RowRecord& r : records) {
    out_csv += r.csv;
    out_json += r.json;
    failed += !r.ok;
  }
  if (!csv.empty()) emit(csv, out_csv);
  if (!a.jsonl.empty()) emit(a.jsonl, out_json);
  if (!a.report.empty()) {
    // With a mos column, each metric against it (pooled, fitted), as tpdm eval.
    std::optional<CorrelationTable> t;
    if (manifest)
      t = correlation_table(evaluated_rows(*manifest, records, job.options.metrics), job.options.metrics, FitMode::fitted,
                            Overall::pooled, job.options.compare);
    write_file_atomic(a.report, rows_report(job, records, t ? &*t : nullptr));
  }
  if (!job.journal.empty()) std::remove(job.journal.c_str());
  if (!ctx.quiet)
    std::fprintf(stderr, "tpdm batch: %zu rows, %zu computed, %zu failed\n", records.size(), records.size() - failed, failed);
  return failed ? kBadInput : kOk;
}

}  // namespace

Runner add_batch(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* b = app.add_subcommand("batch", "many pairs from a CSV table (reference,distorted,...): one row each");
  b->add_option("PAIRS", a->table, "CSV with columns reference,distorted (others are carried through; paths relative to it)")
      ->required();
  b->add_option("--csv", a->csv, "write the rows as CSV (- for standard output, the default)");
  b->add_option("--jsonl", a->jsonl, "write the rows as JSON lines (- for standard output)");
  b->add_option("--report", a->report,
                 "write a self-contained HTML page of the rows, sortable (with a mos column: each metric against it)");
  b->add_flag("--resume", a->resume, "skip the rows that an interrupted run wrote to OUT.partial");
  b->add_option("--metrics", a->metrics, "any of tpdm,msdm2,fmpd,hausdorff,rms")->capture_default_str();
  b->add_option("--samples-per-face", a->sampling.samples_per_face, "Hausdorff/RMS: points per triangle, 0 to 1000")
      ->check(int_range(0, 1000))->capture_default_str();
  add_metric_options(b, a->options);
  add_msdm2_fmpd_options(b, a->msdm2, a->fmpd);
  return [a, &ctx] { return run_batch(*a, ctx); };
}

}  // namespace tpdm::app
