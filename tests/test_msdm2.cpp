// MSDM2 (src/msdm2*.cpp): MEPP2's values on the Bimba pair, zero for
// identical meshes, monotone in noise, invariant to translation and scale
// (not to rotation: its radii come from the axis-aligned box), the same bits
// for any thread count; its curvature's eigenvalues against Eigen's.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "msdm2_reference.hpp"
#include "pairs.hpp"
#include "surfaces.hpp"
#include "test_helpers.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/msdm2.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/validation.hpp"
#include "csv.hpp"
#include "msdm2_stages.hpp"
#include "unchanged_balls.hpp"

using namespace tpdm;
using namespace tpdm::test;


TEST(Msdm2, BimbaPairGivesMepp2sValues) {
  const Mesh original = read_mesh(TPDM_REPO_DATA "/bimba.off");
  const Mesh deformed = read_mesh(TPDM_TEST_DATA "/bimba_deformed.obj");
  const Msdm2Result r = msdm2(original, deformed);
  // MEPP2 (commit d977d05): 0.390897 for the deformed mesh against the original, 0.372344 the other way.
  EXPECT_NEAR(r.msdm2, 0.390897, 0.01 * 0.390897);
  EXPECT_NEAR(r.reverse, 0.372344, 0.01 * 0.372344);
  EXPECT_NEAR(r.msdm2, 0.390897, 1e-4);  // what it gives today: 0.390874, 0.372241
  EXPECT_NEAR(r.reverse, 0.372344, 2e-4);
  EXPECT_DOUBLE_EQ(r.symmetric, (r.msdm2 + r.reverse) / 2);
  ASSERT_EQ(r.local.size(), deformed.points.size());
  for (double x : r.local) EXPECT_TRUE(x >= 0 && x < 1) << x;
  // One direction alone is the same number.
  EXPECT_EQ(msdm2_direction(deformed, original).msdm2, r.msdm2);
}

namespace {

// MEPP2's map of local MSDM2 (tests/data/mepp2_msdm2_*.csv: MEPP2's
// reference outputs, vertex colours from the 256-colour LUT of its
// test_msdm2): each vertex's level in that LUT. The LUT runs from dark blue
// through blue, cyan, yellow and red to dark red in steps of 1/64; the files
// round its entries to 4 digits, so a colour's level is its nearest entry.
struct Mepp2Map {
  std::vector<Index> vertex;
  std::vector<int> level;
};

std::array<double, 3> mepp2_lut(int i) {
  if (i < 32) return {0, 0, (33 + i) / 64.0};
  if (i < 96) return {0, (i - 31) / 64.0, 1};
  if (i < 160) return {(i - 95) / 64.0, 1, std::min(1.0, (160 - i) / 64.0)};
  if (i < 224) return {1, (224 - i) / 64.0, 0};
  return {(288 - i) / 64.0, 0, 0};
}

Mepp2Map read_mepp2_map(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<detail::CsvLine> rows = detail::parse_csv(text, path);
  Mepp2Map m;
  for (std::size_t r = 1; r < rows.size(); ++r) {  // after the header: vertex,r,g,b
    const std::vector<std::string>& f = rows[r].fields;
    EXPECT_EQ(f.size(), 4u) << path << ":" << rows[r].line;
    if (f.size() != 4) continue;
    const double c[3] = {std::stod(f[1]), std::stod(f[2]), std::stod(f[3])};
    int best = 0;
    double best_d = INFINITY;
    for (int i = 0; i < 256; ++i) {
      const auto e = mepp2_lut(i);
      const double d = std::hypot(e[0] - c[0], e[1] - c[1], e[2] - c[2]);
      if (d < best_d) best_d = d, best = i;
    }
    EXPECT_LT(best_d, 1e-4) << "not a colour of the LUT: " << path << ":" << rows[r].line;
    m.vertex.push_back(static_cast<Index>(std::stoul(f[0])));
    m.level.push_back(best);
  }
  return m;
}

// tpdm's local values against MEPP2's levels: each value's level by MEPP2's
// rule (floor(255 (v - min) / (max - min)) over the mesh), the largest
// difference from MEPP2's and the share of levels within one.
struct LevelAgreement {
  int worst = 0;
  double within_one = 0;
};

LevelAgreement compare_levels(const Mepp2Map& m, const std::vector<double>& local) {
  const auto [lo, hi] = std::minmax_element(local.begin(), local.end());
  LevelAgreement a;
  std::size_t close = 0;
  for (std::size_t i = 0; i < m.vertex.size(); ++i) {
    const int level = static_cast<int>(std::floor(255 * (local.at(m.vertex[i]) - *lo) / (*hi - *lo)));
    a.worst = std::max(a.worst, std::abs(level - m.level[i]));
    close += std::abs(level - m.level[i]) <= 1;
  }
  a.within_one = static_cast<double>(close) / m.vertex.size();
  return a;
}

}  // namespace

