// Clearance along a motion against analytic answers: a box swung past a plane at a known closest
// approach, and a fast swing through a thin sheet that naive sampling at the program's 10 ms
// steps jumps over. Both methods (fast and the exhaustive reference) must agree.
#include <gtest/gtest.h>

#include <cmath>

#include "collision/clearance_sampling.h"
#include "collision/collision_scene.h"
#include "collision/interference_events.h"
#include "collision_test_scenes.h"

namespace twin {
namespace {

struct SwingRun {
  ClearanceTimeline timeline;
  std::vector<InterferenceEvent> events;
};

SwingRun swing(CollisionScene& scene, double q0, double speed, double duration, bool exhaustive, double margin) {
  const SceneStateAt at = [&](double t) {
    SceneState s;
    s.q.push_back(Eigen::VectorXd::Constant(1, q0 + speed * t));
    return s;
  };
  SceneMotion motion;
  motion.joint_speed_max.push_back(Eigen::VectorXd::Constant(1, std::abs(speed)));
  ClearanceSamplingParams p;
  p.tolerance_m = 0.005;
  p.safety_margin_m = margin;
  p.exhaustive = exhaustive;
  SwingRun run;
  run.timeline = sampleClearance(scene, at, 0.0, duration, motion, p);
  const DistanceMethod method = exhaustive ? DistanceMethod::kExact : DistanceMethod::kFast;
  InterferenceParams ip;
  ip.safety_margin_m = margin;
  run.events = findInterferenceEvents(run.timeline, scene, [&](int pair, double t) {
    scene.setState(at(t));
    return scene.clearance(pair, method, INFINITY);
  }, ip);
  return run;
}

int environmentPairOf(const CollisionScene& scene, const std::string& name) {
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
    if (scene.pairs()[p].b == kEnvironmentObject && scene.ref(scene.pairs()[p].a).name == name) return int(p);
  }
  return -1;
}

TEST(ClearanceEvents, BoxPassesAPlaneAtTheAnalyticClearance) {
  // The arm box (edge 0.1 at radius 1) swings about z through q in [-0.6, 0.6]; a wall of points at
  // x = X0. Its farthest corner reaches x = sqrt(1.05^2 + 0.05^2), so the clearance is X0 minus that.
  const double X0 = 1.08;
  std::vector<Eigen::Vector3f> points;
  test::addSheet(points, {X0, -0.5, -0.3}, {0, 1.0, 0}, {0, 0, 0.6}, 0.002);
  const EnvironmentDistanceField field(points);
  SceneDescription desc;
  desc.robots.push_back({"r1", test::swingArm(), Eigen::Isometry3d::Identity(), ""});
  CollisionScene scene(desc, &field);
  const double expected = X0 - std::sqrt(1.05 * 1.05 + 0.05 * 0.05);  // 0.02880 m
  for (bool exhaustive : {false, true}) {
    const SwingRun run = swing(scene, -0.6, 1.0, 1.2, exhaustive, 0.05);
    const int pair = environmentPairOf(scene, "arm");
    ASSERT_GE(pair, 0);
    ASSERT_EQ(run.events.size(), 1u) << "exhaustive " << exhaustive;
    const InterferenceEvent& e = run.events[0];
    EXPECT_EQ(e.pair, pair);
    EXPECT_EQ(e.kind, InterferenceKind::kNearMiss);
    EXPECT_EQ(e.a.kind, ObjectKind::kLink);
    EXPECT_EQ(e.b.kind, ObjectKind::kEnvironment);
    // The corner at angle phi = atan(0.05 / 1.05) is outermost when q = -phi, i.e. at t = 0.6 - phi,
    // and again (the other corner) at q = +phi; the minimum is the same at both.
    EXPECT_NEAR(e.min_clearance_m, expected, 2e-4);
    const double phi = std::atan2(0.05, 1.05);
    const double t_min = std::min(std::abs(e.time_of_min_s - (0.6 - phi)), std::abs(e.time_of_min_s - (0.6 + phi)));
    EXPECT_LT(t_min, 0.01);
    EXPECT_NEAR(e.witness_b.x(), X0, 1e-6);
    EXPECT_NEAR((e.witness_a - e.witness_b).norm(), e.min_clearance_m, 1e-6);
    EXPECT_LT(e.start_s, e.time_of_min_s);
    EXPECT_GT(e.end_s, e.time_of_min_s);
    // Crossing times: the clearance is X0 - max corner x; the margin is crossed where that is 0.05.
    EXPECT_GT(e.start_s, 0.0);
    EXPECT_LT(e.end_s, 1.2);
  }
}

TEST(ClearanceEvents, FastSwingThroughAThinSheetIsFoundWhereNaiveSamplingMissesIt) {
  // A single sheet of points in the plane y = 0 (x in [0.8, 1.3], z in [-0.2, 0.2]); the arm swings
  // at 20 rad/s (tip ~21 m/s) from q = -0.5. Sampled every 10 ms, q = -0.5 + 0.2 k never comes
  // within 0.1 rad of the sheet: the box (half edge 0.05 at radius 1) is always clear of it.
  std::vector<Eigen::Vector3f> points;
  test::addSheet(points, {0.8, 0.0, -0.2}, {0.5, 0, 0}, {0, 0, 0.4}, 0.003);
  const EnvironmentDistanceField field(points);
  SceneDescription desc;
  desc.robots.push_back({"r1", test::swingArm(), Eigen::Isometry3d::Identity(), ""});
  CollisionScene scene(desc, &field);
  const int pair = environmentPairOf(scene, "arm");
  ASSERT_GE(pair, 0);
  double naive_min = INFINITY;
  for (int k = 0; k <= 5; ++k) {
    SceneState s;
    s.q.push_back(Eigen::VectorXd::Constant(1, -0.5 + 20.0 * 0.01 * k));
    scene.setState(s);
    naive_min = std::min(naive_min, scene.clearance(pair, DistanceMethod::kExact, INFINITY).clearance);
  }
  EXPECT_GT(naive_min, 0.03);  // naive sampling sees no contact at all
  for (bool exhaustive : {false, true}) {
    const SwingRun run = swing(scene, -0.5, 20.0, 0.05, exhaustive, 0.02);
    EXPECT_LE(run.timeline.step_s * run.timeline.max_relative_speed_mps, 0.005 + 1e-12);
    ASSERT_EQ(run.events.size(), 1u) << "exhaustive " << exhaustive;
    const InterferenceEvent& e = run.events[0];
    EXPECT_EQ(e.kind, InterferenceKind::kCollision);
    EXPECT_LT(e.min_clearance_m, 0.0);  // sheet points inside the box
    // The box centre crosses the sheet at q = 0, t = 0.025 s.
    EXPECT_NEAR(e.time_of_min_s, 0.025, 0.002);
    EXPECT_LT(e.start_s, 0.025);
    EXPECT_GT(e.end_s, 0.025);
  }
}

TEST(ClearanceEvents, StepBoundsTheMotionOfTheFastestPoint) {
  SceneDescription desc;
  desc.robots.push_back({"r1", test::swingArm(1.0, 0.1, true), Eigen::Isometry3d::Identity(), ""});
  CollisionScene scene(desc, nullptr);
  // tip box: farthest point from j1 is at radius 1 + 0.2 + 0.05 (+ corner); joint j2 at radius 1.
  std::vector<Eigen::VectorXd> speed{Eigen::Vector2d(2.0, 3.0)};
  const int tip = scene.findObject("tip");
  ASSERT_GE(tip, 0);
  const double v = scene.pointSpeedBound(tip, speed, 0.0);
  const double reach_j2 = std::sqrt(0.25 * 0.25 + 0.05 * 0.05 * 2);  // tip's farthest vertex from j2
  EXPECT_GE(v, 2.0 * (1.0 + reach_j2) + 3.0 * reach_j2 - 1e-9);       // a true bound...
  EXPECT_LE(v, 2.0 * (1.0 + reach_j2) + 3.0 * reach_j2 + 1e-6);       // ...and not a loose one
}

}  // namespace
}  // namespace twin
