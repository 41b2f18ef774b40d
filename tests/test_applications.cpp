// The two applications of Section 4.2 (src/applications.cpp).
#include <gtest/gtest.h>
#include <set>
#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/applications.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/io.hpp"

using namespace tpdm;

namespace {

const Mesh& bimba() {
  static const Mesh m = read_mesh(TPDM_REPO_DATA "/bimba.off");
  return m;
}

}  // namespace

TEST(Applications, QuantizationTableFallsWithTheBitsAndSelectsALevel) {
  QuantizationOptions o;
  o.min_bits = 6;
  o.max_bits = 14;
  const QuantizationStudy st = quantization_study(bimba(), o);
  ASSERT_EQ(st.rows.size(), 9u);
  int inversions = 0;
  for (std::size_t i = 1; i < st.rows.size(); ++i) {
    inversions += st.rows[i].tpdm > st.rows[i - 1].tpdm;
    EXPECT_LT(st.rows[i].rms_displacement, st.rows[i - 1].rms_displacement);
  }
  EXPECT_LE(inversions, 1);
  ASSERT_TRUE(st.global_choice.has_value());
  ASSERT_TRUE(st.local_choice.has_value());
  EXPECT_LE(st.rows[*st.global_choice - o.min_bits].score, o.tau);
  if (*st.global_choice > o.min_bits) EXPECT_GT(st.rows[*st.global_choice - o.min_bits - 1].score, o.tau);
  // The local threshold is the stricter one (paper, Sec. 4.2); on Bimba both
  // select the paper's 11 bits per coordinate (Fig. 10).
  EXPECT_GE(*st.local_choice, *st.global_choice);
  EXPECT_EQ(*st.global_choice, 11);
  EXPECT_EQ(*st.local_choice, 11);
}

TEST(Applications, CalibrationReachesTheTargetScore) {
  CalibrationOptions o;
  o.distortion = CalibratedDistortion::noise;
  o.target_score = 0.6;
  o.tolerance = 0.01;
  const CalibrationResult r = calibrate(bimba(), o);
  EXPECT_TRUE(r.reached);
  EXPECT_NEAR(r.score, 0.6, 0.01);
  EXPECT_GT(r.strength, 0);
  EXPECT_EQ(r.mesh.points.size(), bimba().points.size());
  // Integer strengths: the closest level is returned, reached or not.
  o.distortion = CalibratedDistortion::quantize;
  o.target_score = 0.5;
  o.tolerance = 0.2;
  const CalibrationResult q = calibrate(bimba(), o);
  EXPECT_GE(q.strength, 2);
  EXPECT_LE(q.strength, 24);
  EXPECT_NEAR(q.score, 0.5, 0.2);
}
