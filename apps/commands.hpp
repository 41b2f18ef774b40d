// The sub-commands of the `tpdm` program: thin layers over the library.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tpdm/applications.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/evaluation.hpp"

namespace tpdm::app {

struct Common {
  int threads = 0;
  bool quiet = false;
};

struct CompareArgs {
  std::string reference, distorted;
  std::string metrics = "tpdm";
  SamplingOptions sampling;
  bool json = false;
  std::string map;
  std::vector<double> map_range;  // empty or {lo, hi}
  CompareOptions options;
};

struct CurvatureArgs {
  std::string mesh;
  std::string csv;  // empty: standard output
  CompareOptions options;  // radius ratio, box and border compensation are used
};

struct DemoArgs {
  std::string mesh;     // empty: the Bimba model shipped with tpdm
  std::string out_dir;  // empty: write nothing
  double amplitude = 0.0025;
  bool json = false;
};

int run_compare(const CompareArgs& args, const Common& common);
int run_curvature(const CurvatureArgs& args, const Common& common);
int run_demo(const DemoArgs& args, const Common& common);

// Prints the read report's warnings on stderr unless quiet.
void print_warnings(const std::vector<std::string>& warnings, const Common& common);

}  // namespace tpdm::app

namespace tpdm::app {

struct DegradeArgs {
  std::string input, output;
  std::vector<DistortionStep> steps;  // in the order given
  bool ascii = false;
};

struct QuantizationArgs {
  std::string mesh;
  QuantizationOptions options;
  std::string csv;   // path, or "-" for stdout
  bool json = false;
};

struct CalibrateArgs {
  std::string reference;
  CalibrationOptions options;
  std::string out;
  bool json = false;
};

int run_degrade(const DegradeArgs& args, const Common& common);
int run_quantization(const QuantizationArgs& args, const Common& common);
int run_calibrate(const CalibrateArgs& args, const Common& common);

}  // namespace tpdm::app

namespace tpdm::app {

struct EvalArgs {
  std::string manifest;
  std::string metrics = "tpdm";
  FitMode fit = FitMode::fitted;
  Overall overall = Overall::pooled;
  std::string csv;
  bool json = false;
  CompareOptions options;
  SamplingOptions sampling;
};

int run_eval(const EvalArgs& args, const Common& common);

}  // namespace tpdm::app
