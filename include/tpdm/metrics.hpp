// The metrics tpdm computes, by name: --metrics of the command, metrics= of
// the Python module, the columns of tpdm batch and tpdm eval.
#pragma once

#include <string>
#include <vector>

namespace tpdm {

enum class MetricKind {
  tpdm,       // this paper's metric (eq. 6)
  hausdorff,  // symmetric Hausdorff distance (Metro)
  rms,        // RMS distance; eval uses the MRMS (the larger one-sided RMS, the paper's)
  msdm2,      // Lavoue 2011, as MEPP2 computes it (msdm2.hpp)
  fmpd,       // Wang, Torkhani and Montanvert 2012, as the authors' MATLAB code (fmpd.hpp)
};

const char* metric_name(MetricKind m);
std::vector<std::string> metric_names();  // every name, in the order above

// "tpdm,msdm2,fmpd,hausdorff,rms" (any subset, in any order; "hd" for hausdorff);
// throws tpdm::Error (usage) on an unknown name, with a suggestion.
std::vector<MetricKind> parse_metrics(const std::string& list);

inline bool wants(const std::vector<MetricKind>& metrics, MetricKind m) {
  for (MetricKind x : metrics)
    if (x == m) return true;
  return false;
}

}  // namespace tpdm
