// Subjective databases: manifests, evaluation, correlation tables (src/evaluation.cpp).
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
