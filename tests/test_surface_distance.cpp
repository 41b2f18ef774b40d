// Hausdorff and RMS distances (src/surface_distance.cpp).
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/evaluation.hpp"
#include "tpdm/io.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/validation.hpp"

using namespace tpdm;

namespace {

Mesh plane_patch(int n, double z) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.points.emplace_back(double(i) / n, double(j) / n, z);
  auto id = [&](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace

TEST(SurfaceDistance, ShiftedPlaneIsAtTheShiftEverywhere) {
  const Mesh a = plane_patch(10, 0.0), b = plane_patch(7, 0.25);
  const SurfaceDistance d = surface_distance(a, b);
  EXPECT_NEAR(d.ab.hausdorff, 0.25, 1e-12);
  EXPECT_NEAR(d.ba.hausdorff, 0.25, 1e-12);
  EXPECT_NEAR(d.rms, 0.25, 1e-12);
  EXPECT_NEAR(d.mrms, 0.25, 1e-12);
  EXPECT_NEAR(d.ab.mean, 0.25, 1e-12);
}

TEST(SurfaceDistance, ConcentricSpheresAreAtTheRadiusDifference) {
  const Mesh a = test::icosphere(1.0, 5), b = test::icosphere(1.3, 5);
  const SurfaceDistance d = surface_distance(a, b);
  // Polyhedral spheres: within the chord error of these icospheres (~1e-3 of the radius).
  EXPECT_NEAR(d.hausdorff, 0.3, 3e-3);
  EXPECT_NEAR(d.rms, 0.3, 3e-3);
  EXPECT_NEAR(d.ab.rms, d.ba.rms, 3e-3);
}

TEST(SurfaceDistance, AgreesWithBruteForce) {
  const Mesh a = test::torus(2.0, 0.7, 24, 12);
  NoiseOptions o;
  o.amplitude = 0.01;
  const Mesh b = add_noise(test::torus(2.0, 0.7, 17, 9, 0.3), o);
  SamplingOptions so;
  so.samples_per_face = 3;
  const SurfaceSample s = sample_surface(a, so);
  ASSERT_EQ(s.points.size(), a.points.size() + 3 * a.triangles.size());
  double hd = 0, s2 = 0, sw = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const Triangle& t : b.triangles) {
      std::array<double, 3> w;
      best = std::min(best, closest_point_on_triangle(s.points[i], b.points[t[0]], b.points[t[1]], b.points[t[2]], w));
    }
    hd = std::max(hd, std::sqrt(best));
    s2 += s.weights[i] * best;
    sw += s.weights[i];
  }
  const SurfaceDistance d = surface_distance(a, b, so);
  EXPECT_NEAR(d.ab.hausdorff, hd, 1e-12);
  EXPECT_NEAR(d.ab.rms, std::sqrt(s2 / sw), 1e-12);
  EXPECT_EQ(d.hausdorff, std::max(d.ab.hausdorff, d.ba.hausdorff));
  // Reproducible for a seed.
  EXPECT_EQ(surface_distance(a, b, so).ab.rms, d.ab.rms);
}

// The distances without held samples (each triangle's points searched
// together, bounded by the matches nearby) are those of the samples of
// sample_surface searched one by one, with and without shared connectivity.
TEST(SurfaceDistance, TheSameAsEverySampleSearchedAlone) {
  const Mesh a = test::torus(2.0, 0.7, 30, 14);
  NoiseOptions noise;
  noise.amplitude = 0.02;
  const Mesh shared = add_noise(a, noise), other = add_noise(test::torus(2.0, 0.7, 21, 11, 0.3), noise);
  for (const Mesh* b : {&shared, &other})
    for (int k : {0, 1, 4}) {
      SamplingOptions so;
      so.samples_per_face = k;
      so.seed = 7;
      const SurfaceDistance d = surface_distance(a, *b, so);
      const SurfaceIndex ia(a), ib(*b);
      const OneSidedDistance ab = one_sided_distance(sample_surface(a, so), ib);
      const OneSidedDistance ba = one_sided_distance(sample_surface(*b, so), ia);
      EXPECT_EQ(d.ab.hausdorff, ab.hausdorff) << k;  // the same exact distances: the same maximum
      EXPECT_EQ(d.ba.hausdorff, ba.hausdorff) << k;
      EXPECT_NEAR(d.ab.rms, ab.rms, 1e-12 * ab.rms) << k;  // summed in another order
      EXPECT_NEAR(d.ba.rms, ba.rms, 1e-12 * ba.rms) << k;
      EXPECT_NEAR(d.ab.mean, ab.mean, 1e-12 * ab.mean) << k;
      EXPECT_EQ(d.ab.samples, ab.samples);
      EXPECT_NEAR(d.ab.weight, ab.weight, 1e-12 * ab.weight);
    }
}

