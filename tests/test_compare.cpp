// The metric end to end: properties that any faithful TPDM must have.
#include <gtest/gtest.h>

#include "pairs.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>

#include "surfaces.hpp"
#include "test_helpers.hpp"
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

TEST(Compare, MeshAgainstItselfIsExactlyZero) {
  const CompareResult r = compare(bimba(), bimba());
  EXPECT_EQ(r.tpdm, 0.0);
  EXPECT_EQ(r.ltpdm_max, 0.0);
  EXPECT_NEAR(r.score, normal_cdf(-1.14), 1e-15);
  const Mesh teapot = read_mesh(TPDM_TEST_DATA "/teapot.off");  // 3 components, open borders
  EXPECT_EQ(compare(teapot, teapot).tpdm, 0.0);
}

TEST(Compare, InvariantToRigidMotionAndUniformScaling) {
  const Mesh& ref = bimba();
  const Mesh dist = noisy(ref, 0.002);
  const double base = compare(ref, dist).tpdm;
  ASSERT_GT(base, 0.0);
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(Vec3(10.0, -3.0, 7.5));
  t.rotate(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  EXPECT_LT(rel(compare(transformed(ref, t), transformed(dist, t)).tpdm, base), 1e-9);
  Eigen::Affine3d s = Eigen::Affine3d::Identity();
  s.scale(37.0);
  EXPECT_LT(rel(compare(transformed(ref, s), transformed(dist, s)).tpdm, base), 1e-9);
  Eigen::Affine3d small = Eigen::Affine3d::Identity();
  small.scale(1e-3);
  EXPECT_LT(rel(compare(transformed(ref, small), transformed(dist, small)).tpdm, base), 1e-9);
}

TEST(Compare, InvariantToPermutationOfVerticesAndFaces) {
  const Mesh& ref = bimba();
  const Mesh dist = noisy(ref, 0.002);
  const double base = compare(ref, dist).tpdm;
  EXPECT_LT(rel(compare(permuted(ref, 1), permuted(dist, 2)).tpdm, base), 1e-9);
}

TEST(Compare, GrowsWithTheNoiseAmplitude) {
  const Mesh& ref = bimba();
  double previous = 0;
  for (double a : {0.0005, 0.001, 0.002, 0.004, 0.008}) {
    const double v = compare(ref, noisy(ref, a)).tpdm;
    EXPECT_GT(v, previous) << "amplitude " << a;
    previous = v;
  }
}

TEST(Compare, NoiseInSmoothRegionsIsMoreVisibleThanInRoughRegions) {
  // Fig. 1 of the paper: the same noise is masked by rough regions.
  const Mesh& ref = bimba();
  for (std::uint64_t seed : {1, 2, 3}) {
    const double smooth = compare(ref, noisy(ref, 0.0025, Region::smooth, seed)).tpdm;
    const double rough = compare(ref, noisy(ref, 0.0025, Region::rough, seed)).tpdm;
    EXPECT_GT(smooth, 1.1 * rough) << "seed " << seed;
  }
}

TEST(Compare, RetriangulatedCopyScoresFarBelowNoise) {
  // A different sampling of the same torus against noise of a few percent of
  // an edge length on the original connectivity.
  const Mesh ref = test::torus(3.0, 1.0, 240, 80);
  const Mesh retriangulated = test::torus(3.0, 1.0, 310, 104, 0.37);
  NoiseOptions o;
  o.amplitude = 0.0005;
  const Mesh rough = add_noise(ref, o);
  CompareOptions opt;
  opt.radius_ratio = 0.02;  // a ball of a few dozen vertices, as the curvature tests use
  const double remeshed = compare(ref, retriangulated, opt).tpdm;
  const double noise = compare(ref, rough, opt).tpdm;
  EXPECT_LT(remeshed, 0.25 * noise) << remeshed << " vs " << noise;
}

TEST(Compare, ResultDoesNotDependOnTheThreadCount) {
  const Mesh& ref = bimba();
  const Mesh dist = noisy(ref, 0.003);
  set_thread_count(1);
  const CompareResult one = compare(ref, dist);
  set_thread_count(2);
  const CompareResult two = compare(ref, dist);
  set_thread_count(0);
  EXPECT_EQ(one.tpdm, two.tpdm);
  EXPECT_EQ(one.ltpdm, two.ltpdm);
}

TEST(Compare, TouchingComponentIsRepairedByTheSelfComparison) {
  // A small sphere glued on Bimba so that one of its vertices sits exactly on
  // a Bimba vertex; its triangles come first, so that ties go to it.
  const Mesh& b = bimba();
  Mesh ball = test::icosphere(0.01 * bounding_box(b).diagonal(), 2);
  const Index touch = 1234;
  const Vec3 shift = b.points[touch] - ball.points[0];
  for (Vec3& p : ball.points) p += shift;
  Mesh both = ball;
  const Index offset = static_cast<Index>(ball.points.size());
  both.points.insert(both.points.end(), b.points.begin(), b.points.end());
  for (const Triangle& t : b.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});

  // The identical copy is 0 (the tie goes to the vertex's own triangles); in
  // a copy where Bimba moves a little at that vertex, the sphere, still
  // through it, is closer: the vertex is misprojected onto the sphere.
  EXPECT_EQ(compare(both, both).tpdm, 0.0);
  const Index v = offset + touch;
  Mesh moved = both;
  moved.points[v] += 1e-4 * bounding_box(b).diagonal() * vertex_normals(both)[v];
  CompareOptions no_fix;
  no_fix.fix_components = false;
  const CompareResult raw = compare(both, moved, no_fix);
  const CompareResult fixed = compare(both, moved);
  EXPECT_EQ(fixed.misprojected, 1u);
  // Repaired: the median of its neighbours' values (none of them flagged).
  const Adjacency adj = build_adjacency(both);
  std::vector<double> ring;
  for (Index w : adj.neighbours(v)) ring.push_back(fixed.ltpdm[w]);
  EXPECT_EQ(fixed.ltpdm[v], median_in_place(ring));
  EXPECT_GT(raw.ltpdm[v], 3 * fixed.ltpdm[v]);
  for (std::size_t i = 0; i < both.points.size(); ++i)
    if (i != v) ASSERT_EQ(raw.ltpdm[i], fixed.ltpdm[i]) << i;
}