// Issue 16: per-vertex values that correlate with MEPP2's above 0.99. MEPP2
// writes only colours, so each value is compared with its colour's level:
// the correlation, and the level that MEPP2's rule (floor(255 (v - min) /
// (max - min)) over the mesh) gives tpdm's own value, equal to MEPP2's
// within one for nearly every vertex. Bimba has one connectivity for both
// meshes (a sample of 1,469 vertices); the cow is compared with a
// simplification of itself to 148 vertices (every vertex).
TEST(Msdm2, PerVertexValuesFollowMepp2sMap) {
  struct Case {
    std::string reference, distorted, map;
    double within_one;  // the least fraction of vertices whose level is MEPP2's within one
  };
  const Case cases[] = {
      {TPDM_REPO_DATA "/bimba.off", TPDM_TEST_DATA "/bimba_deformed.obj", TPDM_TEST_DATA "/mepp2_msdm2_bimba.csv",
       0.95},  // 0.977 today
      {TPDM_TEST_DATA "/cow.off", TPDM_TEST_DATA "/cow_simp.off", TPDM_TEST_DATA "/mepp2_msdm2_cow_simp.csv",
       1.0},  // every level equal today
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.map);
    const Mesh reference = read_mesh(c.reference), distorted = read_mesh(c.distorted);
    Msdm2Options o;
    o.both_directions = false;
    const Msdm2Result r = msdm2(reference, distorted, o);
    const Mepp2Map m = read_mepp2_map(c.map);
    ASSERT_GT(m.vertex.size(), 100u);
    std::vector<double> ours, theirs;
    for (std::size_t i = 0; i < m.vertex.size(); ++i) {
      ASSERT_LT(m.vertex[i], r.local.size());
      ours.push_back(r.local[m.vertex[i]]);
      theirs.push_back(m.level[i]);
    }
    EXPECT_GT(pearson(ours, theirs), 0.99);  // 0.9999 on both today
    EXPECT_GE(compare_levels(m, r.local).within_one, c.within_one);
  }
}

// Where tpdm's Bimba map differs most from MEPP2's (6 levels off by 5 to 14,
// around vertices 71-72 and 4967-4970), the cause is two ties of the
// matching: vertices 71 and 2142 have their closest point on an edge that two
// reference triangles share, MEPP2's interpolation depends on which one is
// taken, and tpdm takes the smaller index (docs/metrics.md). With the other
// triangle at these two vertices alone (the plain reference, which takes the
// triangles it is given at ties), every level is within four of MEPP2's.
TEST(Msdm2, BimbasLargestDifferencesFromMepp2AreTwoTiesOfTheMatching) {
  const Mesh original = read_mesh(TPDM_REPO_DATA "/bimba.off");
  const Mesh deformed = read_mesh(TPDM_TEST_DATA "/bimba_deformed.obj");
  const Mepp2Map m = read_mepp2_map(TPDM_TEST_DATA "/mepp2_msdm2_bimba.csv");
  const SurfaceIndex index(original);
  std::vector<Index> faces = detail::msdm2_match(deformed, original, index, false).face;
  ASSERT_EQ(faces[71], 46u);
  ASSERT_EQ(faces[2142], 7638u);
  const LevelAgreement as_tpdm = compare_levels(m, msdm2_reference_local(deformed, original, {}, &faces));
  EXPECT_GE(as_tpdm.worst, 9);  // 14 today
  faces[71] = 47, faces[2142] = 7639;  // the other triangle at each tie
  const LevelAgreement as_mepp2 = compare_levels(m, msdm2_reference_local(deformed, original, {}, &faces));
  EXPECT_LE(as_mepp2.worst, 4);
  EXPECT_GT(as_mepp2.within_one, as_tpdm.within_one);  // 98.5 % within one, from 97.7 %
}

