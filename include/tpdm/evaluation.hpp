// `tpdm eval`: metrics over a subjective database and their correlation with
// the mean opinion scores, in the layout of the paper's Tables 2 to 5.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tpdm/batch.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/metrics.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/validation.hpp"

namespace tpdm {

// One row of a manifest: a pair table (batch.hpp) with the columns
// `model` and `mos` besides reference and distorted; paths are resolved
// against the manifest's folder.
struct ManifestRow {
  PairRow pair;  // pair.extra holds every other column, model and mos included
  std::string model;
  double mos = 0;
};
struct Manifest {
  std::vector<std::string> extra_columns;  // names of pair.extra's columns
  std::vector<ManifestRow> rows;
};

// Throws tpdm::Error (bad_input) with the manifest's file and line.
Manifest read_manifest(const std::string& path);
Manifest manifest_from(const PairTable& table, const std::string& name);  // mos read (and model, "" if absent)

struct EvaluatedRow {
  ManifestRow row;
  PairResult result;                   // what the pair gave, or its error (reported, skipped)
  std::map<MetricKind, double> value;  // TPDM; Hausdorff and MRMS relative to the reference's diagonal
};

// Evaluates every row (run_pairs: each reference read and prepared once).
std::vector<EvaluatedRow> evaluate_manifest(const Manifest& manifest, const PairOptions& options,
                                            const PairRun& run = {});

// The value eval correlates for a metric of a finished pair: TPDM, or the
// Hausdorff distance and the MRMS relative to the reference's diagonal.
std::map<MetricKind, double> evaluated_values(const PairResult& result, const std::vector<MetricKind>& metrics);

// That value's column in the rows of tpdm batch and tpdm eval ("tpdm",
// "hausdorff_relative", "mrms_relative"), and its label in words.
const char* evaluated_column(MetricKind m);
const char* evaluated_label(MetricKind m);

enum class FitMode { fitted, paper, none };
enum class Overall { pooled, per_model_average };

struct Correlation {
  double plcc = 0, srocc = 0;  // in [-1, 1]; NaN where undefined (fewer than 2 rows, a constant column)
  std::size_t n = 0;
};

struct CorrelationTable {
  std::vector<std::string> models;  // in order of first appearance
  std::vector<MetricKind> metrics;
  std::vector<std::vector<Correlation>> cells;  // [model][metric]
  std::vector<Correlation> overall;             // [metric]
  std::vector<std::optional<PsychometricFit>> fits;  // [metric], when fitted
  std::size_t skipped = 0;
};

// PLCC on the values after the psychometric function (fitted on all rows,
// the paper's constants for TPDM with FitMode::paper, or raw values with
// FitMode::none), against the MOS normalised to [0, 1] by its range; SROCC
// on the raw values. Overall: all rows pooled, or the mean over models.
CorrelationTable correlation_table(const std::vector<EvaluatedRow>& rows, const std::vector<MetricKind>& metrics,
                                   FitMode fit, Overall overall, const CompareOptions& metric_options = {});

}  // namespace tpdm
