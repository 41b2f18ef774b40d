// Results as text: the JSON of `tpdm compare --json` and the rows of tpdm
// batch and tpdm eval (CSV and JSON lines). The command and the Python
// module both write through these, so that they agree field for field.
// File names and messages that are not valid UTF-8 are written with U+FFFD
// in place of the bad bytes (a finished run is never lost to its formatting).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tpdm/batch.hpp"
#include "tpdm/version.hpp"

namespace tpdm {

// The JSON object of one comparison (README, "JSON fields"); `extra` is a
// JSON object as text whose fields are added (e.g. {"map": "m.ply"}), or "".
std::string compare_json(const PairResult& result, const PairOptions& options, int threads, int indent = 2,
                         std::string_view extra = "");

// The columns of a batch row: reference, distorted, the table's other
// columns, then per metric asked: tpdm, score, ltpdm_p95, ltpdm_max |
// msdm2, msdm2_reverse, msdm2_symmetric | fmpd, fmpd_unclamped | hausdorff,
// hausdorff_relative | rms, mrms, rms_relative, mrms_relative; then
// reference_vertices, distorted_vertices, seconds, error, warnings.
std::vector<std::string> pair_columns(const std::vector<std::string>& extra_columns,
                                      const std::vector<MetricKind>& metrics);
std::string pair_csv_header(const std::vector<std::string>& extra_columns, const std::vector<MetricKind>& metrics);
// One CSV line (with its "\n"): numbers in the shortest form that reads back
// to the same double, an empty field for a value not computed (a failed row).
std::string pair_csv_row(const PairRow& row, const PairResult& result, const std::vector<MetricKind>& metrics);
// The same as one JSON object on one line (with its "\n"); "line" is added,
// a failed row has "error" and null values; "warnings" is a list (in CSV,
// one field, the warnings separated by " | ").
std::string pair_json_line(const PairRow& row, const std::vector<std::string>& extra_columns, const PairResult& result,
                           const std::vector<MetricKind>& metrics);

// JSON text of any value made by these functions, re-indented (for arrays of records).
std::string json_array(const std::vector<std::string>& objects, int indent = 2);

}  // namespace tpdm
