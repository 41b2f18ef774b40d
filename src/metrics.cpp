#include "tpdm/metrics.hpp"

#include <algorithm>
#include <sstream>

#include "tpdm/error.hpp"

namespace tpdm {

namespace {
constexpr MetricKind kAll[] = {MetricKind::tpdm, MetricKind::msdm2, MetricKind::fmpd, MetricKind::hausdorff,
                               MetricKind::rms};
}

const char* metric_name(MetricKind m) {
  switch (m) {
    case MetricKind::tpdm: return "tpdm";
    case MetricKind::hausdorff: return "hausdorff";
    case MetricKind::rms: return "rms";
    case MetricKind::msdm2: return "msdm2";
    case MetricKind::fmpd: return "fmpd";
  }
  return "?";
}

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (MetricKind m : kAll) names.emplace_back(metric_name(m));
  return names;
}

std::vector<MetricKind> parse_metrics(const std::string& list) {
  std::vector<MetricKind> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    const std::string name = item == "hd" ? "hausdorff" : item;
    const auto* m = std::find_if(std::begin(kAll), std::end(kAll), [&](MetricKind k) { return name == metric_name(k); });
    if (m == std::end(kAll)) {
      std::string names;
      for (MetricKind k : kAll) names += std::string(names.empty() ? "" : ", ") + metric_name(k);
      throw Error(ErrorCode::usage, "unknown metric '" + item + "'" + did_you_mean(item, metric_names()) +
                                        " (expected " + names + ")");
    }
    if (!wants(out, *m)) out.push_back(*m);
  }
  if (out.empty()) throw Error(ErrorCode::usage, "no metric given");
  return out;
}

}  // namespace tpdm
