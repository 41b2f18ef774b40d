// `tpdm eval`: database evaluation and the correlation tables of Section 4.1.
#include "tpdm/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>

#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/psychometric.hpp"

namespace tpdm {

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  const auto e = s.find_last_not_of(" \t\r\"");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(trim(item));
  return out;
}

// Inverse of the normal CDF by bisection (only for starting points).
double normal_quantile(double p) {
  double lo = -10, hi = 10;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<ManifestRow> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_input_error(path, 0, "cannot open manifest");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::vector<ManifestRow> rows;
  std::string line;
  std::size_t number = 0;
  std::vector<int> column(4, -1);
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> f = split_csv(line);
    if (!header) {
      const char* names[4] = {"model", "reference", "distorted", "mos"};
      for (std::size_t i = 0; i < f.size(); ++i)
        for (int k = 0; k < 4; ++k)
          if (f[i] == names[k]) column[k] = static_cast<int>(i);
      for (int k = 0; k < 4; ++k)
        if (column[k] < 0) throw_input_error(path, number, std::string("manifest header lacks column '") + names[k] + "'");
      header = true;
      continue;
    }
    const int needed = *std::max_element(column.begin(), column.end());
    if (static_cast<int>(f.size()) <= needed)
      throw_input_error(path, number, "expected " + std::to_string(needed + 1) + " columns, found " + std::to_string(f.size()));
    ManifestRow r;
    r.model = f[column[0]];
    auto resolve = [&](const std::string& p) {
      const std::filesystem::path q(p);
      return (q.is_absolute() ? q : base / q).lexically_normal().string();
    };
    r.reference = resolve(f[column[1]]);
    r.distorted = resolve(f[column[2]]);
    try {
      std::size_t used = 0;
      r.mos = std::stod(f[column[3]], &used);
      if (used != f[column[3]].size() || !std::isfinite(r.mos)) throw std::invalid_argument("mos");
    } catch (const std::exception&) {
      throw_input_error(path, number, "mos is not a number: '" + f[column[3]] + "'");
    }
    r.line = number;
    rows.push_back(r);
  }
  if (!header) throw_input_error(path, 0, "empty manifest: no header 'model,reference,distorted,mos'");
  if (rows.empty()) throw_input_error(path, 0, "empty manifest: no rows");
  return rows;
}

const char* metric_name(MetricKind m) {
  switch (m) {
    case MetricKind::tpdm: return "tpdm";
    case MetricKind::hausdorff: return "hausdorff";
    case MetricKind::rms: return "rms";
  }
  return "?";
}

std::vector<MetricKind> parse_metrics(const std::string& list) {
  std::vector<MetricKind> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    item = trim(item);
    MetricKind m;
    if (item == "tpdm") m = MetricKind::tpdm;
    else if (item == "hausdorff" || item == "hd") m = MetricKind::hausdorff;
    else if (item == "rms") m = MetricKind::rms;
    else throw Error(ErrorCode::usage, "unknown metric '" + item + "' (expected tpdm, hausdorff, rms)");
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  if (out.empty()) throw Error(ErrorCode::usage, "no metric given");
  return out;
}

std::vector<EvaluatedRow> evaluate_manifest(const std::vector<ManifestRow>& rows, const EvaluationOptions& o,
                                            const std::function<void(std::size_t, std::size_t, const ManifestRow&)>& progress) {
  // Rows are taken grouped by reference (in order of first appearance), so
  // that each reference is read and prepared (curvature, roughness, Sec. 4.1)
  // once and only one is held at a time; the results keep the manifest's order.
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < rows.size(); ++i) first.emplace(rows[i].reference, i);
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return first[rows[x].reference] < first[rows[y].reference];
  });
  const bool tpdm = std::find(o.metrics.begin(), o.metrics.end(), MetricKind::tpdm) != o.metrics.end();
  const bool geometric = std::find(o.metrics.begin(), o.metrics.end(), MetricKind::hausdorff) != o.metrics.end() ||
                         std::find(o.metrics.begin(), o.metrics.end(), MetricKind::rms) != o.metrics.end();
  std::string current;
  std::unique_ptr<const Mesh> ref;
  std::unique_ptr<const PreparedReference> prepared;
  std::vector<EvaluatedRow> out(rows.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const ManifestRow& row = rows[order[k]];
    if (progress) progress(k, rows.size(), row);
    EvaluatedRow& e = out[order[k]];
    e.row = row;
    try {
      if (!ref || current != row.reference) {
        prepared.reset();
        ref.reset();
        current = row.reference;
        ref = std::make_unique<const Mesh>(read_mesh(row.reference));
      }
      if (tpdm && !prepared) prepared = std::make_unique<const PreparedReference>(*ref, o.metric);
      const Mesh dist = read_mesh(row.distorted);
      if (tpdm) e.value[MetricKind::tpdm] = compare(*prepared, dist).tpdm;
      if (geometric) {
        const SurfaceDistance d = surface_distance(*ref, dist, o.sampling);
        e.value[MetricKind::hausdorff] = d.hausdorff / d.diagonal;
        e.value[MetricKind::rms] = d.mrms / d.diagonal;
      }
    } catch (const Error& err) {
      e.error = err.what();
      e.value.clear();
    }
  }
  return out;
}

