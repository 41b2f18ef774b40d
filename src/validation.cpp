// Psychometric fitting (eq. 7) and correlations (Section 4.1).
#include "tpdm/validation.hpp"

#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>
#include <numeric>

#include "tpdm/error.hpp"
#include "tpdm/psychometric.hpp"

namespace tpdm {

namespace {

struct Residuals : Eigen::DenseFunctor<double> {
  std::span<const double> x, y;
  Residuals(std::span<const double> xs, std::span<const double> ys)
      : Eigen::DenseFunctor<double>(2, static_cast<int>(xs.size())), x(xs), y(ys) {}
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
    for (std::size_t i = 0; i < x.size(); ++i) f[static_cast<Eigen::Index>(i)] = normal_cdf(p[0] + p[1] * x[i]) - y[i];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& j) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double z = p[0] + p[1] * x[i];
      const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi);
      j(static_cast<Eigen::Index>(i), 0) = pdf;
      j(static_cast<Eigen::Index>(i), 1) = pdf * x[i];
    }
    return 0;
  }
};

}  // namespace

PsychometricFit fit_psychometric(std::span<const double> x, std::span<const double> y, double a0, double b0) {
  if (x.size() != y.size() || x.size() < 2) throw Error(ErrorCode::usage, "psychometric fit needs at least 2 pairs");
  Residuals f(x, y);
  Eigen::LevenbergMarquardt<Residuals> lm(f);
  lm.setMaxfev(2000);
  Eigen::VectorXd p(2);
  p << a0, b0;
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(p);
  PsychometricFit fit;
  fit.a = p[0];
  fit.b = p[1];
  Eigen::VectorXd r(static_cast<Eigen::Index>(x.size()));
  f(p, r);
  fit.residual = std::sqrt(r.squaredNorm() / static_cast<double>(x.size()));
  fit.converged = status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters &&
                  status != Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation && std::isfinite(fit.residual);
  return fit;
}

double pearson(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> average_ranks(std::span<const double> x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> rank(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;  // average of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = r;
    i = j + 1;
  }
  return rank;
}

double spearman(std::span<const double> x, std::span<const double> y) {
  const std::vector<double> rx = average_ranks(x), ry = average_ranks(y);
  return pearson(rx, ry);
}

}  // namespace tpdm
