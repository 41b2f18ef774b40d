// Section 4.2: quantization level selection and calibration by bisection.
#include "tpdm/applications.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "tpdm/error.hpp"
#include "tpdm/psychometric.hpp"

namespace tpdm {

namespace {
std::string format_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}
}  // namespace

QuantizationStudy quantization_study(const Mesh& mesh, const QuantizationOptions& o) {
  if (o.min_bits < 1 || o.max_bits > 40 || o.min_bits > o.max_bits)
    throw Error(ErrorCode::usage, "invalid option: need 1 <= min bits <= max bits <= 40");
  QuantizationStudy study;
  for (int q = o.min_bits; q <= o.max_bits; ++q) {
    if (o.progress) o.progress(q, q - o.min_bits, o.max_bits - o.min_bits + 1);
    const Mesh quantized = quantize(mesh, q, o.grid);
    const CompareResult r = compare(mesh, quantized, o.metric);
    QuantizationRow row;
    row.bits = q;
    row.tpdm = r.tpdm;
    row.score = r.score;
    row.ltpdm_p95 = r.ltpdm_p95;
    row.local_score = psychometric_score(r.ltpdm_p95, o.metric.score_a, o.metric.score_b);
    row.rms_displacement = rms_displacement(mesh, quantized);
    study.rows.push_back(row);
    const double local = o.local_scale == LocalScale::fitted ? row.local_score : row.ltpdm_p95;
    if (!study.global_choice && row.score <= o.tau) study.global_choice = q;
    if (!study.local_choice && local <= o.local_tau) study.local_choice = q;
  }
  return study;
}

CalibrationResult calibrate(const Mesh& reference, const CalibrationOptions& o) {
  if (!(o.target_score > 0 && o.target_score < 1)) throw Error(ErrorCode::usage, "invalid option: target score must be in (0, 1)");
  if (!(o.tolerance > 0 && o.tolerance < 0.5)) throw Error(ErrorCode::usage, "invalid option: tolerance must be in (0, 0.5)");
  validate(o.metric);
  const double identity = psychometric_score(0.0, o.metric.score_a, o.metric.score_b);
  if (o.target_score <= identity + o.tolerance)
    throw Error(ErrorCode::usage, "target score " + format_number(o.target_score) +
                                      " cannot be reached: identical meshes already score " + format_number(identity) +
                                      " (Phi(a), eq. 7), within the tolerance " + format_number(o.tolerance));
  CalibrationResult best;
  double best_gap = std::numeric_limits<double>::infinity();
  // Strength s in [lo, hi]; score increases with s after this mapping.
  double lo = 0, hi = 0;  // set by the switch below
  bool integer = false;
  const char* what = "";
  DistortionStep step = o.base;
  switch (o.distortion) {
    case CalibratedDistortion::noise: step.kind = DistortionStep::Kind::noise; lo = 0; hi = 0.05; what = "noise (amplitude 0.05)"; break;
    case CalibratedDistortion::taubin: step.kind = DistortionStep::Kind::taubin; lo = 0; hi = 200; integer = true; what = "smoothing (200 Taubin iterations)"; break;
    case CalibratedDistortion::quantize: step.kind = DistortionStep::Kind::quantize; lo = -24; hi = -2; integer = true; what = "quantization (2 bits)"; break;
    case CalibratedDistortion::simplify: step.kind = DistortionStep::Kind::simplify; lo = -1; hi = -0.01; what = "simplification (1% of the triangles)"; break;
  }
  auto evaluate = [&](double s) {
    switch (o.distortion) {
      case CalibratedDistortion::noise: step.noise.amplitude = s; break;
      case CalibratedDistortion::taubin: step.taubin.iterations = static_cast<int>(s); break;
      case CalibratedDistortion::quantize: step.bits = static_cast<int>(-s); break;
      case CalibratedDistortion::simplify: step.ratio = -s; break;
    }
    Mesh m = apply(reference, step);
    const CompareResult r = compare(reference, m, o.metric);
    ++best.evaluations;
    const double strength = o.distortion == CalibratedDistortion::quantize || o.distortion == CalibratedDistortion::simplify ? -s : s;
    if (o.progress) o.progress(best.evaluations, strength, r.score);
    const double gap = std::abs(r.score - o.target_score);
    if (gap < best_gap) {
      best_gap = gap;
      best.strength = strength;
      best.score = r.score;
      best.tpdm = r.tpdm;
      best.mesh = std::move(m);
    }
    return r.score;
  };
  // The strongest distortion first: a target above it is out of reach.
  const double strongest = evaluate(hi);
  if (strongest < o.target_score - o.tolerance)
    throw Error(ErrorCode::usage, "target score " + format_number(o.target_score) + " cannot be reached: the strongest " +
                                      what + " scores " + format_number(strongest));
  for (int it = 0; it < o.max_iterations && best_gap > o.tolerance; ++it) {
    if (integer && hi - lo <= 1) {
      evaluate(lo);
      break;  // hi was evaluated already
    }
    const double mid = integer ? std::floor(0.5 * (lo + hi)) : 0.5 * (lo + hi);
    if (evaluate(mid) < o.target_score) lo = mid;
    else hi = mid;
  }
  best.reached = best_gap <= o.tolerance;
  return best;
}

}  // namespace tpdm
