// Accuracy metrics on hand-made cases whose answers are known: angles off by chosen amounts (with
// wraparound), poses off by a chosen translation and rotation, a confusion table worked by hand,
// point-to-mesh distances against brute force and a cube's analytic distances, parallel lines, and
// a cylinder harness modelled 10 % too thick.
#include "reconstruction/accuracy_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "twin/core/closest_point.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Summarize, MeanRmsMinMaxAndMedianOfOddAndEvenCounts) {
  const auto odd = summarize({3.0, -1.0, 2.0});
  ASSERT_TRUE(odd);
  EXPECT_EQ(odd->count, 3u);
  EXPECT_DOUBLE_EQ(odd->mean, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(odd->rms, std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(odd->min, -1.0);
  EXPECT_DOUBLE_EQ(odd->max, 3.0);
  EXPECT_DOUBLE_EQ(odd->median, 2.0);
  const auto even = summarize({4.0, 1.0, 3.0, 10.0});
  ASSERT_TRUE(even);
  EXPECT_DOUBLE_EQ(even->median, 3.5);
  EXPECT_FALSE(summarize({}));
}

TEST(WrapAngleDeg, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngleDeg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(190.0), -170.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(-190.0), 170.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(180.0), 180.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(-180.0), 180.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(540.0), 180.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(359.0), -1.0);
  EXPECT_DOUBLE_EQ(wrapAngleDeg(-725.0), -5.0);
}

TEST(JointErrorStats, KnownOffsetsWithWraparoundAndUnobservableJoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<JointComparison> joints = {
      {"a1", 10 * kDeg, 15 * kDeg},             // +5
      {"a2", 179 * kDeg, -179 * kDeg},          // +2 across +-180
      {"a3", -170 * kDeg, 170 * kDeg},          // -20 across +-180
      {"a4", 0.0, nan},                         // unobservable: left out
      {"a5", 30 * kDeg, (30 + 370) * kDeg},     // +10 after a full turn
  };
  const JointErrorStats s = jointErrorStats(joints, {"a4"});
  ASSERT_EQ(s.per_joint_deg.size(), 4u);
  EXPECT_EQ(s.per_joint_deg[0].first, "a1");
  EXPECT_NEAR(s.per_joint_deg[0].second, 5.0, 1e-9);
  EXPECT_NEAR(s.per_joint_deg[1].second, 2.0, 1e-9);
  EXPECT_NEAR(s.per_joint_deg[2].second, -20.0, 1e-9);
  EXPECT_EQ(s.per_joint_deg[3].first, "a5");
  EXPECT_NEAR(s.per_joint_deg[3].second, 10.0, 1e-9);
  ASSERT_EQ(s.unobservable, std::vector<std::string>{"a4"});
  ASSERT_TRUE(s.median_abs_deg && s.max_abs_deg);
  EXPECT_NEAR(*s.median_abs_deg, 7.5, 1e-9);  // |errors| 2 5 10 20
  EXPECT_NEAR(*s.max_abs_deg, 20.0, 1e-9);
}

TEST(JointErrorStats, NothingComparedLeavesTheFiguresAbsent) {
  const JointErrorStats s = jointErrorStats({{"a6", 0.3, 1.0}}, {"a6"});
  EXPECT_TRUE(s.per_joint_deg.empty());
  EXPECT_EQ(s.unobservable, std::vector<std::string>{"a6"});
  EXPECT_FALSE(s.median_abs_deg);
  EXPECT_FALSE(s.max_abs_deg);
}

TEST(PoseError, KnownTranslationAndRotation) {
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(1.0, 2.0, 0.5);
  truth.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (double angle : {0.0, 1e-7, 0.2, 3.1, std::numbers::pi}) {
    Eigen::Isometry3d found = truth;
    found.translation() += Eigen::Vector3d(0.003, -0.004, 0.0);  // 5 mm
    found.linear() = truth.linear() * Eigen::AngleAxisd(angle, Eigen::Vector3d(-2, 1, 0.5).normalized()).toRotationMatrix();
    const PoseError e = poseError(truth, found);
    EXPECT_NEAR(e.translation_m, 0.005, 1e-12);
    EXPECT_NEAR(e.rotation_rad, angle, 1e-9) << angle;
  }
  // The error is the relative rotation, whichever side it is applied on.
  Eigen::Isometry3d found = truth;
  found.linear() = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix() * truth.linear();
  EXPECT_NEAR(poseError(truth, found).rotation_rad, 0.25, 1e-12);
}

