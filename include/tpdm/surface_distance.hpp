// Classical geometric distances between two surfaces, as Metro and MESH
// compute them: points sampled on one surface, their distances to the other
// surface, and the maximum (Hausdorff) and root mean square (RMS) of those.
// The paper's baselines (Tables 2 to 5, Fig. 8).
#pragma once

#include <cstdint>
#include <vector>

#include "tpdm/matching.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

struct SamplingOptions {
  int samples_per_face = 10;  // area-uniform points inside every triangle, besides the vertices
  std::uint64_t seed = 1;
};

// A point sample of a surface and the weight (area) each point stands for.
struct SurfaceSample {
  std::vector<Vec3> points;
  std::vector<double> weights;
};

// The referenced vertices, then samples_per_face points uniform in each
// triangle (reproducible for a seed). Each face point weighs area / k; the
// vertices weigh nothing when face points exist (they only enter the
// maximum), and their vertex area otherwise.
SurfaceSample sample_surface(const Mesh& mesh, const SamplingOptions& options);

struct OneSidedDistance {
  double hausdorff = 0;  // max over the samples of the distance to the other surface
  double rms = 0;        // sqrt of the weighted mean of the squared distances
  double mean = 0;       // weighted mean distance
  double weight = 0;     // the samples' total weight (the area sampled)
  std::size_t samples = 0;
};

OneSidedDistance one_sided_distance(const SurfaceSample& from, const SurfaceIndex& to);

struct SurfaceDistance {
  OneSidedDistance ab, ba;  // from a to b, from b to a
  double hausdorff = 0;     // max(ab, ba)
  double rms = 0;           // RMS over both samples together
  double mrms = 0;          // max(ab.rms, ba.rms), the paper's MRMS
  double diagonal = 0;      // bounding-box diagonal of a, for relative values
};

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SamplingOptions& options = {});

// The distance of every vertex of `from` to the surface `to` (0 for the
// vertices no triangle uses): the per-vertex map of the Hausdorff distance,
// as Metro's -c colours it.
std::vector<double> vertex_distances(const Mesh& from, const Mesh& to);

}  // namespace tpdm
