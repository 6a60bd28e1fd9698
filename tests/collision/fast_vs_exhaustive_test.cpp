// The acceptance check of the fast path on the scenario program: scenarios/demo's weld_fixture on
// HarnessTwin's ht_r6 robot (scan pose = truth pose) against point-sampled copies of the demo
// cell's fixture table and part (the program brings the forearm close to the part), with the
// robot's self pairs. Every event of the exhaustive reference (dense sampling, k-d tree only, no
// distance field) must be found by the fast path, each one's minimum within 1 mm (collision depths
// too), and the fast path must report nothing the reference does not see within the tolerance.
// program.h first: <signal.h> (pulled in by gtest here) defines a si_value macro.
#include "twin/core/program.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>

#include "collision/clearance_sampling.h"
#include "collision/collision_scene.h"
#include "collision/interference_events.h"
#include "collision/joint_speed_spans.h"
#include "collision_test_scenes.h"
#include "test_paths.h"
#include "twin/core/robot_loader.h"
#include "twin/core/time_parameterization.h"

namespace twin {
namespace {

struct Result {
  ClearanceTimeline timeline;
  std::vector<InterferenceEvent> events;
};

// The scenario cell and program, with per-span speed bounds (the ones `twin check` uses): the fast
// path steps by them, the reference's fixed step comes from the fastest span of its window.
struct DemoFixtureCell {
  RobotModel robot = test::demoRobot();
  TimedProgram timed = planProgram(loadProgram(test::sourceDir() / "scenarios/demo/programs/weld_fixture.yaml", robot), robot);
  EnvironmentDistanceField field{fixturePoints(), test::demoFieldParams()};
  CollisionScene scene{description(robot), &field};
  SceneMotion motion = speedBounds(timed, robot);
  SceneStateAt at = [this](double t) {
    SceneState s;
    s.q.push_back(timed.position(t));
    return s;
  };

