// Hausdorff and RMS baselines, psychometric fitting, correlations, `eval`.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/evaluation.hpp"
#include "tpdm/io.hpp"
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

TEST(Statistics, PearsonAndSpearmanOnHandComputedData) {
  const std::vector<double> x = {1, 2, 3, 4, 5}, y = {2, 4, 5, 4, 5};
  // Pearson by hand: mean 3 and 4, sxy = 6, sxx = 10, syy = 6 -> 6 / sqrt(60).
  EXPECT_NEAR(pearson(x, y), 6 / std::sqrt(60.0), 1e-15);
  // Ranks of y with ties: 2 -> 1, 4 -> 2.5, 5 -> 4.5.
  EXPECT_EQ(average_ranks(y), (std::vector<double>{1, 2.5, 4.5, 2.5, 4.5}));
  // Spearman: Pearson of (1..5) and those ranks: deviations (-2 -1 0 1 2) and
  // (-2 -0.5 1.5 -0.5 1.5): sxy = 7, sxx = 10, syy = 9 -> 7 / sqrt(90).
  EXPECT_NEAR(spearman(x, y), 7 / std::sqrt(90.0), 1e-15);
  // An exact monotone relation gives 1 (and -1 reversed), whatever its shape.
  const std::vector<double> e = {std::exp(1.0), std::exp(2.0), std::exp(3.0), std::exp(4.0), std::exp(5.0)};
  EXPECT_DOUBLE_EQ(spearman(x, e), 1.0);
  const std::vector<double> r = {5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(spearman(x, r), -1.0);
  // Undefined correlations are NaN, never 0: a constant column, fewer than 2 values.
  EXPECT_TRUE(std::isnan(pearson(x, std::vector<double>(5, 1.0))));
  EXPECT_TRUE(std::isnan(spearman(std::vector<double>{1.0}, std::vector<double>{2.0})));
}

TEST(Statistics, PsychometricFitRecoversItsParameters) {
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) {
    x.push_back(0.01 * i);
    y.push_back(normal_cdf(-1.5 + 9.0 * x.back()));
  }
  const PsychometricFit f = fit_psychometric(x, y, 0.0, 1.0);
  EXPECT_TRUE(f.converged);
  EXPECT_NEAR(f.a, -1.5, 1e-6);
  EXPECT_NEAR(f.b, 9.0, 1e-5);
  EXPECT_LT(f.residual, 1e-8);
}

TEST(Evaluation, ManifestErrorsNameTheLine) {
  test::TempDir dir;
  const std::string bad = dir.write("m.csv", "model,reference,distorted,mos\nbimba,a.off,b.off,high\n");
  try {
    read_manifest(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":2: mos is not a number"), std::string::npos) << e.what();
  }
  const std::string noheader = dir.write("n.csv", "a,b,c,d\n");
  EXPECT_THROW(read_manifest(noheader), Error);
}

// End to end on a manifest made here. Its score column is SYNTHETIC: the noise
// amplitude that made each mesh, standing in for a MOS. It is not human data.
TEST(Evaluation, SyntheticManifestEndToEnd) {
  test::TempDir dir;
  const Mesh bimba = read_mesh(TPDM_REPO_DATA "/bimba.off");
  write_mesh(bimba, dir.file("bimba.ply"));
  const Mesh sphere = test::icosphere(1.0, 4);
  write_mesh(sphere, dir.file("sphere.ply"));
  std::string manifest = "model,reference,distorted,mos\n";
  int k = 0;
  for (double a : {0.0005, 0.001, 0.002, 0.004}) {
    NoiseOptions o;
    o.amplitude = a;
    const std::string bn = "bimba_" + std::to_string(k) + ".ply", sn = "sphere_" + std::to_string(k) + ".ply";
    write_mesh(add_noise(bimba, o), dir.file(bn));
    write_mesh(add_noise(sphere, o), dir.file(sn));
    manifest += "bimba,bimba.ply," + bn + "," + std::to_string(1000 * a) + "\n";
    manifest += "sphere,sphere.ply," + sn + "," + std::to_string(1000 * a) + "\n";
    ++k;
  }
  manifest += "bimba,bimba.ply,missing.ply,1.0\n";  // reported and skipped
  const std::string path = dir.write("synthetic.csv", manifest);
  const Manifest table = read_manifest(path);
  const std::vector<ManifestRow>& rows = table.rows;
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows[0].pair.reference, dir.file("bimba.ply"));
  PairOptions eo;
  eo.metrics = {MetricKind::tpdm, MetricKind::hausdorff, MetricKind::rms};
  const std::vector<EvaluatedRow> done = evaluate_manifest(table, eo);
  ASSERT_EQ(done.size(), 9u);
  EXPECT_FALSE(done[8].result.error.empty());
  // Rows are done grouped by reference, and come back in the manifest's order;
  // the reference prepared once per model gives the bits of compare() on each pair.
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(done[i].row.pair.distorted, rows[i].pair.distorted);
  for (std::size_t i : {std::size_t{1}, std::size_t{6}})
    EXPECT_EQ(done[i].value.at(MetricKind::tpdm),
              compare(read_mesh(rows[i].pair.reference), read_mesh(rows[i].pair.distorted), eo.compare).tpdm);
  const CorrelationTable t = correlation_table(done, eo.metrics, FitMode::fitted, Overall::pooled);
  EXPECT_EQ(t.skipped, 1u);
  ASSERT_EQ(t.models, (std::vector<std::string>{"bimba", "sphere"}));
  // Within a model the distortion strength orders every metric.
  for (std::size_t m = 0; m < 2; ++m)
    for (std::size_t mi = 0; mi < 3; ++mi) {
      EXPECT_DOUBLE_EQ(t.cells[m][mi].srocc, 1.0) << t.models[m] << " " << metric_name(eo.metrics[mi]);
      EXPECT_EQ(t.cells[m][mi].n, 4u);
    }
  EXPECT_EQ(t.overall[0].n, 8u);
  const CorrelationTable avg = correlation_table(done, eo.metrics, FitMode::paper, Overall::per_model_average);
  EXPECT_DOUBLE_EQ(avg.overall[0].srocc, 1.0);
}
