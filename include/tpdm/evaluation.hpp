// `tpdm eval`: metrics over a subjective database and their correlation with
// the mean opinion scores, in the layout of the paper's Tables 2 to 5.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tpdm/compare.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/validation.hpp"

namespace tpdm {

// One row of a manifest `model,reference,distorted,mos`; paths are resolved
// against the manifest's folder.
struct ManifestRow {
  std::string model, reference, distorted;
  double mos = 0;
  std::size_t line = 0;
};

// Throws tpdm::Error (bad_input) with the manifest's file and line.
std::vector<ManifestRow> read_manifest(const std::string& path);

enum class MetricKind { tpdm, hausdorff, rms };
const char* metric_name(MetricKind m);
// "tpdm,hausdorff,rms" (any subset); throws tpdm::Error (usage) on an unknown name.
std::vector<MetricKind> parse_metrics(const std::string& list);

struct EvaluatedRow {
  ManifestRow row;
  std::string error;                 // non-empty: the row could not be evaluated (reported, skipped)
  std::map<MetricKind, double> value;  // TPDM; Hausdorff and MRMS relative to the reference's diagonal
};

struct EvaluationOptions {
  std::vector<MetricKind> metrics{MetricKind::tpdm};
  CompareOptions metric;             // TPDM's options
  SamplingOptions sampling;   // Hausdorff and RMS sampling
};

// Evaluates every row (each comparison uses all threads); a reference shared
// by several rows is read once. `progress` (may be empty) gets i, n, row.
std::vector<EvaluatedRow> evaluate_manifest(
    const std::vector<ManifestRow>& rows, const EvaluationOptions& options,
    const std::function<void(std::size_t, std::size_t, const ManifestRow&)>& progress = {});

enum class FitMode { fitted, paper, none };
enum class Overall { pooled, per_model_average };

struct Correlation {
  double plcc = 0, srocc = 0;  // in [-1, 1]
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