// Labels: 0 environment, 1 link, 2 static harness, 3 dynamic harness, 4 clamp, 5 noise.
TEST(ClassScores, ConfusionTableWorkedByHand) {
  LabelConfusion c;
  c.add(1, 1, 50);   // link right
  c.add(1, 2, 10);   // link called static harness
  c.add(2, 2, 30);   // static harness right
  c.add(2, 1, 5);    // static harness called link
  c.add(0, 0, 100);  // environment right
  c.add(0, 3, 5);    // environment called dynamic harness
  c.add(5, 0, 2);    // noise called environment
  EXPECT_EQ(c.total(), 202);

  const auto link = classScores(c, 1);
  ASSERT_TRUE(link);
  EXPECT_EQ(link->tp, 50);
  EXPECT_EQ(link->fp, 5);
  EXPECT_EQ(link->fn, 10);
  EXPECT_DOUBLE_EQ(*link->precision, 50.0 / 55.0);
  EXPECT_DOUBLE_EQ(*link->recall, 50.0 / 60.0);
  EXPECT_DOUBLE_EQ(link->f1, 100.0 / 115.0);
  const double p = *link->precision, r = *link->recall;
  EXPECT_NEAR(link->f1, 2 * p * r / (p + r), 1e-15);  // the harmonic mean

  const auto stat = classScores(c, 2);
  ASSERT_TRUE(stat);
  EXPECT_DOUBLE_EQ(*stat->precision, 0.75);
  EXPECT_DOUBLE_EQ(*stat->recall, 30.0 / 35.0);
  EXPECT_DOUBLE_EQ(stat->f1, 0.8);

  const auto env = classScores(c, 0);
  ASSERT_TRUE(env);
  EXPECT_EQ(env->fp, 2);  // the noise points
  EXPECT_DOUBLE_EQ(*env->precision, 100.0 / 102.0);
  EXPECT_DOUBLE_EQ(*env->recall, 100.0 / 105.0);

  // Predicted but never true: precision 0, recall undefined, F1 0.
  const auto dyn = classScores(c, 3);
  ASSERT_TRUE(dyn);
  EXPECT_EQ(dyn->tp, 0);
  EXPECT_EQ(dyn->fp, 5);
  EXPECT_DOUBLE_EQ(*dyn->precision, 0.0);
  EXPECT_FALSE(dyn->recall);
  EXPECT_DOUBLE_EQ(dyn->f1, 0.0);

  // Neither true nor predicted: absent, not 1 or 0.
  EXPECT_FALSE(classScores(c, 4));

  // True but never predicted: precision undefined, recall 0.
  c.add(4, 0, 3);
  const auto clamp = classScores(c, 4);
  ASSERT_TRUE(clamp);
  EXPECT_FALSE(clamp->precision);
  EXPECT_DOUBLE_EQ(*clamp->recall, 0.0);
  EXPECT_DOUBLE_EQ(clamp->f1, 0.0);
}

