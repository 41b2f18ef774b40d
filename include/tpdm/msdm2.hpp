// MSDM2, the multiscale Mesh Structural Distortion Measure (Lavoue 2011, "A
// multiscale metric for 3D mesh visual quality assessment"), as its authors'
// platform MEPP2 computes it (docs/metrics.md, MSDM2): each vertex of one mesh
// is matched to its closest point on the other; the curvature of both (a
// normal-cycle tensor over a ball) is compared through local means, spreads
// and covariances over a Gaussian neighbourhood at three scales; the local
// values are pooled by a Minkowski mean of exponent 3. Values are in [0, 1).
#pragma once

#include <string>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm {

struct Msdm2Options {
  int scales = 3;                     // the scales' count
  double radius_first = 0.002;        // curvature radius of scale i: (first + i step) x the box's largest side
  double radius_step = 0.001;
  double neighbourhood_factor = 5;    // statistics over a ball of this many curvature radii
  double structure_weight = 0.5;      // local = (f1 + f2 + w f3) / (2 + w)
  double pooling_exponent = 3;        // global = (mean of local^p)^(1/p)
  // MEPP2 weights the three curvatures of the matched triangle by the areas
  // of the triangles that its sides make with the unprojected vertex; true
  // uses the closest point's barycentric coordinates instead.
  bool barycentric = false;
  // false: MEPP2's direction alone, in half the time (Msdm2Result's reverse
  // and symmetric are then NaN, local_reverse empty).
  bool both_directions = true;
};

// Throws tpdm::Error (usage) naming an option out of its range.
void validate(const Msdm2Options& options);

// One direction: the vertices of `sampled` carry the values, matched onto `target`.
struct Msdm2Direction {
  double msdm2 = 0;                // pooled over the sampled mesh's used vertices
  std::vector<double> local;       // per vertex of the sampled mesh (0 where unused)
  double largest_side = 0;         // of the sampled mesh's bounding box: the radii's unit
  std::vector<std::string> warnings;  // neighbourhoods that hold most of the sampled mesh (not local)
};

Msdm2Direction msdm2_direction(const Mesh& sampled, const Mesh& target, const Msdm2Options& options = {});

struct Msdm2Result {
  double msdm2 = 0;               // MEPP2's direction: the distorted mesh's vertices matched onto the reference
  double reverse = 0;             // the reference's vertices matched onto the distorted mesh
  double symmetric = 0;           // the mean of the two
  std::vector<double> local;          // per distorted vertex (MEPP2's map)
  std::vector<double> local_reverse;  // per reference vertex
  std::vector<std::string> warnings;  // neighbourhoods that hold most of a mesh (not local)
};

// Both directions, or MEPP2's alone (options.both_directions); each mesh's
// curvatures are computed once when the two boxes have the same largest
// side. Parallel; the same for any thread count.
Msdm2Result msdm2(const Mesh& reference, const Mesh& distorted, const Msdm2Options& options = {});

}  // namespace tpdm
