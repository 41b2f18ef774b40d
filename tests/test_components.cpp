// Touching components, Sec. 4.1 (src/components.cpp).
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

TEST(Components, ComponentsAreCountedOverTheVerticesInUse) {
  Mesh two = test::icosphere(1.0, 1);
  const Index n = static_cast<Index>(two.points.size());
  const std::size_t nt = two.triangles.size();
  for (Index v = 0; v < n; ++v) two.points.push_back(two.points[v] + Vec3(3, 0, 0));
  for (std::size_t f = 0; f < nt; ++f) {
    const Triangle t = two.triangles[f];
    two.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  }
  two.points.push_back(Vec3(9, 9, 9));  // unreferenced: not a component
  const Adjacency adj = build_adjacency(two);
  EXPECT_EQ(component_count(adj, referenced_vertices(two)), 2u);
  const Mesh one = test::icosphere(1.0, 1);
  EXPECT_EQ(component_count(build_adjacency(one), referenced_vertices(one)), 1u);
}
