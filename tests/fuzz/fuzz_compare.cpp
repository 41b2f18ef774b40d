// libFuzzer target for the geometry: two small meshes made from the input
// (vertex counts, coordinates from a few values or raw doubles, triangles
// by index) go through compare(), the prepared reference, welding, the
// surface distances, compare_pair with a held reference, MSDM2 and FMPD. Every outcome is a result with finite numbers or a
// tpdm::Error that is not internal.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "tpdm/batch.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/error.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/surface_distance.hpp"

namespace {

tpdm::Mesh mesh_from(FuzzedDataProvider& in) {
  tpdm::Mesh m;
  const std::size_t nv = in.ConsumeIntegralInRange<std::size_t>(3, 40);
  const bool raw = in.ConsumeBool();
  for (std::size_t v = 0; v < nv; ++v) {
    tpdm::Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = raw ? in.ConsumeFloatingPoint<double>() : 0.25 * in.ConsumeIntegralInRange<int>(-8, 8);
    m.points.push_back(p);
  }
  const std::size_t nf = in.ConsumeIntegralInRange<std::size_t>(1, 80);
  for (std::size_t f = 0; f < nf; ++f) {
    tpdm::Triangle t;
    for (tpdm::Index& x : t) x = in.ConsumeIntegralInRange<tpdm::Index>(0, static_cast<tpdm::Index>(nv - 1));
    m.triangles.push_back(t);
  }
  return m;
}

void check(double x) {
  if (!std::isfinite(x) || x < 0) {
    std::fprintf(stderr, "fuzz_compare: bad value %g\n", x);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tpdm::set_thread_count(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const tpdm::Mesh a = mesh_from(in), b = mesh_from(in);
  tpdm::CompareOptions o;
  o.weld = in.ConsumeBool();
  o.details = in.ConsumeBool();
  o.radius_ratio = in.ConsumeFloatingPointInRange<double>(0.001, 0.25);
  // Only meshes the readers accept: finite coordinates with finite differences.
  for (const tpdm::Mesh* m : {&a, &b})
    for (const tpdm::Vec3& p : m->points)
      if (!p.allFinite() || !(p.cwiseAbs().maxCoeff() < 1e300)) return 0;
  try {
    const tpdm::CompareResult r = tpdm::compare(a, b, o);
    check(r.tpdm);
    check(r.ltpdm_max);
    for (double x : r.ltpdm) check(x);
    const tpdm::PreparedReference prepared(a, o);
    if (tpdm::compare(prepared, b).tpdm != r.tpdm) std::abort();
  } catch (const tpdm::Error& e) {
    if (e.code() == tpdm::ErrorCode::internal) std::abort();
  }
  try {
    // The pair's path (compare_pair renumbers a reference in no local order)
    // and a reference held for many pairs: the same bits.
    tpdm::PairOptions po;
    po.metrics = {tpdm::MetricKind::tpdm, tpdm::MetricKind::hausdorff, tpdm::MetricKind::rms};
    po.compare = o;
    po.sampling.samples_per_face = 1;
    const tpdm::PairResult x = tpdm::compare_pair(a, b, po);
    const tpdm::PairReference held(a, po);
    const tpdm::PairResult y = held.compare(b);
    check(x.tpdm->tpdm);
    check(x.distances->rms);
    if (x.tpdm->tpdm != y.tpdm->tpdm || x.distances->rms != y.distances->rms || x.tpdm->ltpdm != y.tpdm->ltpdm)
      std::abort();
  } catch (const tpdm::Error& e) {
    if (e.code() == tpdm::ErrorCode::internal) std::abort();
  }
  try {
    // MSDM2 (both directions, MEPP2's alone) and FMPD: finite, non-negative values.
    tpdm::PairOptions po;
    po.metrics = {tpdm::MetricKind::msdm2, tpdm::MetricKind::fmpd};
    po.compare = o;
    po.msdm2.both_directions = in.ConsumeBool();
    const tpdm::PairResult x = tpdm::compare_pair(a, b, po);
    check(x.msdm2->msdm2);
    for (double v : x.msdm2->local) check(v);
    if (po.msdm2.both_directions) {
      check(x.msdm2->reverse);
      check(x.msdm2->symmetric);
      for (double v : x.msdm2->local_reverse) check(v);
    }
    check(x.fmpd->fmpd);
    check(x.fmpd->unclamped);
    for (double v : x.fmpd->local_reference) check(v);
    for (double v : x.fmpd->local_distorted) check(v);
  } catch (const tpdm::Error& e) {
    if (e.code() == tpdm::ErrorCode::internal) std::abort();
  }
  try {
    tpdm::SamplingOptions s;
    s.samples_per_face = 2;
    const tpdm::SurfaceDistance d = tpdm::surface_distance(a, b, s);
    check(d.hausdorff);
    check(d.rms);
  } catch (const tpdm::Error& e) {
    if (e.code() == tpdm::ErrorCode::internal) std::abort();
  }
  return 0;
}
