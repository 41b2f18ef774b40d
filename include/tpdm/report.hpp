// Self-contained HTML reports (docs/choices.md, "Reports"): one file that
// opens with no network. The page of one comparison has an interactive 3D
// view of both meshes (WebGL, cameras synchronised, the reference coloured
// by its map), the numbers of `tpdm compare --json`, a histogram of the map
// and the psychometric curve of eq. 7; the page of many rows (tpdm eval,
// tpdm batch) has the sortable table and each metric against the MOS with
// its fitted curve (the paper's Fig. 6). The page's code is tpdm's own
// (src/report/), inlined; the same input gives the same bytes.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tpdm/colormap.hpp"
#include "tpdm/mesh.hpp"
#include "tpdm/validation.hpp"

namespace tpdm {

struct PairReportOptions {
  // Each mesh above this many triangles is simplified for display only (its
  // vertices keep their exact values; the numbers, histogram and range come
  // from the whole mesh, and the page says so). 0: never. At 500k a 1M-vertex
  // pair's page is 25 MB (docs/choices.md, "Reports").
  std::size_t display_triangles = 500000;
  Colormap colormap = Colormap::perceptual;
  std::optional<double> lo, hi;      // the range slider's first ends (default: 0 and the maximum)
  std::string title;                 // the page's heading ("": the two file names)
  std::string value_name = "LTPDM";  // what `values` are
};

// Throws tpdm::Error (usage) naming an option out of its range.
void validate(const PairReportOptions& options);

// The page of one comparison. `values` has one value per reference vertex
// (the map); `result_json` is the comparison's JSON (records.hpp's
// compare_json), whose numbers the page shows as they are (eq. 7's curve
// with its options' score_a and score_b).
std::string pair_report_html(const Mesh& reference, const Mesh& distorted, std::span<const double> values,
                             std::string_view result_json, const PairReportOptions& options = {});

// One metric's scatter against the MOS.
struct ReportScatter {
  std::string column;                  // the rows' field plotted (e.g. "tpdm", "hausdorff_relative")
  std::string label;                   // axis label
  std::optional<PsychometricFit> fit;  // the curve MOS = lo + (hi - lo) Phi(a + b x), lo and hi the MOS range
  double plcc = 0, srocc = 0;          // shown beside it (NaN: undefined)
};

struct TableReport {
  std::string title;
  std::vector<std::string> columns;  // in the table's order
  std::vector<std::string> rows;     // one JSON object per row (records.hpp's pair_json_line)
  std::string mos_column;            // "": no scatter
  std::string model_column;          // points coloured by it ("": one colour)
  std::vector<ReportScatter> scatters;
};

// The page of many rows.
std::string table_report_html(const TableReport& report);

}  // namespace tpdm
