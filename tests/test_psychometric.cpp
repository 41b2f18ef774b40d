// Eq. 7 (src/psychometric.cpp).
#include <gtest/gtest.h>

#include "pairs.hpp"
#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>
#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/components.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/tensor_distance.hpp"

using namespace tpdm;

using namespace tpdm::test;

TEST(Psychometric, ScoreIsTheLowerTailOfEquationSeven) {
  EXPECT_NEAR(psychometric_score(0.0), 0.12714, 1e-5);
  EXPECT_NEAR(psychometric_score(1.14 / 11.47), 0.5, 1e-12);
  EXPECT_GT(psychometric_score(0.3), psychometric_score(0.2));
}