TEST(Compare, DegenerateTrianglesMadeInMemoryAreIgnoredWithAWarning) {
  // Coarse quantization collapses triangles; compare() drops them as read_mesh does.
  Mesh collapsed = bimba();
  collapsed.points[collapsed.triangles[0][1]] = collapsed.points[collapsed.triangles[0][0]];
  const CompareResult r = compare(bimba(), collapsed);
  EXPECT_TRUE(std::isfinite(r.tpdm));
  EXPECT_GT(r.tpdm, 0.0);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("degenerate"), std::string::npos);
  for (double x : r.ltpdm) ASSERT_TRUE(std::isfinite(x));
}

TEST(Compare, WarnsWhenTheMeshesAreNotAligned) {
  const Mesh& ref = bimba();
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(Vec3(1000, 0, 0));
  EXPECT_FALSE(compare(ref, transformed(ref, t)).warnings.empty());
  EXPECT_TRUE(compare(ref, noisy(ref, 0.001)).warnings.empty());
  Eigen::Affine3d s = Eigen::Affine3d::Identity();
  s.scale(5);
  EXPECT_FALSE(alignment_warning(ref, transformed(ref, s)).empty());
}

TEST(Compare, BallsThatHoldMostOfTheMeshAreReportedAndRefusedPastHours) {
  // A sphere of 642 vertices with a triangle 1,000 radii away: the ball
  // (0.005 of the diagonal, 5 radii) holds the whole sphere, a warning.
  const Mesh sphere = icosphere(1.0, 3), stray = with_far_triangle(sphere, 1000);
  auto ball_warning = [](const CompareResult& r) {
    return std::count_if(r.warnings.begin(), r.warnings.end(),
                         [](const std::string& w) { return w.find("a curvature ball") != std::string::npos; });
  };
  EXPECT_EQ(ball_warning(compare(stray, stray)), 2);  // the reference's and the distorted's
  EXPECT_EQ(ball_warning(compare(sphere, sphere)), 0);
  Mesh small = sphere;  // a copy 1,000 times smaller: the reference's radius holds all of it
  for (Vec3& p : small.points) p *= 1e-3;
  const CompareResult r = compare(sphere, small);
  EXPECT_EQ(ball_warning(r), 1);
  EXPECT_NE(r.warnings.back().find("distorted mesh"), std::string::npos);
  // A torus of 360,000 vertices so: its walks would visit 1.3e11 vertices,
  // refused before the first (bad input; a walk begun fails the test at once).
  const Mesh big = with_far_triangle(torus(2.0, 0.7, 600, 600), 4000);
  CompareOptions o;
  o.progress = [](const char* stage, int, int) {
    if (std::string(stage).find("curvature") != std::string::npos) throw std::logic_error("the walks began");
  };
  const auto [code, message] = error_of([&] { compare(big, big, o); });
  EXPECT_EQ(code, ErrorCode::bad_input) << message;
  EXPECT_NE(message.find("hours"), std::string::npos) << message;
}