  static std::vector<Eigen::Vector3f> fixturePoints() {
    std::vector<Eigen::Vector3f> points;
    test::addDemoFixture(points, 0.0, 0.01, 0.008);
    return points;
  }
  static SceneDescription description(const RobotModel& robot) {
    SceneDescription desc;
    desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
    return desc;
  }
  static SceneMotion speedBounds(const TimedProgram& timed, const RobotModel& robot) {
    SceneMotion motion;
    Eigen::VectorXd vmax = Eigen::VectorXd::Zero(robot.dof());
    for (const TimedStep& s : timed.steps) {
      if (s.profile.cruise_end_s > 0) vmax = vmax.cwiseMax(s.profile.delta.cwiseAbs() / s.profile.cruise_end_s);
    }
    motion.joint_speed_max.push_back(vmax * (1 + 1e-9));
    for (const JointSpeedSpan& js : programJointSpeedSpans(timed)) motion.spans.push_back({js.t0_s, js.t1_s, {js.speed}, {}, {js.velocity}});
    return motion;
  }
};

TEST(FastVsExhaustive, ScenarioProgramEventsAgree) {
  DemoFixtureCell cell;
  CollisionScene& scene = cell.scene;
  const TimedProgram& timed = cell.timed;
  const SceneMotion& motion = cell.motion;
  const SceneStateAt& at = cell.at;
  const double margin = 0.05, tolerance = 0.02;
  auto run = [&](bool exhaustive, double t0, double t1) {
    ClearanceSamplingParams p;
    p.tolerance_m = tolerance;
    p.safety_margin_m = margin;
    p.exhaustive = exhaustive;
    Result r;
    r.timeline = sampleClearance(scene, at, t0, t1, motion, p);
    const DistanceMethod method = exhaustive ? DistanceMethod::kExact : DistanceMethod::kFast;
    InterferenceParams ip;
    ip.safety_margin_m = margin;
    r.events = findInterferenceEvents(r.timeline, scene, [&](int pair, double t) {
      scene.setState(at(t));
      return scene.clearance(pair, method, INFINITY);
    }, ip);
    return r;
  };
  // The whole program on the fast path, then both methods on the half second around its deepest event
  // (the reference is too slow for the whole program in a test).
  const Result whole = run(false, 0.0, timed.duration());
  ASSERT_FALSE(whole.events.empty()) << "the scenario must produce events to compare";
  double t_worst = whole.events[0].time_of_min_s, worst = whole.events[0].min_clearance_m;
  for (const auto& e : whole.events) {
    if (e.min_clearance_m < worst) worst = e.min_clearance_m, t_worst = e.time_of_min_s;
  }
  const double w0 = std::max(0.0, t_worst - 0.25), w1 = std::min(timed.duration(), t_worst + 0.25);
  const Result fast = run(false, w0, w1);
  const Result reference = run(true, w0, w1);
  ASSERT_FALSE(reference.events.empty());
  EXPECT_LT(fast.timeline.times_s.size(), reference.timeline.times_s.size());
  for (const InterferenceEvent& r : reference.events) {
    const InterferenceEvent* match = nullptr;
    for (const InterferenceEvent& f : fast.events) {
      if (f.pair == r.pair && f.start_s <= r.end_s + 1e-9 && f.end_s >= r.start_s - 1e-9) match = &f;
    }
    ASSERT_NE(match, nullptr) << "missed: " << r.a.name << " - " << r.b.name << " at " << r.time_of_min_s;
    EXPECT_EQ(match->kind, r.kind) << r.a.name << " - " << r.b.name;
    // The minimum within 1 mm, near misses and collisions alike (a collision's depth is the deepest
    // scan point's inside the link, exact in both methods).
    EXPECT_NEAR(match->min_clearance_m, r.min_clearance_m, 1e-3) << r.a.name << " - " << r.b.name;
  }
  for (const InterferenceEvent& f : fast.events) {
    bool seen = false;
    for (const InterferenceEvent& r : reference.events) {
      seen = seen || (f.pair == r.pair && f.start_s <= r.end_s + 1e-9 && f.end_s >= r.start_s - 1e-9);
    }
    // Only a dip that stays within the tolerance of the margin may be seen by one method alone.
    if (!seen) {
      EXPECT_GT(f.min_clearance_m, margin - tolerance) << f.a.name << " - " << f.b.name;
    }
  }
}

// The blocks of time are sampled in parallel: one thread or two give the same timeline, value for
// value. And the exhaustive reference, whose samples are the fixed steps whatever the blocks, is the
// same with one block as with many.
TEST(ClearanceSampling, ParallelBlocksGiveTheSameTimelineWithAnyThreadCount) {
  DemoFixtureCell cell;
  auto sample = [&](int threads, bool exhaustive, double block_s, double t1) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    ClearanceSamplingParams p;
    p.tolerance_m = 0.02;
    p.exhaustive = exhaustive;
    p.block_s = block_s;
    return sampleClearance(cell.scene, cell.at, 0.0, t1, cell.motion, p);
  };
  auto expectSame = [](const ClearanceTimeline& a, const ClearanceTimeline& b) {
    ASSERT_EQ(a.times_s, b.times_s);
    EXPECT_EQ(a.clearance, b.clearance);
    EXPECT_EQ(a.exact, b.exact);
    EXPECT_EQ(a.time_of_min_s, b.time_of_min_s);
    EXPECT_EQ(a.measurements, b.measurements);
    ASSERT_EQ(a.at_min.size(), b.at_min.size());
    for (std::size_t p = 0; p < a.at_min.size(); ++p) {
      EXPECT_EQ(a.at_min[p].clearance, b.at_min[p].clearance);
      EXPECT_EQ(a.at_min[p].witness_a, b.at_min[p].witness_a);
    }
  };
  const double duration = cell.timed.duration();
  ASSERT_GT(duration, 4.0 * ClearanceSamplingParams{}.block_s);  // several blocks
  const ClearanceTimeline one = sample(1, false, ClearanceSamplingParams{}.block_s, duration);
  expectSame(one, sample(2, false, ClearanceSamplingParams{}.block_s, duration));
  // Every pair is measured at each block's start, so the blocks are visible in the count.
  EXPECT_GT(one.measurements, sample(1, false, 0.0, duration).measurements);
  const double window = std::min(duration, 0.25);  // the reference is slow
  expectSame(sample(1, true, 0.0, window), sample(2, true, 0.1, window));
}

// A motion that needs more samples than max_samples is refused with the limit named, from
// whichever block runs past it, adaptive or exhaustive.
TEST(ClearanceSampling, RefusesAMotionThatNeedsMoreThanMaxSamples) {
  DemoFixtureCell cell;
  for (bool exhaustive : {false, true}) {
    ClearanceSamplingParams p;
    p.exhaustive = exhaustive;
    p.max_samples = 100;
    try {
      sampleClearance(cell.scene, cell.at, 0.0, cell.timed.duration(), cell.motion, p);
      ADD_FAILURE() << "accepted, exhaustive " << exhaustive;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("100"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace twin