CorrelationTable correlation_table(const std::vector<EvaluatedRow>& rows, const std::vector<MetricKind>& metrics,
                                   FitMode fit, Overall overall, const CompareOptions& mo) {
  CorrelationTable t;
  t.metrics = metrics;
  std::vector<const EvaluatedRow*> good;
  for (const EvaluatedRow& r : rows) {
    if (!r.error.empty()) {
      ++t.skipped;
      continue;
    }
    good.push_back(&r);
    if (std::find(t.models.begin(), t.models.end(), r.row.model) == t.models.end()) t.models.push_back(r.row.model);
  }
  t.cells.assign(t.models.size(), std::vector<Correlation>(metrics.size()));
  t.overall.assign(metrics.size(), {});
  t.fits.assign(metrics.size(), std::nullopt);
  if (good.empty()) return t;
  // MOS normalised to [0, 1] by its range, for the fit.
  double lo = good[0]->row.mos, hi = lo;
  for (const EvaluatedRow* r : good) {
    lo = std::min(lo, r->row.mos);
    hi = std::max(hi, r->row.mos);
  }
  std::vector<double> y;
  for (const EvaluatedRow* r : good) y.push_back(hi > lo ? (r->row.mos - lo) / (hi - lo) : 0.5);

  for (std::size_t mi = 0; mi < metrics.size(); ++mi) {
    const MetricKind m = metrics[mi];
    std::vector<double> x, fitted;
    for (const EvaluatedRow* r : good) x.push_back(r->value.at(m));
    fitted = x;
    if (fit == FitMode::paper && m == MetricKind::tpdm) {
      for (double& v : fitted) v = psychometric_score(v, mo.score_a, mo.score_b);
    } else if (fit != FitMode::none) {
      // Start from the probit regression, then Levenberg-Marquardt.
      std::vector<double> z;
      for (double v : y) z.push_back(normal_quantile(std::clamp(v, 0.02, 0.98)));
      double mx = 0, mz = 0, sxz = 0, sxx = 0;
      for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], mz += z[i];
      mx /= static_cast<double>(x.size());
      mz /= static_cast<double>(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) sxz += (x[i] - mx) * (z[i] - mz), sxx += (x[i] - mx) * (x[i] - mx);
      const double b0 = sxx > 0 ? sxz / sxx : 1.0, a0 = mz - b0 * mx;
      const PsychometricFit f = fit_psychometric(x, y, a0, b0);
      t.fits[mi] = f;
      for (double& v : fitted) v = normal_cdf(f.a + f.b * v);
    }
    auto correlate = [&](const std::string* model) {
      std::vector<double> fx, rx, my;
      for (std::size_t i = 0; i < good.size(); ++i)
        if (!model || good[i]->row.model == *model) {
          fx.push_back(fitted[i]);
          rx.push_back(x[i]);
          my.push_back(good[i]->row.mos);
        }
      return Correlation{pearson(fx, my), spearman(rx, my), fx.size()};
    };
    for (std::size_t k = 0; k < t.models.size(); ++k) t.cells[k][mi] = correlate(&t.models[k]);
    if (overall == Overall::pooled) {
      t.overall[mi] = correlate(nullptr);
    } else {
      Correlation c;
      for (std::size_t k = 0; k < t.models.size(); ++k) {
        c.plcc += t.cells[k][mi].plcc / static_cast<double>(t.models.size());
        c.srocc += t.cells[k][mi].srocc / static_cast<double>(t.models.size());
        c.n += t.cells[k][mi].n;
      }
      t.overall[mi] = c;
    }
  }
  return t;
}

}  // namespace tpdm