TEST(Compare, RejectsInvalidOptions) {
  CompareOptions o;
  o.radius_ratio = 0;
  EXPECT_THROW(compare(bimba(), bimba(), o), Error);
  o = CompareOptions{};
  o.low_percentile = 99;
  EXPECT_THROW(validate(o), Error);
  o = CompareOptions{};
  o.weight_min = 2;
  EXPECT_THROW(validate(o), Error);
}

TEST(Compare, PreparedReferenceGivesTheSameBitsAsCompare) {
  // One preparation of the reference, several distorted meshes (tpdm eval):
  // the same bits as compare() of each pair, the component fix included.
  const Mesh& b = bimba();
  const Mesh teapot = read_mesh(TPDM_TEST_DATA "/teapot.off");  // 3 components: the self-comparison runs
  for (const Mesh* ref : {&b, &teapot}) {
    CompareOptions o;
    o.radius_ratio = 0.01;
    const PreparedReference prepared(*ref, o);
    for (std::uint64_t seed : {1, 2, 3}) {
      NoiseOptions n;
      n.amplitude = 0.0005 * static_cast<double>(seed);
      n.seed = seed;
      const Mesh dist = add_noise(*ref, n);
      const CompareResult direct = compare(*ref, dist, o);
      const CompareResult reused = compare(prepared, dist);
      EXPECT_EQ(reused.tpdm, direct.tpdm);
      EXPECT_EQ(reused.ltpdm, direct.ltpdm);
      EXPECT_EQ(reused.misprojected, direct.misprojected);
      EXPECT_EQ(reused.epsilon, direct.epsilon);
      EXPECT_GT(direct.tpdm, 0.0);
    }
  }
  EXPECT_THROW(PreparedReference(Mesh{}), Error);
}

TEST(Compare, SharedConnectivityGivesTheBitsOfItsOwn) {
  // A distorted copy with the reference's triangles uses the reference's
  // connectivity; one unreferenced vertex more makes it build its own, which
  // must give the same numbers.
  const Mesh& b = bimba();
  NoiseOptions n;
  n.amplitude = 0.001;
  const Mesh dist = add_noise(b, n);
  Mesh dist_extra = dist;
  dist_extra.points.push_back(dist.points[0]);
  ASSERT_TRUE(same_connectivity(b, dist));
  ASSERT_FALSE(same_connectivity(b, dist_extra));
  CompareOptions o;
  o.radius_ratio = 0.01;
  const CompareResult shared = compare(b, dist, o);
  const CompareResult own = compare(b, dist_extra, o);
  EXPECT_EQ(shared.tpdm, own.tpdm);
  EXPECT_EQ(shared.ltpdm, own.ltpdm);
  EXPECT_GT(shared.tpdm, 0.0);
  const PreparedReference prepared(b, o);
  EXPECT_EQ(compare(prepared, dist).ltpdm, shared.ltpdm);
  EXPECT_EQ(compare(prepared, dist_extra).ltpdm, shared.ltpdm);
}

