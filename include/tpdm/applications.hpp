// The two applications of the paper (Section 4.2): choosing the coarsest
// coordinate quantization that stays invisible (Fig. 9, 10), and fixing the
// perceptual distortion of an algorithm before comparing it with another
// (Fig. 8).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "tpdm/compare.hpp"
#include "tpdm/distortion.hpp"

namespace tpdm {

struct QuantizationRow {
  int bits = 0;
  double tpdm = 0, score = 0, ltpdm_p95 = 0;
  double local_score = 0;       // Phi(a + b * ltpdm_p95), the percentile on the fitted scale
  double rms_displacement = 0;  // RMS distance moved by the vertices
};

enum class LocalScale { fitted, raw };

struct QuantizationStudy {
  std::vector<QuantizationRow> rows;
  std::optional<int> global_choice;  // smallest Q with score <= tau
  std::optional<int> local_choice;   // smallest Q with the local value <= local_tau
};

struct QuantizationOptions {
  int min_bits = 6, max_bits = 16;
  double tau = 0.40;        // on the global score (fitted scale)
  double local_tau = 0.40;  // on the 95th percentile of LTPDM, on `local_scale`
  LocalScale local_scale = LocalScale::fitted;
  QuantizeGrid grid = QuantizeGrid::per_axis;
  CompareOptions metric;
  // Called before each level (its bits, its index from 0, the count); may be empty.
  std::function<void(int bits, int index, int count)> progress;
};

// Throws tpdm::Error (usage) unless 1 <= min_bits <= max_bits <= 40.
QuantizationStudy quantization_study(const Mesh& mesh, const QuantizationOptions& options);

enum class CalibratedDistortion { noise, taubin, quantize, simplify };

struct CalibrationOptions {
  CalibratedDistortion distortion = CalibratedDistortion::noise;
  double target_score = 0.5;
  double tolerance = 0.01;   // |score - target| accepted
  int max_iterations = 40;
  DistortionStep base;       // the other parameters (direction, region, seed, grid, ...)
  CompareOptions metric;
  // Called after each evaluation (its number from 1, the strength, its score); may be empty.
  std::function<void(int evaluation, double strength, double score)> progress;
};

struct CalibrationResult {
  double strength = 0;  // noise amplitude, Taubin iterations, bits, or kept ratio
  double score = 0, tpdm = 0;
  bool reached = false;  // within the tolerance (integer strengths may not get there)
  int evaluations = 0;
  Mesh mesh;
};

// Bisection on the strength of the distortion, whose score grows
// monotonically with it (noise amplitude, Taubin iterations) or with its
// inverse (bits, kept ratio). Before the bisection, a target that no
// strength can reach is a usage error that says so: at or below the score of
// identical meshes, Phi(a), or above the score of the strongest distortion
// in range (evaluated first).
CalibrationResult calibrate(const Mesh& reference, const CalibrationOptions& options);

}  // namespace tpdm