TEST(ClosestPointOnTriangle, EveryVoronoiRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  struct Case {
    Eigen::Vector3d p, expected;
  };
  const Case cases[] = {
      {{0.5, 0.5, 1.0}, {0.5, 0.5, 0.0}},    // face, above
      {{0.5, 0.5, -2.0}, {0.5, 0.5, 0.0}},   // face, below
      {{-1, -1, 0.3}, a},                    // vertex a
      {{3, -0.5, 0}, b},                     // vertex b
      {{-0.5, 3, 1}, c},                     // vertex c
      {{1, -1, 0.5}, {1, 0, 0}},             // edge ab
      {{-1, 1.5, 0}, {0, 1.5, 0}},           // edge ac
      {{2, 2, 0}, {1, 1, 0}},                // edge bc
  };
  for (const Case& k : cases) {
    EXPECT_NEAR((closestPointOnTriangle(k.p, a, b, c) - k.expected).norm(), 0.0, 1e-12) << k.p.transpose();
    EXPECT_NEAR(pointTriangleDistance(k.p, a, b, c), (k.p - k.expected).norm(), 1e-12);
  }
  // Degenerate triangles: a segment (collinear) and a point.
  const Eigen::Vector3d p(1, 1, 0);
  EXPECT_NEAR(pointTriangleDistance(p, a, b, Eigen::Vector3d(1, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(pointTriangleDistance(p, a, a, a), std::sqrt(2.0), 1e-12);
}

TEST(PointToMesh, CubeAnalyticDistances) {
  const Mesh cube = makeBox(Eigen::Vector3d(2, 2, 2));  // [-1, 1]^3
  const std::vector<Eigen::Vector3f> points = {
      {3, 0, 0}, {2, 2, 0}, {2, 2, 2}, {0, -1.5f, 0.25f}, {0.5f, 0, 0}, {0, 0, 0}, {1, 1, 1}, {0.2f, 0.9f, -0.3f}};
  const std::vector<double> expected = {2.0, std::sqrt(2.0), std::sqrt(3.0), 0.5, 0.5, 1.0, 0.0, 0.1};
  const std::vector<double> bvh = pointToMeshDistances(points, cube);
  const std::vector<double> brute = pointToMeshDistancesBruteForce(points, cube);
  ASSERT_EQ(bvh.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(bvh[i], expected[i], 1e-6) << i;  // float inputs
    EXPECT_NEAR(brute[i], expected[i], 1e-6) << i;
  }
}

TEST(PointToMesh, BvhMatchesBruteForceOnRandomPointsAndMeshes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A closed surface and a random triangle soup (with slivers and a degenerate triangle).
  Mesh soup;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3d centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(centre + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    soup.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  soup.vertices.push_back({0.3, 0.3, 0.3});
  soup.vertices.push_back({0.5, 0.5, 0.5});
  soup.vertices.push_back({0.7, 0.7, 0.7});
  soup.triangles.emplace_back(1800, 1801, 1802);
  Mesh sphere = makeSphere(0.6, 48, 24);
  sphere.transform(Eigen::Isometry3d(Eigen::Translation3d(0.2, -0.1, 0.05)));
  for (const Mesh* mesh : {&soup, &sphere}) {
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < 3000; ++i) points.push_back((1.5 * Eigen::Vector3d(u(rng), u(rng), u(rng))).cast<float>());
    // Some points in scan order, near the surface and close to each other (the warm start).
    for (int i = 0; i < 500; ++i) {
      const double t = i * 0.01;
      points.push_back(Eigen::Vector3f(float(0.2 + 0.61 * std::cos(t)), float(-0.1 + 0.61 * std::sin(t)), 0.05f));
    }
    const std::vector<double> bvh = pointToMeshDistances(points, *mesh);
    const std::vector<double> brute = pointToMeshDistancesBruteForce(points, *mesh);
    const TriangleBvh tree(*mesh);
    EXPECT_EQ(tree.triangleCount(), mesh->triangles.size());
    EXPECT_GT(tree.nodeCount(), mesh->triangles.size() / 4);
    for (std::size_t i = 0; i < points.size(); ++i) {
      ASSERT_NEAR(bvh[i], brute[i], 1e-12) << "point " << i;
      ASSERT_NEAR(tree.distance(points[i].cast<double>()), brute[i], 1e-12) << "point " << i;
    }
  }
  EXPECT_THROW(TriangleBvh(Mesh{}), std::invalid_argument);
}

TEST(PointToMesh, UpperBoundThatIsTooTightStillGivesTheExactAnswer) {
  const Mesh cube = makeBox(Eigen::Vector3d(2, 2, 2));
  const TriangleBvh tree(cube);
  const Eigen::Vector3d p(4, 0, 0);
  EXPECT_NEAR(tree.distance(p, 3.0), 3.0, 1e-12);  // exact bound
  EXPECT_NEAR(tree.distance(p, 1.0), 3.0, 1e-12);  // wrong bound: falls back to a full search
  EXPECT_NEAR(tree.distance(p, 100.0), 3.0, 1e-12);
}

TEST(PolylineDistances, TwoParallelLines) {
  std::vector<Eigen::Vector3d> a;
  for (int i = 0; i <= 10; ++i) a.emplace_back(i, 0, 0);
  const std::vector<Eigen::Vector3d> b = {{2, 0.5, 0}, {5, 0.5, 0}, {8, 0.5, 0}};
  const std::vector<double> d = pointToPolylineDistances(a, {b});
  ASSERT_EQ(d.size(), 11u);
  for (int i = 0; i <= 10; ++i) {
    const double along = i < 2 ? 2.0 - i : (i > 8 ? i - 8.0 : 0.0);
    EXPECT_NEAR(d[i], std::hypot(along, 0.5), 1e-12) << i;
  }
  // A one-vertex polyline is a point; the nearest of several polylines wins.
  const std::vector<double> e = pointToPolylineDistances({{0, 0, 0}}, {b, {{0, 0, 0.25}}});
  EXPECT_NEAR(e[0], 0.25, 1e-12);
  EXPECT_THROW(pointToPolylineDistances(a, {}), std::invalid_argument);
  EXPECT_NEAR(pointSegmentDistance({1, 1, 0}, {0, 0, 0}, {0, 0, 0}), std::sqrt(2.0), 1e-12);
}

// A straight cylinder harness of radius 20 mm along z; the found one 1 mm off its axis, sampled
// differently, 10 % thicker.
std::vector<CenterlineBranch> straightHarness(int samples, double radius, const Eigen::Vector3d& offset,
                                              double z0 = 0.0, double z1 = 1.0) {
  CenterlineBranch b;
  for (int i = 0; i < samples; ++i) {
    b.centerline.push_back(offset + Eigen::Vector3d(0, 0, z0 + (z1 - z0) * i / (samples - 1)));
    b.radius.push_back(radius);
  }
  return {b};
}

TEST(HarnessMetrics, CylinderTenPercentThicker) {
  const auto truth = straightHarness(21, 0.020, Eigen::Vector3d(0.5, 0.5, 0));
  const auto found = straightHarness(13, 0.022, Eigen::Vector3d(0.501, 0.5, 0));
  const auto rel = summarize(radiusErrorsRelative(truth, found));
  ASSERT_TRUE(rel);
  EXPECT_EQ(rel->count, 21u);
  EXPECT_NEAR(rel->mean, 0.1, 1e-12);
  EXPECT_NEAR(rel->min, 0.1, 1e-12);
  EXPECT_NEAR(rel->max, 0.1, 1e-12);
  const auto over = summarize(centerlineErrorsOverRadius(truth, found));
  ASSERT_TRUE(over);
  EXPECT_NEAR(over->mean, 0.05, 1e-9);  // 1 mm / 20 mm
  EXPECT_NEAR(over->max, 0.05, 1e-9);
  EXPECT_NEAR(meanCenterlineDistance(truth, found), 0.001, 1e-12);

  // Thinner is negative; the radius comes from the nearest found sample.
  std::vector<CenterlineBranch> tapered = straightHarness(3, 0.018, Eigen::Vector3d(0.5, 0.5, 0));
  tapered[0].radius = {0.018, 0.020, 0.030};  // at z = 0, 0.5, 1
  const std::vector<double> r = radiusErrorsRelative(truth, tapered);
  EXPECT_NEAR(r.front(), -0.1, 1e-12);
  EXPECT_NEAR(r[10], 0.0, 1e-12);
  EXPECT_NEAR(r[6], 0.0, 1e-12);   // z = 0.3: nearest sample z = 0.5
  EXPECT_NEAR(r[4], -0.1, 1e-12);  // z = 0.2: nearest sample z = 0
  EXPECT_NEAR(r.back(), 0.5, 1e-12);
}

TEST(HarnessMetrics, BranchedHarnessUsesEveryBranch) {
  // A T: trunk along x, a branch up y from its middle; the found harness has the branch only.
  std::vector<CenterlineBranch> truth(2);
  for (int i = 0; i <= 4; ++i) {
    truth[0].centerline.emplace_back(0.25 * i, 0, 0);
    truth[0].radius.push_back(0.01);
    truth[1].centerline.emplace_back(0.5, 0.25 * i, 0);
    truth[1].radius.push_back(0.01);
  }
  // The branch is thinner; at the junction (0.5, 0, 0) both branches have a sample. A harness
  // compared with itself has no radius error, junction included.
  for (double& r : truth[1].radius) r = 0.005;
  for (double e : radiusErrorsRelative(truth, truth)) EXPECT_DOUBLE_EQ(e, 0.0);
  const std::vector<CenterlineBranch> found = {truth[1]};
  const std::vector<double> d = centerlineErrorsOverRadius(truth, found);
  ASSERT_EQ(d.size(), 10u);
  const std::vector<double> expected_trunk = {50, 25, 0, 25, 50};  // |x - 0.5| / 0.01 (trunk radius)
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(d[i], expected_trunk[i], 1e-9);
    EXPECT_NEAR(d[5 + i], 0.0, 1e-12);
  }
}

// A T whose thin branch (r 10 mm) leaves a thick trunk (r 20 mm); the found tree has the same radii
// but its branch starts 40 mm from the junction, as reconstructed branches do (sections there see
// both tubes). The branch's first truth samples are nearer to the trunk's junction sample than to
// any found branch sample; their radius is still the branch's.
TEST(HarnessMetrics, ARadiusNearAJunctionComesFromTheBranchThatFollowsTheTruth) {
  std::vector<CenterlineBranch> truth(2), found(2);
  for (int i = 0; i <= 100; ++i) {
    truth[0].centerline.emplace_back(0.01 * i, 0, 0);
    truth[0].radius.push_back(0.02);
  }
  for (int i = 0; i <= 50; ++i) {
    truth[1].centerline.emplace_back(0.5, 0.01 * i, 0);
    truth[1].radius.push_back(0.01);
  }
  found[0] = truth[0];
  for (int i = 4; i <= 50; ++i) {
    found[1].centerline.emplace_back(0.5, 0.01 * i, 0);
    found[1].radius.push_back(0.01);
  }
  const std::vector<double> e = radiusErrorsRelative(truth, found);
  ASSERT_EQ(e.size(), 152u);
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(e[i], 0.0, 1e-12) << i;
}

// A tree of two branches, points scanned around three of its samples (one of them where the branch
// leaves the trunk, at the trunk's own sample there): those samples are seen, the others not,
// branch by branch in order; with no point nothing is.
TEST(HarnessMetrics, SeenSamplesAreThoseNearestToSomeScannedPoint) {
  std::vector<CenterlineBranch> tree(2);
  for (int i = 0; i <= 4; ++i) {
    tree[0].centerline.emplace_back(0.1 * i, 0, 0);
    tree[0].radius.push_back(0.01);
    tree[1].centerline.emplace_back(0.2, 0.1 * (i + 1), 0);
    tree[1].radius.push_back(0.01);
  }
  std::vector<Eigen::Vector3f> points;
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * std::numbers::pi * k / 8;
    const Eigen::Vector3d around(0, 0.01 * std::cos(a), 0.01 * std::sin(a));
    points.push_back((Eigen::Vector3d(0.01, 0, 0) + around).cast<float>());      // trunk sample 0
    points.push_back((Eigen::Vector3d(0.2, -0.005, 0) + 0.5 * around).cast<float>());  // trunk sample 2
    points.push_back((Eigen::Vector3d(0.2, 0.3, 0) + 0.5 * around.reverse()).cast<float>());  // branch sample 2
  }
  const std::vector<bool> seen = seenCenterlineSamples(tree, points);
  EXPECT_EQ(seen, (std::vector<bool>{true, false, true, false, false, false, false, true, false, false}));
  EXPECT_EQ(seenCenterlineSamples(tree, {}), std::vector<bool>(10, false));
  EXPECT_THROW(seenCenterlineSamples({}, points), std::invalid_argument);
}

TEST(HarnessMetrics, MatchingTakesTheSmallestMeanDistanceAndGates) {
  const auto t0 = straightHarness(11, 0.02, Eigen::Vector3d(0, 0, 0));
  const auto t1 = straightHarness(11, 0.02, Eigen::Vector3d(1, 0, 0));
  const auto t2 = straightHarness(11, 0.02, Eigen::Vector3d(5, 5, 0));  // nothing found near it
  const auto f_near1 = straightHarness(7, 0.02, Eigen::Vector3d(1.002, 0, 0));
  const auto f_between = straightHarness(7, 0.02, Eigen::Vector3d(0.1, 0, 0));  // closest to t0
  const auto f_far = straightHarness(7, 0.02, Eigen::Vector3d(-3, 0, 0));
  const auto m = matchHarnesses({t0, t1, t2}, {f_near1, f_far, f_between}, 0.25);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].truth, 0u);
  ASSERT_TRUE(m[0].found);
  EXPECT_EQ(*m[0].found, 2u);
  EXPECT_NEAR(m[0].mean_distance_m, 0.1, 1e-12);
  ASSERT_TRUE(m[1].found);
  EXPECT_EQ(*m[1].found, 0u);
  EXPECT_NEAR(m[1].mean_distance_m, 0.002, 1e-12);
  EXPECT_FALSE(m[2].found);
  // One found harness between two truths goes to the nearer one only.
  const auto one = matchHarnesses({t0, t1}, {straightHarness(5, 0.02, Eigen::Vector3d(0.7, 0, 0))}, 1.0);
  EXPECT_FALSE(one[0].found);
  ASSERT_TRUE(one[1].found);
  EXPECT_EQ(*one[1].found, 0u);
}

TEST(HarnessMetrics, RejectsMismatchedRadiiAndEmptyCenterlines) {
  auto bad = straightHarness(5, 0.02, Eigen::Vector3d::Zero());
  bad[0].radius.pop_back();
  const auto good = straightHarness(5, 0.02, Eigen::Vector3d::Zero());
  EXPECT_THROW(radiusErrorsRelative(bad, good), std::invalid_argument);
  EXPECT_THROW(radiusErrorsRelative(good, {}), std::invalid_argument);
  auto zero = good;
  zero[0].radius[2] = 0.0;
  EXPECT_THROW(centerlineErrorsOverRadius(zero, good), std::invalid_argument);
}

}  // namespace
}  // namespace twin