TEST(Compare, ScaleFree) {
  // The same pair scaled by 1e-100 .. 1e100 (and 1e+-250) gives the same TPDM
  // within 1e-9 relative, and the same relative distances: never a silent 0.
  const Mesh ref = read_mesh(TPDM_REPO_DATA "/bimba.off");
  NoiseOptions no;
  no.amplitude = 0.002;
  const Mesh dist = add_noise(ref, no);
  const CompareResult base = compare(ref, dist);
  SamplingOptions so;
  so.samples_per_face = 2;
  const SurfaceDistance geometric = surface_distance(ref, dist, so);
  ASSERT_GT(base.tpdm, 0.05);
  for (const double scale : {1e-250, 1e-100, 1e-20, 1e20, 1e100, 1e250}) {
    auto times = [&](const Mesh& m) {
      Mesh s = m;
      for (Vec3& p : s.points) p *= scale;
      return s;
    };
    const Mesh a = times(ref), b = times(dist);
    const CompareResult r = compare(a, b);
    EXPECT_NEAR(r.tpdm, base.tpdm, 1e-9 * base.tpdm) << scale;
    EXPECT_NEAR(r.ltpdm_p95, base.ltpdm_p95, 1e-9 * base.ltpdm_p95) << scale;
    EXPECT_NEAR(r.radius / scale, base.radius, 1e-9 * base.radius) << scale;
    EXPECT_NEAR(r.epsilon * scale, base.epsilon, 1e-9 * base.epsilon) << scale;
    const PreparedReference prepared(a);
    EXPECT_EQ(compare(prepared, b).tpdm, r.tpdm) << scale;
    const SurfaceDistance d = surface_distance(a, b, so);
    EXPECT_NEAR(d.hausdorff / d.diagonal, geometric.hausdorff / geometric.diagonal, 1e-9) << scale;
    EXPECT_NEAR(d.rms / d.diagonal, geometric.rms / geometric.diagonal, 1e-9) << scale;
    const CurvatureField f = curvature_tensors(a, 0.01 * scale);
    const CurvatureField g = curvature_tensors(ref, 0.01);
    EXPECT_NEAR(f.kmax[100] * scale, g.kmax[100], 1e-9 * g.kmax[100]) << scale;
  }
  // Within 2^-40 .. 2^40 nothing is scaled: a power of two changes no bit.
  Mesh a = ref, b = dist;
  for (Vec3& p : a.points) p *= 0x1p30;
  for (Vec3& p : b.points) p *= 0x1p30;
  EXPECT_EQ(compare(a, b).tpdm, base.tpdm);
  // A distorted mesh 2^200 times the reference's size is refused, not computed.
  for (Vec3& p : b.points) p *= 0x1p220;
  EXPECT_THROW(compare(a, b), Error);
}

