// FMPD, stage 2: the power model of masking, the global roughness of each
// mesh and their distance (Wang et al. 2012, Section 4; the MATLAB code).
#include "tpdm/fmpd.hpp"

#include <algorithm>
#include <cmath>

#include "ordered_sum.hpp"
#include "pair_structures.hpp"
#include "tpdm/error.hpp"

namespace tpdm {

double fmpd_modulate(double roughness, double least, double greatest, double turning_point, const FmpdOptions& o) {
  const double r = std::pow(std::clamp(roughness, least, greatest), o.exponent) - std::pow(least, o.exponent);
  const double turn = std::pow(turning_point, o.exponent) - std::pow(least, o.exponent);
  return r > turn ? (r - turn) * o.slope + turn : r;
}

FmpdResult fmpd(const FmpdRoughness& a, const FmpdRoughness& b, const FmpdOptions& o) {
  validate(o);
  if (!(a.area > 0) || !(b.area > 0))
    throw Error(ErrorCode::bad_input, "FMPD: a mesh has no area (no triangle of positive area)");
  FmpdResult r;
  r.mean_reference = a.mean;
  r.mean_distorted = b.mean;
  const double smaller = std::min(a.mean, b.mean);
  r.greatest = std::max(o.ceiling, o.ceiling_factor * smaller);
  r.turning_point = std::max(smaller, o.floor);
  auto global = [&](const FmpdRoughness& x) {
    return ordered_sum(x.local.size(), 0.0, [&](double& s, std::size_t v) {
             if (x.mass[v] > 0) s += fmpd_modulate(x.local[v], o.floor, r.greatest, r.turning_point, o) * x.mass[v];
           }) / x.area;
  };
  r.global_reference = global(a);
  r.global_distorted = global(b);
  r.unclamped = o.scale * std::abs(r.global_reference - r.global_distorted);
  r.fmpd = std::min(1.0, r.unclamped);
  r.local_reference = a.local;
  r.local_distorted = b.local;
  return r;
}

FmpdResult fmpd(const Mesh& reference, const Mesh& distorted, const FmpdOptions& o) {
  return detail::fmpd(reference, distorted, o, nullptr);
}

namespace detail {

FmpdResult fmpd(const Mesh& reference, const Mesh& distorted, const FmpdOptions& o, PairStructures* shared) {
  validate(o);
  auto roughness = [&](const Mesh& m) {
    const Adjacency* adjacency = shared ? shared->adjacency(m) : nullptr;
    return adjacency ? fmpd_roughness(m, *adjacency, o) : fmpd_roughness(m, o);
  };
  const FmpdRoughness a = roughness(reference), b = roughness(distorted);
  return tpdm::fmpd(a, b, o);
}

}  // namespace detail

}  // namespace tpdm
