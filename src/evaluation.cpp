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
#include <limits>

#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/psychometric.hpp"

namespace tpdm {

namespace {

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

Manifest read_manifest(const std::string& path) { return manifest_from(read_pair_table(path, {"model", "mos"}), path); }

Manifest manifest_from(const PairTable& t, const std::string& path) {
  Manifest m;
  m.extra_columns = t.extra_columns;
  const auto at = [&](const char* name) {
    return static_cast<std::size_t>(std::find(t.extra_columns.begin(), t.extra_columns.end(), name) - t.extra_columns.begin());
  };
  const std::size_t model = at("model"), mos = at("mos");
  if (mos == t.extra_columns.size()) throw Error(ErrorCode::bad_input, path + ": no column 'mos'");
  for (const PairRow& p : t.rows) {
    ManifestRow r;
    r.pair = p;
    if (model < p.extra.size()) r.model = p.extra[model];
    const std::string& text = p.extra[mos];
    try {
      std::size_t used = 0;
      r.mos = std::stod(text, &used);
      if (used != text.size() || !std::isfinite(r.mos)) throw std::invalid_argument("mos");
    } catch (const std::exception&) {
      throw_input_error(path, p.line, "mos is not a number: '" + text.substr(0, 40) + "'");
    }
    m.rows.push_back(std::move(r));
  }
  return m;
}

std::map<MetricKind, double> evaluated_values(const PairResult& r, const std::vector<MetricKind>& metrics) {
  std::map<MetricKind, double> v;
  if (!r.error.empty()) return v;
  if (wants(metrics, MetricKind::tpdm) && r.tpdm) v[MetricKind::tpdm] = r.tpdm->tpdm;
  if (wants(metrics, MetricKind::msdm2) && r.msdm2) v[MetricKind::msdm2] = r.msdm2->msdm2;
  if (wants(metrics, MetricKind::fmpd) && r.fmpd) v[MetricKind::fmpd] = r.fmpd->fmpd;
  if (r.distances) {
    if (wants(metrics, MetricKind::hausdorff)) v[MetricKind::hausdorff] = r.distances->hausdorff / r.distances->diagonal;
    if (wants(metrics, MetricKind::rms)) v[MetricKind::rms] = r.distances->mrms / r.distances->diagonal;
  }
  return v;
}

const char* evaluated_column(MetricKind m) {
  switch (m) {
    case MetricKind::tpdm: return "tpdm";
    case MetricKind::hausdorff: return "hausdorff_relative";
    case MetricKind::rms: return "mrms_relative";
    case MetricKind::msdm2: return "msdm2";
    case MetricKind::fmpd: return "fmpd";
  }
  return "";
}

const char* evaluated_label(MetricKind m) {
  switch (m) {
    case MetricKind::tpdm: return "TPDM";
    case MetricKind::hausdorff: return "Hausdorff / diagonal";
    case MetricKind::rms: return "MRMS / diagonal";
    case MetricKind::msdm2: return "MSDM2";
    case MetricKind::fmpd: return "FMPD";
  }
  return "";
}

std::vector<EvaluatedRow> evaluate_manifest(const Manifest& manifest, const PairOptions& options, const PairRun& run) {
  std::vector<PairRow> pairs;
  for (const ManifestRow& r : manifest.rows) pairs.push_back(r.pair);
  std::vector<PairResult> results = run_pairs(pairs, options, run);
  std::vector<EvaluatedRow> out(manifest.rows.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].row = manifest.rows[i];
    out[i].value = evaluated_values(results[i], options.metrics);
    out[i].result = std::move(results[i]);
  }
  return out;
}

CorrelationTable correlation_table(const std::vector<EvaluatedRow>& rows, const std::vector<MetricKind>& metrics,
                                   FitMode fit, Overall overall, const CompareOptions& mo) {
  CorrelationTable t;
  t.metrics = metrics;
  std::vector<const EvaluatedRow*> good;
  for (const EvaluatedRow& r : rows) {
    if (!r.result.error.empty()) {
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
    } else if (fit != FitMode::none && x.size() >= 2 && hi > lo) {
      // Start from the probit regression, then Levenberg-Marquardt (a fit
      // needs two rows and a MOS that varies; else the correlations are undefined).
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
      // The mean over the models where each correlation is defined (NaN when none is).
      Correlation c;
      std::size_t np = 0, ns = 0;
      for (std::size_t k = 0; k < t.models.size(); ++k) {
        const Correlation& m = t.cells[k][mi];
        if (!std::isnan(m.plcc)) c.plcc += m.plcc, ++np;
        if (!std::isnan(m.srocc)) c.srocc += m.srocc, ++ns;
        c.n += m.n;
      }
      c.plcc = np ? c.plcc / static_cast<double>(np) : std::numeric_limits<double>::quiet_NaN();
      c.srocc = ns ? c.srocc / static_cast<double>(ns) : std::numeric_limits<double>::quiet_NaN();
      t.overall[mi] = c;
    }
  }
  return t;
}

}  // namespace tpdm