TEST(Compare, IdentityIsZeroWithCoincidentVerticesFinsAndComponents) {
  // A reference vertex is matched onto its own triangles on a tie, so an
  // identical copy gives LTPDM 0 everywhere, whatever lies at the same place.
  auto expect_zero = [](const Mesh& m, const std::string& what) {
    const CompareResult r = compare(m, m);
    EXPECT_EQ(r.tpdm, 0.0) << what;
    EXPECT_EQ(r.ltpdm_max, 0.0) << what;
    for (double x : r.ltpdm) ASSERT_EQ(x, 0.0) << what;
  };
  expect_zero(read_mesh(TPDM_TEST_DATA "/cow.off"), "cow.off (coincident vertices)");
  // Every vertex duplicated: the icosphere as a soup of separate triangles.
  const Mesh sphere = test::icosphere(1.0, 3);
  Mesh soup;
  for (const Triangle& t : sphere.triangles) {
    const Index base = static_cast<Index>(soup.points.size());
    for (Index v : t) soup.points.push_back(sphere.points[v]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  expect_zero(soup, "triangle soup");
  // Duplicated vertices along a seam, a fin (non-manifold edge), and a second
  // component touching the first at a vertex.
  Mesh seam = sphere;
  const Index twin = static_cast<Index>(seam.points.size());
  seam.points.push_back(seam.points[seam.triangles[0][0]]);
  seam.triangles[0][0] = twin;
  const Index tip = static_cast<Index>(seam.points.size());
  seam.points.emplace_back(0.3, 0.2, 1.6);
  seam.triangles.push_back({seam.triangles[5][0], seam.triangles[5][1], tip});
  const Mesh other = test::icosphere(0.5, 2);
  const Index offset = static_cast<Index>(seam.points.size());
  const Vec3 shift = sphere.points[7] - other.points[0];
  for (const Vec3& p : other.points) seam.points.push_back(p + shift);
  for (const Triangle& t : other.triangles) seam.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  expect_zero(seam, "seam, fin and touching component");
}

TEST(Compare, DetailsAreThePiecesOfLtpdmAndChangeNothing) {
  const Mesh& ref = bimba();
  NoiseOptions no;
  no.amplitude = 0.002;
  const Mesh dist = add_noise(ref, no);
  CompareOptions o;
  o.details = true;
  const CompareResult plain = compare(ref, dist), detailed = compare(ref, dist, o);
  EXPECT_EQ(plain.tpdm, detailed.tpdm);
  EXPECT_TRUE(plain.ltd.empty() && plain.distance.empty());
  ASSERT_EQ(detailed.ltd.size(), ref.points.size());
  const SurfaceIndex index(dist);
  for (std::size_t i = 0; i < ref.points.size(); i += 37) {
    EXPECT_EQ(detailed.ltpdm[i], detailed.rw_gamma[i] * detailed.rw_kappa[i] * detailed.ltd[i]) << i;
    EXPECT_EQ(detailed.distance[i], index.closest(ref.points[i]).distance) << i;
  }
  const PreparedReference prepared(ref, o);
  const CompareResult again = compare(prepared, dist);
  EXPECT_EQ(again.ltd, detailed.ltd);
  EXPECT_EQ(again.distance, detailed.distance);
}

TEST(Compare, WeldMergesCoincidentVerticesAndMapsBack) {
  // The icosphere as a triangle soup (every vertex three to six times):
  // welded, it is the icosphere again, and each soup vertex gets the value of
  // the vertex it was merged into.
  const Mesh sphere = test::icosphere(1.0, 3);
  NoiseOptions no;
  no.amplitude = 0.003;
  const Mesh noisy = add_noise(sphere, no);
  auto soup_of = [&](const Mesh& m) {
    Mesh s;
    for (const Triangle& t : m.triangles) {
      const Index base = static_cast<Index>(s.points.size());
      for (Index v : t) s.points.push_back(m.points[v]);
      s.triangles.push_back({base, base + 1, base + 2});
    }
    return s;
  };
  const Mesh soup = soup_of(sphere), noisy_soup = soup_of(noisy);
  const WeldedMesh w = weld_vertices(soup);
  EXPECT_EQ(w.mesh.points.size(), sphere.points.size());
  EXPECT_EQ(w.merged, soup.points.size() - sphere.points.size());
  CompareOptions o;
  o.weld = true;
  const CompareResult welded = compare(soup, noisy_soup, o);
  const CompareResult direct = compare(w.mesh, weld_vertices(noisy_soup).mesh);
  EXPECT_EQ(welded.tpdm, direct.tpdm);
  EXPECT_GT(welded.tpdm, 0.0);
  EXPECT_EQ(welded.welded_reference, w.merged);
  ASSERT_EQ(welded.ltpdm.size(), soup.points.size());
  for (std::size_t v = 0; v < soup.points.size(); ++v) ASSERT_EQ(welded.ltpdm[v], direct.ltpdm[w.map[v]]) << v;
  const PreparedReference prepared(soup, o);
  EXPECT_EQ(compare(prepared, noisy_soup).ltpdm, welded.ltpdm);
  // Without welding the soup has no dihedral angle at all: another (flat) metric.
  EXPECT_NE(compare(soup, noisy_soup).tpdm, welded.tpdm);
}
TEST(Compare, HighValenceVerticesCostWhatLiesInTheirBalls) {
  // A 40,000-gon (113 s when it was fan-triangulated from its first vertex)
  // and a fan of 40,000 triangles around one vertex (its cotangent weights
  // scanned the hub's triangles per edge): both against themselves, quickly.
  const int n = 40000;
  std::string gon = "OFF\n" + std::to_string(n) + " 1 0\n", fan = "OFF\n" + std::to_string(n + 1) + " " + std::to_string(n) + " 0\n0 0 0\n";
  for (int i = 0; i < n; ++i) {
    const std::string p = std::to_string(std::cos(2 * M_PI * i / n)) + " " + std::to_string(std::sin(2 * M_PI * i / n)) + " 0\n";
    gon += p;
    fan += p;
  }
  gon += std::to_string(n);
  for (int i = 0; i < n; ++i) gon += " " + std::to_string(i);
  gon += "\n";
  for (int i = 0; i < n; ++i) fan += "3 0 " + std::to_string(1 + i) + " " + std::to_string(1 + (i + 1) % n) + "\n";
  for (const std::string& text : {gon, fan}) {
    const Mesh m = parse_mesh(text, MeshFormat::off, "hub.off");
    const CompareResult r = compare(m, m);
    EXPECT_EQ(r.tpdm, 0.0);
  }
}
