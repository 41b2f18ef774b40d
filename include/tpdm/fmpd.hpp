// FMPD, the Fast Mesh Perceptual Distance (Wang, Torkhani and Montanvert
// 2012, "A fast roughness-based approach to the assessment of 3D mesh visual
// quality"), as the authors' MATLAB code computes it (docs/metrics.md, FMPD):
// each mesh's local roughness is the Laplacian of its Gaussian curvature,
// modulated by a power model of visual masking and pooled over the surface
// into a global roughness; FMPD is the scaled difference of the two. It needs
// no common connectivity.
#pragma once

#include <vector>

#include "tpdm/adjacency.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm {

struct FmpdOptions {
  double cot_min = 0.001;           // cotangent weights cot(angle)/2 clamped to [cot_min, cot_max]
  double cot_max = 1000;
  double exponent = 0.15;           // a: the power model r^a (masking)
  double slope = 0.5;               // b: slope of the model above its turning point
  double floor = 0.0005;            // epsilon: least roughness, and least turning point
  double ceiling = 0.2;             // the greatest roughness is max(ceiling, ceiling_factor x the smaller mean)
  double ceiling_factor = 5.0;
  double scale = 8.0;               // c: FMPD = min(1, c |R1 - R2|)
};

// Throws tpdm::Error (usage) naming an option out of its range.
void validate(const FmpdOptions& options);

// One mesh's roughness before the two meshes are compared.
struct FmpdRoughness {
  std::vector<double> gaussian;  // angle deficit 2 pi - angles (pi on the border), per vertex
  std::vector<double> local;     // |Laplacian of |K|| over the Laplacian's diagonal, per vertex (0 unused)
  std::vector<double> mass;      // lumped mass: a third of the incident triangles' areas
  double area = 0;               // the surface's area (sum of the masses)
  double mean = 0;               // mean local roughness, weighted by mass
};

// Linear and parallel; the same for any thread count.
FmpdRoughness fmpd_roughness(const Mesh& mesh, const FmpdOptions& options = {});
// The same with the mesh's connectivity built already (build_adjacency).
FmpdRoughness fmpd_roughness(const Mesh& mesh, const Adjacency& adjacency, const FmpdOptions& options = {});

struct FmpdResult {
  double fmpd = 0;                      // min(1, c |R1 - R2|), in [0, 1]
  double unclamped = 0;                 // c |R1 - R2| (strong distortions pass 1)
  double global_reference = 0;          // R1: modulated roughness pooled over the reference
  double global_distorted = 0;          // R2
  double mean_reference = 0;            // mean local roughness before modulation
  double mean_distorted = 0;
  double turning_point = 0;             // the model's threshold, max(smaller mean, floor)
  double greatest = 0;                  // the clamp's upper end
  std::vector<double> local_reference;  // local roughness per vertex (the maps)
  std::vector<double> local_distorted;
};

FmpdResult fmpd(const Mesh& reference, const Mesh& distorted, const FmpdOptions& options = {});

// From the two roughnesses (e.g. a reference's, computed once).
FmpdResult fmpd(const FmpdRoughness& reference, const FmpdRoughness& distorted, const FmpdOptions& options = {});

// The power model of one local roughness, given the clamp's ends and the turning point.
double fmpd_modulate(double roughness, double least, double greatest, double turning_point, const FmpdOptions& options);

}  // namespace tpdm
