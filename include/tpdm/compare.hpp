// TPDM end to end (paper Section 3, Fig. 4): matching, curvature tensors,
// local tensor distance, roughness weighting, pooling, psychometric score.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

// Every constant of the paper, with the paper's value as default.
struct CompareOptions {
  double radius_ratio = 0.005;        // Sec. 3.2: ball radius / reference bounding-box diagonal
  BoxKind box = BoxKind::principal;   // which bounding box (project's choice: rotation-invariant)
  bool compensate_borders = true;     // eq. 1 at borders (project's choice, docs/choices.md)
  double epsilon_ratio = 0.05;        // eq. 3, 5: eps = ratio * mean (kmin+kmax)/2 of the reference
  double anisotropy_threshold = 0.5;  // eq. 5: rho below it -> RW_gamma = 1
  double weight_min = 0.1;            // eq. 4: RW in [weight_min, weight_max]
  double weight_max = 1.0;
  double low_percentile = 5;          // roughness mapped to weight_max (project's choice)
  double high_percentile = 95;        // roughness mapped to weight_min (project's choice)
  double minkowski_p = 2.5;           // eq. 6
  double score_a = -1.14;             // eq. 7
  double score_b = 11.47;             // eq. 7
  bool fix_components = true;         // Sec. 4.1: median fill of misprojected vertices
  double local_percentile = 95;       // Sec. 4.2: percentile of LTPDM reported as ltpdm_p95
  bool weld = false;                  // merge coincident vertices of both meshes first (Metro's -L)
  bool details = false;               // also keep the per-vertex LTD, weights and distances
  // Called as each stage starts (stage index from 0, of `count`); may be empty.
  std::function<void(const char* stage, int index, int count)> progress;
};

// Throws tpdm::Error (usage) naming the first option out of its range, with
// the range: radius_ratio in (0, 0.25], epsilon_ratio in [0, 100],
// anisotropy_threshold in [0, 1], 0 <= weight_min <= weight_max <= 1e6,
// 0 <= low_percentile < high_percentile <= 100, minkowski_p in [1, 100],
// |score_a|, |score_b| <= 1e6, local_percentile in [0, 100].
void validate(const CompareOptions& options);

struct StageSeconds {
  double adjacency = 0;
  double curvature_reference = 0;
  double curvature_distorted = 0;
  double roughness = 0;
  double matching = 0;
  double distance = 0;
  double components = 0;
  double pooling = 0;
};

struct CompareResult {
  double tpdm = 0;        // eq. 6
  double score = 0;       // eq. 7
  double ltpdm_p95 = 0;   // options.local_percentile of LTPDM over the reference vertices
  double ltpdm_max = 0;
  std::vector<double> ltpdm;  // per reference vertex (0 for unreferenced ones)
  double radius = 0;          // absolute ball radius of eq. 1
  double epsilon = 0;         // absolute eps of eq. 3 and 5
  double mean_ball_vertices = 0;   // average vertices per ball on the reference
  std::size_t misprojected = 0;    // vertices repaired by the component fix
  std::size_t welded_reference = 0, welded_distorted = 0;  // vertices merged by CompareOptions::weld
  // With CompareOptions::details, per reference vertex (0 for unreferenced ones):
  std::vector<double> ltd;         // eq. 2 before the weight: sum_k b_k LTD(v_i, v'_k)
  std::vector<double> rw_gamma;    // eq. 4's weights (their product weighs ltd into ltpdm)
  std::vector<double> rw_kappa;
  std::vector<double> distance;    // to the matched point of the distorted surface (Sec. 3.1)
  std::vector<std::string> warnings;
  StageSeconds seconds;
  double total_seconds = 0;
};

// Compares `distorted` against `reference`. Both meshes must be non-empty
// (read_mesh guarantees it). Warns when they do not look aligned. Its walks
// renumber a mesh whose vertices lie in no local order, each for itself;
// compare_pair (batch.hpp) renumbers the whole pair once, faster
// (docs/choices.md, "Vertex order").
// `distorted_index`, when given, is an index of `distorted`'s triangles built
// already (another metric's); it is used when the mesh needs no welding,
// cleaning or scaling, else one is built as without it. The same values.
CompareResult compare(const Mesh& reference, const Mesh& distorted, const CompareOptions& options = {},
                      const SurfaceIndex* distorted_index = nullptr);

// The reference's side of compare(), computed once for many distorted meshes
// (tpdm eval, tpdm batch): its connectivity, curvature (eq. 1), eps,
// roughness weights (Sec. 3.3) and the self-comparison of Sec. 4.1.
// compare(prepared, d) gives the same bits as compare(reference, d, options).
// It refers to `reference` (or to a copy), which must outlive it.
struct PreparedReference {
  explicit PreparedReference(const Mesh& reference, const CompareOptions& options = {});
  PreparedReference(const PreparedReference&) = delete;
  PreparedReference& operator=(const PreparedReference&) = delete;

  // The mesh the fields below belong to: the reference without its degenerate
  // triangles, scaled by 2^-scale_exponent when it is far from unit size.
  const Mesh& mesh() const { return *source_; }

  CompareOptions options;
  std::vector<std::string> warnings;
  int scale_exponent = 0;                   // lengths below are 2^-scale_exponent times the input's
  Adjacency adjacency;
  std::vector<std::uint8_t> used;           // referenced vertices
  CurvatureField field;
  double radius = 0, epsilon = 0, mean_ball_vertices = 0;
  std::vector<double> weight;               // eq. 4-5
  std::vector<double> rw_gamma, rw_kappa;   // its factors (kept with CompareOptions::details)
  std::vector<Index> weld_map;              // with CompareOptions::weld: input vertex -> mesh() vertex
  std::size_t welded = 0;                   // input vertices merged
  std::vector<std::uint8_t> misprojected;   // Sec. 4.1 (empty: not needed)
  std::vector<double> vertex_area;          // eq. 6
  StageSeconds seconds;                     // the reference's stages

 private:
  friend CompareResult compare(const Mesh&, const Mesh&, const CompareOptions&, const SurfaceIndex*);
  // A reference without degenerate triangles, within unit scale, and its connectivity.
  PreparedReference(const Mesh& clean_reference, Adjacency adjacency, const CompareOptions& options);
  void finish();
  Mesh welded_, scaled_, cleaned_;
  const Mesh* source_ = nullptr;
};

// CompareResult::seconds then holds only the distorted mesh's stages;
// `distorted_index` as above.
CompareResult compare(const PreparedReference& reference, const Mesh& distorted,
                      const SurfaceIndex* distorted_index = nullptr);

// Warning text when the two boxes are far apart or of very different size; empty otherwise.
std::string alignment_warning(const Mesh& reference, const Mesh& distorted);

}  // namespace tpdm
