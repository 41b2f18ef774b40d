// tpdm eval MANIFEST.csv: metrics over a subjective database, correlated with
// its mean opinion scores in the layout of the paper's Tables 2 to 5.
#include <cmath>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pair_jobs.hpp"
#include "tpdm/evaluation.hpp"
#include "tpdm/output.hpp"
#include "tpdm/records.hpp"

namespace tpdm::app {

namespace {

using json = nlohmann::ordered_json;

struct EvalArgs {
  std::string manifest;
  std::string metrics = "tpdm";
  std::string fit = "fitted", overall = "pooled";
  std::string csv, report;
  bool json = false, resume = false;
  CompareOptions options;
  Msdm2Options msdm2;
  FmpdOptions fmpd;
  SamplingOptions sampling;
};

// NaN (undefined) as null in JSON.
json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

int run_eval(const EvalArgs& a, const Context& ctx) {
  if (a.json && a.csv == "-") usage_error("--json and --csv - both print to standard output: give --csv a file");
  if (a.report == "-") usage_error("--report -: give the page a file name");
  check_outputs({{"--csv", a.csv}, {"--report", a.report}}, {a.manifest});
  if (a.resume && (a.csv.empty() || a.csv == "-")) usage_error("--resume needs --csv FILE (its journal is FILE.partial)");
  const Manifest manifest = read_manifest(a.manifest);
  RowsJob job;
  job.table = a.manifest;
  for (const ManifestRow& r : manifest.rows) job.rows.push_back(r.pair);
  job.extra_columns = manifest.extra_columns;
  job.options.metrics = parse_metrics(a.metrics);
  job.options.compare = a.options;
  job.options.sampling = a.sampling;
  job.options.msdm2 = a.msdm2;
  job.options.fmpd = a.fmpd;
  job.options.read = ctx.read_options();
  validate(job.options.compare);
  if (!a.csv.empty() && a.csv != "-") job.journal = a.csv + ".partial";
  job.resume = a.resume;
  const std::vector<RowRecord> records = run_rows(job, ctx);

  const std::vector<EvaluatedRow> rows = evaluated_rows(manifest, records, job.options.metrics);
  const FitMode fit = a.fit == "paper" ? FitMode::paper : a.fit == "none" ? FitMode::none : FitMode::fitted;
  const Overall overall = a.overall == "per-model-average" ? Overall::per_model_average : Overall::pooled;
  const CorrelationTable t = correlation_table(rows, job.options.metrics, fit, overall, a.options);
  const std::size_t evaluated = rows.size() - t.skipped;
  if (!a.csv.empty()) {
    std::string out = pair_csv_header(job.extra_columns, job.options.metrics);
    for (const RowRecord& r : records) out += r.csv;
    emit(a.csv, out);
  }
  if (!a.report.empty()) write_file_atomic(a.report, rows_report(job, records, &t));
  if (!job.journal.empty()) std::remove(job.journal.c_str());
  if (evaluated == 0) throw Error(ErrorCode::bad_input, a.manifest + ": no row could be evaluated (each is reported above)");
  if (a.json) {
    json jrows = json::array();
    for (const RowRecord& r : records) jrows.push_back(json::parse(r.json));
    auto cell = [](const Correlation& c) { return json{{"plcc", number_or_null(c.plcc)}, {"srocc", number_or_null(c.srocc)}, {"n", c.n}}; };
    json table = json::object();
    for (std::size_t k = 0; k < t.models.size(); ++k)
      for (std::size_t mi = 0; mi < t.metrics.size(); ++mi) table[t.models[k]][metric_name(t.metrics[mi])] = cell(t.cells[k][mi]);
    for (std::size_t mi = 0; mi < t.metrics.size(); ++mi) table["all models"][metric_name(t.metrics[mi])] = cell(t.overall[mi]);
    json fits = json::object();
    for (std::size_t mi = 0; mi < t.metrics.size(); ++mi)
      if (t.fits[mi]) fits[metric_name(t.metrics[mi])] = {{"a", t.fits[mi]->a}, {"b", t.fits[mi]->b}, {"residual", t.fits[mi]->residual}};
    json j = {{"version", std::string(version())}, {"manifest", a.manifest}, {"rows", jrows}, {"table", table},
              {"fits", fits}, {"skipped", t.skipped}, {"evaluated", evaluated}};
    emit("-", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    return kOk;
  }
  if (a.csv == "-") return kOk;
  std::printf("%-16s %5s", "model", "n");
  for (MetricKind m : t.metrics) std::printf(" | %9s r_p    r_s", metric_name(m));
  std::printf("\n");
  auto percent = [](double x) {
    char b[16];
    if (std::isnan(x)) std::snprintf(b, sizeof b, "%5s", "undef");
    else std::snprintf(b, sizeof b, "%5.1f", 100 * x);
    return std::string(b);
  };
  auto line = [&](const std::string& name, const std::vector<Correlation>& cells) {
    std::printf("%-16s %5zu", name.c_str(), cells.empty() ? std::size_t{0} : cells[0].n);
    for (const Correlation& c : cells) std::printf(" | %9s %s  %s", "", percent(c.plcc).c_str(), percent(c.srocc).c_str());
    std::printf("\n");
  };
  for (std::size_t k = 0; k < t.models.size(); ++k) line(t.models[k], t.cells[k]);
  line(overall == Overall::pooled ? "all models" : "all (per model)", t.overall);
  for (std::size_t mi = 0; mi < t.metrics.size(); ++mi)
    if (t.fits[mi])
      std::printf("fit %s: a = %.4g, b = %.4g, residual %.4g\n", metric_name(t.metrics[mi]), t.fits[mi]->a, t.fits[mi]->b,
                  t.fits[mi]->residual);
  std::printf("%zu row%s evaluated, %zu skipped\n", evaluated, evaluated == 1 ? "" : "s", t.skipped);
  if (std::any_of(t.overall.begin(), t.overall.end(), [](const Correlation& c) { return std::isnan(c.plcc) || std::isnan(c.srocc); }))
    std::printf("undef: the correlation is undefined (fewer than 2 rows, or a constant column)\n");
  return kOk;
}

}  // namespace

Runner add_eval(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* e = app.add_subcommand("eval", "correlation of metrics with subjective scores over a manifest (Tables 2 to 5)");
  e->add_option("MANIFEST", a->manifest, "CSV with columns model,reference,distorted,mos (paths relative to it)")->required();
  e->add_option("--metrics", a->metrics, "any of tpdm,msdm2,fmpd,hausdorff,rms")->capture_default_str();
  e->add_option("--fit", a->fit, "fitted (per database), paper (a = -1.14, b = 11.47 for TPDM) or none")
      ->check(CLI::IsMember({"fitted", "paper", "none"}))->capture_default_str();
  e->add_option("--overall", a->overall, "pooled over all rows, or per-model-average")
      ->check(CLI::IsMember({"pooled", "per-model-average"}))->capture_default_str();
  e->add_option("--csv", a->csv, "write the per-row values as CSV (- for standard output)");
  e->add_option("--report", a->report, "write a self-contained HTML page: the rows, sortable, and each metric against the MOS");
  e->add_flag("--json", a->json, "print the rows and the table as JSON");
  e->add_flag("--resume", a->resume, "skip the rows that an interrupted run wrote to the --csv file's .partial journal");
  e->add_option("--samples-per-face", a->sampling.samples_per_face, "Hausdorff/RMS: points per triangle, 0 to 1000")
      ->check(int_range(0, 1000))->capture_default_str();
  add_metric_options(e, a->options);
  add_msdm2_fmpd_options(e, a->msdm2, a->fmpd);
  return [a, &ctx] { return run_eval(*a, ctx); };
}

}  // namespace tpdm::app