// Of the same triangles, what b leaves unmoved is at distance 0 exactly
// (not searched; the search would find the samples' rounding: 8e-12 on the
// cone below, 6e-9 on one of 50,000 slivers), and what it moves is found as the search finds it.
TEST(SurfaceDistance, UnmovedTrianglesAreAtZeroAndTheRestAsSearched) {
  // A cone of 2,000 slivers around one vertex against itself: 0 exactly, each way.
  const Mesh cone = test::fan(2000, 0.5);
  for (int k : {0, 10}) {
    SamplingOptions so;
    so.samples_per_face = k;
    const SurfaceDistance self = surface_distance(cone, cone, so);
    EXPECT_EQ(self.hausdorff, 0.0) << k;
    EXPECT_EQ(self.ab.rms, 0.0) << k;
    EXPECT_EQ(self.ba.mean, 0.0) << k;
  }
  // A torus with a third of its vertices moved: the maximum is the search's
  // (the moved triangles' samples, searched as ever), the sums within rounding
  // of every sample searched alone.
  const Mesh a = test::torus(2.0, 0.7, 30, 14);
  Mesh b = a;
  for (Vec3& p : b.points)
    if (p.x() > 1.0) p += Vec3(0.01 * std::sin(5 * p.y()), 0.0, 0.02 * std::cos(3 * p.y()));
  SamplingOptions so;
  so.samples_per_face = 4;
  so.seed = 5;
  const SurfaceDistance d = surface_distance(a, b, so);
  const OneSidedDistance ab = one_sided_distance(sample_surface(a, so), SurfaceIndex(b));
  const OneSidedDistance ba = one_sided_distance(sample_surface(b, so), SurfaceIndex(a));
  EXPECT_GT(d.ab.hausdorff, 0.005);
  EXPECT_EQ(d.ab.hausdorff, ab.hausdorff);
  EXPECT_EQ(d.ba.hausdorff, ba.hausdorff);
  EXPECT_NEAR(d.ab.rms, ab.rms, 1e-12 * ab.rms);
  EXPECT_NEAR(d.ba.mean, ba.mean, 1e-12 * ba.mean);
}

TEST(SurfaceDistance, SliversAgainstAMovedCopyAsTheAxisAlignedSearchFindsThem) {
  // A cone of 3,000 slivers around one vertex against a copy whose vertices
  // moved by up to 0.004 (30 times the rim's spacing): the index of oriented
  // boxes that surface_distance takes for slivers finds every sample's
  // distance as the axis-aligned search does, the maximum bit for bit.
  const Mesh a = test::fan(3000, 0.5);
  Mesh b = a;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.002, 0.002);
  for (Vec3& p : b.points) p += Vec3(u(rng), u(rng), u(rng));
  SamplingOptions so;
  so.samples_per_face = 3;
  const SurfaceDistance d = surface_distance(a, b, so);
  const OneSidedDistance ab = one_sided_distance(sample_surface(a, so), SurfaceIndex(b, {}, SearchBoxes::axis_aligned));
  const OneSidedDistance ba = one_sided_distance(sample_surface(b, so), SurfaceIndex(a, {}, SearchBoxes::axis_aligned));
  EXPECT_GT(d.ab.hausdorff, 0.001);
  EXPECT_EQ(d.ab.hausdorff, ab.hausdorff);
  EXPECT_EQ(d.ba.hausdorff, ba.hausdorff);
  EXPECT_NEAR(d.ab.rms, ab.rms, 1e-12 * ab.rms);
  EXPECT_NEAR(d.ba.mean, ba.mean, 1e-12 * ba.mean);
}

