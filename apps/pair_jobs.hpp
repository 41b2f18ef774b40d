// The rows of tpdm batch and tpdm eval: run them (batch.hpp), report each
// failed row with its line and go on, and with an output file keep a journal
// FILE.partial of the rows done, so that --resume goes on where an interrupted
// run stopped. The final outputs are written at the end, atomically: an
// interrupted run leaves the old output (or none) and the journal.
#pragma once

#include "cli.hpp"
#include "tpdm/evaluation.hpp"

namespace tpdm::app {

// One row as the outputs write it.
struct RowRecord {
  std::string csv;   // its CSV line (pair_csv_row)
  std::string json;  // its JSON line (pair_json_line)
  bool ok = false;   // computed (else "error" says why)
};

struct RowsJob {
  std::string table;                      // the file the rows come from, for messages
  std::vector<PairRow> rows;
  std::vector<std::string> extra_columns;
  PairOptions options;
  std::string journal;                    // empty: none
  bool resume = false;
};

// Every row's record, in the rows' order.
std::vector<RowRecord> run_rows(const RowsJob& job, const Context& ctx);

// The values tpdm eval correlates, read back from the records (so the same
// numbers as the outputs); a failed row keeps its error.
std::vector<EvaluatedRow> evaluated_rows(const Manifest& manifest, const std::vector<RowRecord>& records,
                                         const std::vector<MetricKind>& metrics);

// The page of --report (report.hpp's table_report_html): the rows, and with a
// correlation table (a MOS column) each metric's scatter with its curve.
std::string rows_report(const RowsJob& job, const std::vector<RowRecord>& records, const CorrelationTable* table);

}  // namespace tpdm::app