// Every local value equals that of a plain, slow reading of MEPP2's
// algorithm (tests/msdm2_reference.cpp: each scale alone, depth-first walks
// with a set, every triangle tried for each closest point, Eigen's iterative
// eigenvalues, one running sum per statistic), to rounding: what the fast
// stages change (one walk for the nested balls, breadth first, the sums in
// parts, the closed-form eigenvalues, the vectorised exp, the bounded
// matching, the balls left alone) changes no number. Bimba in both
// directions (at this resolution a curvature ball holds its centre alone, a
// neighbourhood about 20 samples), the cow's simplification onto the cow (no
// common connectivity), a noisy torus and a noisy open hemisphere (its
// border edges add nothing) both ways with radii ten times MEPP2's (on the
// torus 6 vertices in the largest curvature ball, about 220 samples in the
// largest neighbourhood), and the torus moved in a region only (the centres
// left alone). Worst difference today: 9e-14.
TEST(Msdm2, EveryLocalValueIsThatOfAPlainReadingOfMepp2) {
  const Mesh original = read_mesh(TPDM_REPO_DATA "/bimba.off");
  const Mesh deformed = read_mesh(TPDM_TEST_DATA "/bimba_deformed.obj");
  const Mesh cow = read_mesh(TPDM_TEST_DATA "/cow.off"), cow_simp = read_mesh(TPDM_TEST_DATA "/cow_simp.off");
  const Mesh ring = torus(1.0, 0.4, 60, 30), noisy_ring = noisy(ring, 0.004, Region::all, 3);
  const Mesh cap = hemisphere(1.0, 20, 60), noisy_cap = noisy(cap, 0.004, Region::all, 5);
  Mesh patch = ring;  // moved where x > 0.6 only: msdm2_direction skips the centres that no moved vertex reaches
  for (std::size_t v = 0; v < patch.points.size(); ++v)
    if (ring.points[v][0] > 0.6) patch.points[v] = noisy_ring.points[v];
  Msdm2Options wide;
  wide.radius_first = 0.02, wide.radius_step = 0.01;
  struct Case {
    const char* name;
    const Mesh &sampled, &target;
    Msdm2Options options;
  };
  const Case cases[] = {{"Bimba, deformed onto original", deformed, original, {}},
                        {"Bimba, original onto deformed", original, deformed, {}},
                        {"cow_simp onto cow", cow_simp, cow, {}},
                        {"torus, noisy onto smooth, wide radii", noisy_ring, ring, wide},
                        {"torus, smooth onto noisy, wide radii", ring, noisy_ring, wide},
                        {"hemisphere (a border), noisy onto smooth, wide radii", noisy_cap, cap, wide},
                        {"hemisphere, smooth onto noisy, wide radii", cap, noisy_cap, wide},
                        {"torus, noisy where x > 0.6, onto smooth", patch, ring, {}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    // The triangles of tpdm's matching, for the closest points that are ties.
    const SurfaceIndex index(c.target);
    const std::vector<Index> faces = detail::msdm2_match(c.sampled, c.target, index, false).face;
    const std::vector<double> plain = msdm2_reference_local(c.sampled, c.target, c.options, &faces);
    const Msdm2Direction fast = msdm2_direction(c.sampled, c.target, c.options);
    ASSERT_EQ(fast.local.size(), plain.size());
    double worst = 0, largest = 0;
    for (std::size_t v = 0; v < plain.size(); ++v) {
      worst = std::max(worst, std::abs(fast.local[v] - plain[v]));
      largest = std::max(largest, plain[v]);
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(largest, 0.05);  // a distortion the values see
  }
  // The last case has centres that msdm2_direction leaves out (their score is 0).
  const Adjacency adj = build_adjacency(patch);
  const BoundingBox box = bounding_box(patch);
  const double side = (box.max - box.min).maxCoeff();
  const double reach = 5 * 0.004 * side + 0.004 * side + detail::longest_edge(patch, adj);
  const std::vector<std::uint8_t> quiet = detail::unchanged_balls(patch, adj, ring, reach);
  EXPECT_GT(std::count(quiet.begin(), quiet.end(), 1), static_cast<std::ptrdiff_t>(patch.points.size() / 4));
}

TEST(Msdm2, IdenticalMeshesGiveZeroAndNoiseRaisesIt) {
  const Mesh ref = torus(1.0, 0.4, 80, 40);
  EXPECT_EQ(msdm2(ref, ref).symmetric, 0.0);
  const Mesh bimba = read_mesh(TPDM_REPO_DATA "/bimba.off");
  EXPECT_EQ(msdm2(bimba, bimba).msdm2, 0.0);
  double last = 0;
  for (double a : {0.0005, 0.001, 0.002, 0.004}) {
    const double x = msdm2(ref, noisy(ref, a, Region::all, 1)).msdm2;
    EXPECT_GT(x, last) << a;
    last = x;
  }
}

TEST(Msdm2, InvariantToTranslationAndScale) {
  // A scanned mesh: on a regular grid MEPP2's walk meets exact ties (an edge
  // square to the radius) that rounding after a motion breaks either way.
  const Mesh ref = read_mesh(TPDM_REPO_DATA "/bimba.off"), dist = noisy(ref, 0.002, Region::all, 1);
  const Vec3 shift(3, -1, 7);
  for (bool barycentric : {false, true}) {
    Msdm2Options o;
    o.barycentric = barycentric;
    const Msdm2Result base = msdm2(ref, dist, o);
    // MEPP2's weights (by the unprojected vertex) depend on which of the
    // triangles around an edge the closest point is taken on, which rounding
    // after a motion can change: then the value moves a little.
    const double tolerance = barycentric ? 1e-9 : 1e-4;
    for (double s : {1.0, 100.0}) {
      const Eigen::Affine3d motion(Eigen::Translation3d(shift) * Eigen::Scaling(s));
      const Msdm2Result m = msdm2(transformed(ref, motion), transformed(dist, motion), o);
      EXPECT_NEAR(m.msdm2, base.msdm2, tolerance) << s << " " << barycentric;
      EXPECT_NEAR(m.reverse, base.reverse, tolerance) << s << " " << barycentric;
    }
  }
}

TEST(Msdm2, SameBitsForAnyThreadCount) {
  const Mesh ref = torus(1.0, 0.4, 100, 50), dist = noisy(ref, 0.003, Region::all, 1);
  set_thread_count(1);
  const Msdm2Result one = msdm2(ref, dist);
  set_thread_count(2);
  const Msdm2Result two = msdm2(ref, dist);
  set_thread_count(0);
  EXPECT_EQ(one.msdm2, two.msdm2);
  EXPECT_EQ(one.local, two.local);
  EXPECT_EQ(one.local_reverse, two.local_reverse);
}

TEST(Msdm2, MatchesAreTheClosestPointsWhateverTheVertexOfTheSameIndex) {
  // With as many vertices, the target's vertex of the same index bounds each
  // search. Here vertex k of the target is a lone point at the sampled vertex
  // k itself (bound 0, no triangle within it) and the target's surface is
  // the reference's, its vertex k moved to the end: every match, and so
  // every value, is the reference's (to rounding: the rings' order changes).
  const Mesh ref = torus(1.0, 0.4, 60, 30), dist = noisy(ref, 0.004, Region::all, 1);
  const Index k = static_cast<Index>(ref.points.size() / 2);  // far from triangle 0
  Mesh sampled = dist, target = ref;
  sampled.points.push_back(Vec3(5, 5, 5));  // unreferenced, as many vertices as the target
  target.points.push_back(ref.points[k]);
  target.points[k] = dist.points[k];
  const Index last = static_cast<Index>(target.points.size() - 1);
  for (Triangle& t : target.triangles)
    for (Index& v : t)
      if (v == k) v = last;
  const Msdm2Direction base = msdm2_direction(dist, ref), moved = msdm2_direction(sampled, target);
  EXPECT_NEAR(moved.msdm2, base.msdm2, 1e-12 * base.msdm2);
  ASSERT_EQ(moved.local.size(), base.local.size() + 1);
  for (std::size_t v = 0; v < base.local.size(); ++v)
    ASSERT_NEAR(moved.local[v], base.local[v], 1e-12 * (1 + base.local[v])) << v;
}

TEST(Msdm2, WhatALocalDistortionLeavesAloneIsNotComputedAgainAndGivesTheSameBits) {
  // The sampled mesh moved where x > 0.6 only. Its curvature taken from the
  // target's where unchanged_balls says the ball is the same, and the
  // statistics left out at the centres that no moved vertex reaches, give
  // the numbers of the whole computation, to the last bit.
  const Mesh target = torus(1.0, 0.4, 120, 60), noise = noisy(target, 0.004, Region::all, 1);
  Mesh sampled = target;
  for (std::size_t v = 0; v < sampled.points.size(); ++v)
    if (target.points[v][0] > 0.6) sampled.points[v] = noise.points[v];
  const std::size_t n = sampled.points.size();
  const Adjacency adj = build_adjacency(target);
  const BoundingBox box = bounding_box(sampled);
  const double unit = (box.max - box.min).maxCoeff();
  std::vector<double> cr, rr;
  for (int i = 0; i < 3; ++i) cr.push_back((0.002 + 0.001 * i) * unit), rr.push_back(5 * cr.back());
  const auto ct = detail::msdm2_curvature(target, adj, cr, unit);
  const auto whole = detail::msdm2_curvature(sampled, adj, cr, unit);
  const std::vector<std::uint8_t> same = detail::unchanged_balls(sampled, adj, target, cr.back());
  ASSERT_GT(std::count(same.begin(), same.end(), 1), static_cast<std::ptrdiff_t>(n / 2));
  const auto cs = detail::msdm2_curvature(sampled, adj, cr, unit, &ct, same);
  ASSERT_EQ(cs, whole);
  // The statistics, as msdm2_direction prepares them.
  const SurfaceIndex index(target);
  const detail::Msdm2Match match = detail::msdm2_match(sampled, target, index, false);
  std::vector<double> values(n * 6);
  for (std::size_t v = 0; v < n; ++v) {
    const Triangle& f = target.triangles[match.face[v]];
    const auto& w = match.weight[v];
    for (int i = 0; i < 3; ++i) {
      values[v * 6 + i] = cs[i][v];
      values[v * 6 + 3 + i] = w[0] * ct[i][f[0]] + w[1] * ct[i][f[1]] + w[2] * ct[i][f[2]];
    }
  }
  const std::vector<std::uint8_t> every(n, 1);
  std::vector<double> all(n, 0.0), some(n, 0.0);
  detail::msdm2_add_scales(sampled, adj, every, values, match, rr, 0.5, all);
  const double reach = rr.back() + cr.back() + detail::longest_edge(sampled, adj);
  const std::vector<std::uint8_t> quiet = detail::unchanged_balls(sampled, adj, target, reach);
  ASSERT_GT(std::count(quiet.begin(), quiet.end(), 1), static_cast<std::ptrdiff_t>(n / 10));
  std::vector<std::uint8_t> centres(n);
  for (std::size_t v = 0; v < n; ++v) centres[v] = !quiet[v];
  detail::msdm2_add_scales(sampled, adj, centres, values, match, rr, 0.5, some);
  EXPECT_EQ(some, all);
  for (std::size_t v = 0; v < n; ++v)
    if (quiet[v]) ASSERT_EQ(all[v], 0.0) << v;
  // msdm2_direction does the same.
  const Msdm2Direction d = msdm2_direction(sampled, target);
  for (std::size_t v = 0; v < n; ++v) ASSERT_EQ(d.local[v], all[v] / 3) << v;
  EXPECT_GT(d.msdm2, 0);
}

TEST(Msdm2, OneDirectionIsMepp2sValueAlone) {
  const Mesh ref = torus(1.0, 0.4, 60, 30), dist = noisy(ref, 0.004, Region::all, 1);
  Msdm2Options one;
  one.both_directions = false;
  const Msdm2Result both = msdm2(ref, dist), alone = msdm2(ref, dist, one);
  EXPECT_EQ(alone.msdm2, both.msdm2);  // the same bits: the same direction
  EXPECT_EQ(alone.local, both.local);
  EXPECT_TRUE(std::isnan(alone.reverse));
  EXPECT_TRUE(std::isnan(alone.symmetric));
  EXPECT_TRUE(alone.local_reverse.empty());
  EXPECT_FALSE(std::isnan(both.reverse));
}

TEST(Msdm2, BarycentricOptionMovesTheValueLittle) {
  const Mesh ref = torus(1.0, 0.4, 80, 40), dist = noisy(ref, 0.002, Region::all, 1);
  Msdm2Options o;
  o.barycentric = true;
  const double mepp2 = msdm2(ref, dist).msdm2, exact = msdm2(ref, dist, o).msdm2;
  EXPECT_NE(mepp2, exact);
  EXPECT_NEAR(mepp2, exact, 0.05 * mepp2);
}

TEST(Msdm2, EmptyMeshesAndBadOptionsAreErrors) {
  const Mesh ref = torus(1.0, 0.4, 20, 10);
  EXPECT_THROW(msdm2(ref, Mesh{}), Error);
  Msdm2Options o;
  o.scales = 0;
  EXPECT_THROW(validate(o), Error);
  o = {};
  o.pooling_exponent = 0.5;
  EXPECT_THROW(validate(o), Error);
}

TEST(Msdm2, CurvatureEigenvaluesAsAccurateAsEigensClosedForm) {
  // Random symmetric tensors of every kind a ball gives (a zero eigenvalue,
  // two or three equal, either sign), over 16 orders of magnitude.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Matrix3d> tensors;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Matrix3d r = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    Eigen::Vector3d l(u(rng), u(rng), u(rng));
    if (k % 4 == 1) l[0] = 0;            // a flat direction, as the normal's
    if (k % 4 == 2) l[1] = l[2];         // two equal
    if (k % 4 == 3) l[1] = l[2] = l[0];  // an umbilic
    tensors.push_back(std::pow(10.0, 8 * u(rng)) * r * l.asDiagonal() * r.transpose());
  }
  tensors.push_back(Eigen::Matrix3d::Zero());
  tensors.push_back(Eigen::Vector3d(2, -5, 0.5).asDiagonal());
  std::vector<double> column[6];
  for (const Eigen::Matrix3d& t : tensors) {
    const double v[6] = {t(0, 0), t(1, 1), t(2, 2), t(0, 1), t(0, 2), t(1, 2)};
    for (int j = 0; j < 6; ++j) column[j].push_back(v[j]);
  }
  const double* columns[6] = {column[0].data(), column[1].data(), column[2].data(),
                              column[3].data(), column[4].data(), column[5].data()};
  std::vector<double> out(tensors.size());
  detail::msdm2_mean_of_largest_two(columns, tensors.size(), 2.0, out.data());
  auto mean_of_largest_two = [](const Eigen::Vector3d& lambda) {
    std::array<double, 3> a = {std::abs(lambda[0]), std::abs(lambda[1]), std::abs(lambda[2])};
    std::sort(a.begin(), a.end());
    return std::array<double, 2>{(a[2] + a[1]) / 2, a[2]};
  };
  // Against QR (accurate to the last bits): within 1e-13 of the largest
  // |eigenvalue| where the eigenvalues are apart; where two are equal, the
  // trigonometric closed form is good to about 1e-8 only, ours as Eigen's.
  int distinct = 0;
  double worst = 0, worst_direct = 0;
  for (std::size_t k = 0; k < tensors.size(); ++k) {
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensors[k], Eigen::EigenvaluesOnly).eigenvalues();
    const auto [exact, largest] = mean_of_largest_two(l);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> direct;
    direct.computeDirect(tensors[k], Eigen::EigenvaluesOnly);  // the formula, with the C library's trigonometry
    const double error = std::abs(out[k] - 2.0 * exact) / 2, error_direct = std::abs(mean_of_largest_two(direct.eigenvalues())[0] - exact);
    ASSERT_LE(error, 1e-8 * largest) << "tensor " << k;
    worst = std::max(worst, largest > 0 ? error / largest : 0.0);
    worst_direct = std::max(worst_direct, largest > 0 ? error_direct / largest : 0.0);
    if (k % 4 > 1 || std::min(l[1] - l[0], l[2] - l[1]) < 1e-2 * largest) continue;
    ++distinct;
    ASSERT_LE(error, 1e-13 * largest) << "tensor " << k;
  }
  EXPECT_LE(worst, 2 * worst_direct);  // no worse than the closed form with the C library's trigonometry
  EXPECT_GT(distinct, 1500);
  EXPECT_EQ(out[tensors.size() - 2], 0.0);
  EXPECT_EQ(out[tensors.size() - 1], 5.0 + 2.0);  // a diagonal tensor: its diagonal, exactly
}