TEST(SurfaceDistance, SurfacesFarApartAreSearchedSampleBySample) {
  // A fine plane against the same grid tilted and lifted by far more than its
  // triangles: the range around a triangle pair holds hundreds of triangles,
  // so each sample is searched alone; the same exact distances as ever.
  const Mesh a = plane_patch(60, 0);
  Mesh b = a;
  for (Vec3& p : b.points) p.z() = 0.2 + 0.3 * p.x() + 0.05 * std::sin(9 * p.y());
  SamplingOptions so;
  so.samples_per_face = 2;
  const SurfaceDistance d = surface_distance(a, b, so);
  const SurfaceIndex ia(a), ib(b);
  const OneSidedDistance ab = one_sided_distance(sample_surface(a, so), ib);
  const OneSidedDistance ba = one_sided_distance(sample_surface(b, so), ia);
  EXPECT_EQ(d.ab.hausdorff, ab.hausdorff);
  EXPECT_EQ(d.ba.hausdorff, ba.hausdorff);
  EXPECT_NEAR(d.ab.rms, ab.rms, 1e-12 * ab.rms);
  EXPECT_NEAR(d.ba.rms, ba.rms, 1e-12 * ba.rms);
  EXPECT_GT(d.ab.rms, 0.2);
}

TEST(SurfaceDistance, ACopyMovedAsAWholeAsEverySampleSearchedAlone) {
  // Of the same triangles, moved as a whole (a registration off by one to
  // two edges, then by 20): each sample's bound from its own triangle is
  // long, the triangle nearest to the last sample shortens it (then the
  // range, or past 16 spreads a search per sample); the same exact distances.
  const Mesh a = test::torus(2.0, 0.7, 90, 40);
  NoiseOptions noise;
  noise.amplitude = 0.002;
  for (double shift : {0.15, 2.0}) {
    Mesh b = add_noise(a, noise);
    for (Vec3& p : b.points) p += Vec3(0.3 * shift, shift, 0.2 * shift);
    SamplingOptions so;
    so.samples_per_face = 3;
    const SurfaceDistance d = surface_distance(a, b, so);
    const OneSidedDistance ab = one_sided_distance(sample_surface(a, so), SurfaceIndex(b));
    const OneSidedDistance ba = one_sided_distance(sample_surface(b, so), SurfaceIndex(a));
    EXPECT_GT(d.ab.rms, 0.1 * shift) << shift;
    EXPECT_EQ(d.ab.hausdorff, ab.hausdorff) << shift;
    EXPECT_EQ(d.ba.hausdorff, ba.hausdorff) << shift;
    EXPECT_NEAR(d.ab.rms, ab.rms, 1e-12 * ab.rms) << shift;
    EXPECT_NEAR(d.ba.mean, ba.mean, 1e-12 * ba.mean) << shift;
  }
}

TEST(SurfaceDistance, SameBitsForAnyThreadCount) {
  const Mesh a = test::torus(2.0, 0.7, 60, 25);
  NoiseOptions noise;
  noise.amplitude = 0.01;
  const Mesh b = add_noise(a, noise), c = test::torus(2.0, 0.7, 41, 19, 0.2);
  // And a fan of slivers (oriented boxes, their tree built in parallel) against a noisy copy.
  const Mesh fan = test::fan(12000, 0.5);
  noise.direction = NoiseDirection::random;
  noise.amplitude = 0.001;
  const Mesh fan_moved = add_noise(fan, noise);
  for (const auto& [one, other] : {std::pair{&a, &b}, std::pair{&a, &c}, std::pair{&fan, &fan_moved}}) {
    std::vector<SurfaceDistance> runs;
    for (int threads : {1, 2, 3}) {
      set_thread_count(threads);
      runs.push_back(surface_distance(*one, *other));
    }
    set_thread_count(0);
    for (const SurfaceDistance& r : runs) {
      EXPECT_EQ(r.ab.rms, runs[0].ab.rms);
      EXPECT_EQ(r.ba.rms, runs[0].ba.rms);
      EXPECT_EQ(r.ab.mean, runs[0].ab.mean);
      EXPECT_EQ(r.hausdorff, runs[0].hausdorff);
      EXPECT_EQ(r.rms, runs[0].rms);
    }
  }
}