TEST(Msdm2, NeighbourhoodsThatHoldMostOfTheMeshAreRefusedBeforeTheWork) {
  // A torus of 360,000 vertices with a triangle far away: each neighbourhood
  // (0.02 of the box's largest side) holds the whole torus; refused (bad
  // input) in either direction, the other mesh clean.
  const Mesh clean = torus(2.0, 0.7, 600, 600), stray = with_far_triangle(clean, 4000);
  for (const auto& pair : {std::pair{&clean, &stray}, std::pair{&stray, &clean}}) {
    const auto [code, message] = error_of([&] { msdm2(*pair.first, *pair.second); });
    EXPECT_EQ(code, ErrorCode::bad_input) << message;
    EXPECT_NE(message.find("MSDM2: a neighbourhood"), std::string::npos) << message;
  }
  // With a sphere of 642 vertices, the same neighbourhoods are quick: computed,
  // with a warning for the mesh that has the far triangle.
  const Mesh sphere = icosphere(1.0, 3);
  const Msdm2Result r = msdm2(sphere, with_far_triangle(sphere, 1000));
  EXPECT_TRUE(std::isfinite(r.msdm2) && std::isfinite(r.reverse));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("of the distorted mesh"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(msdm2(sphere, sphere).warnings.empty());
  // One direction alone says so too.
  const Msdm2Direction one = msdm2_direction(with_far_triangle(sphere, 1000), sphere);
  ASSERT_EQ(one.warnings.size(), 1u);
  EXPECT_NE(one.warnings[0].find("of the sampled mesh"), std::string::npos) << one.warnings[0];
  EXPECT_EQ(one.msdm2, r.msdm2);
  EXPECT_TRUE(msdm2_direction(sphere, with_far_triangle(sphere, 1000)).warnings.empty());
}
