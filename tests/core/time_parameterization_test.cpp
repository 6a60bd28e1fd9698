#include "twin/core/time_parameterization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motion_test_support.h"

namespace twin {
namespace {

using ::testing::HasSubstr;
using test::inputErrorOf;

constexpr double kDeg = M_PI / 180.0;

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(Eigen::Index(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(PtpProfile, SingleJointTrapezoidHasDurationDOverVPlusVOverA) {
  const double d = M_PI / 2, v = 2.0, a = 4.0;  // d > v^2 / a: the cruise speed is reached
  const PtpProfile p = planPtp(vec({0.0}), vec({d}), vec({v}), vec({a}));
  EXPECT_FALSE(p.triangular);
  EXPECT_NEAR(p.duration_s, d / v + v / a, 1e-12);
  EXPECT_NEAR(p.accel_time_s, v / a, 1e-12);
  EXPECT_NEAR(p.velocity(p.duration_s / 2)[0], v, 1e-12);
  EXPECT_NEAR(p.acceleration(0.1)[0], a, 1e-12);
  EXPECT_NEAR(p.acceleration(p.duration_s - 0.1)[0], -a, 1e-12);
  EXPECT_EQ(p.position(p.duration_s)[0], d);
  EXPECT_EQ(p.position(0.0)[0], 0.0);
}

TEST(PtpProfile, SingleJointTriangleHasDurationTwoSqrtDOverA) {
  const double d = 10 * kDeg, v = 2.0, a = 4.0;  // d < v^2 / a: no cruise
  const PtpProfile p = planPtp(vec({1.0}), vec({1.0 - d}), vec({v}), vec({a}));
  EXPECT_TRUE(p.triangular);
  EXPECT_NEAR(p.duration_s, 2 * std::sqrt(d / a), 1e-12);
  // Peak at half time, sqrt(d a) < v; the move is downwards.
  EXPECT_NEAR(p.velocity(p.duration_s / 2)[0], -std::sqrt(d * a), 1e-12);
  EXPECT_LT(std::sqrt(d * a), v);
  EXPECT_EQ(p.position(p.duration_s)[0], 1.0 - d);
}

TEST(PtpProfile, PositionVelocityAndAccelerationAreConsistent) {
  const PtpProfile p = planPtp(vec({0.0, 0.5}), vec({1.0, -0.3}), vec({1.0, 2.0}), vec({3.0, 1.0}));
  // Central differences of position() give velocity(), of velocity() give acceleration(), away
  // from the phase switches; positions are continuous across them.
  const double h = 1e-6;
  for (double t = 0.013; t < p.duration_s; t += 0.0371) {
    if (std::abs(t - p.accel_time_s) < 1e-4 || std::abs(t - p.cruise_end_s) < 1e-4) continue;
    const Eigen::VectorXd fd_v = (p.position(t + h) - p.position(t - h)) / (2 * h);
    const Eigen::VectorXd fd_a = (p.velocity(t + h) - p.velocity(t - h)) / (2 * h);
    EXPECT_LT((fd_v - p.velocity(t)).norm(), 1e-6) << "t = " << t;
    EXPECT_LT((fd_a - p.acceleration(t)).norm(), 1e-5) << "t = " << t;
  }
  for (double ts : {p.accel_time_s, p.cruise_end_s}) {
    EXPECT_LT((p.position(ts + 1e-12) - p.position(ts - 1e-12)).norm(), 1e-9);
  }
  // Integrating the velocity (trapezoidal rule, fine steps) gives back the distance.
  Eigen::VectorXd travelled = Eigen::VectorXd::Zero(2);
  const int n = 200000;
  const double dt = p.duration_s / n;
  for (int k = 0; k < n; ++k) {
    travelled += 0.5 * dt * (p.velocity(k * dt) + p.velocity((k + 1) * dt));
  }
  EXPECT_LT((travelled - p.delta).norm(), 1e-6);
}

// The joint whose velocity limit binds and the joint whose acceleration limit binds differ; taking
// the phase timing of the slowest joint alone would overload the other joint's acceleration.
TEST(PtpProfile, SynchronizationRespectsEveryJointAndIsMinimal) {
  const Eigen::VectorXd d = vec({1.0, 0.1}), v = vec({1.0, 10.0}), a = vec({100.0, 1.0});
  const PtpProfile p = planPtp(Eigen::VectorXd::Zero(2), d, v, a);
  // Joint 0 alone: 1.01 s with t_a = 0.01 s; joint 1 would then need 10 rad/s^2.
  EXPECT_NEAR(p.duration_s, 1.1, 1e-12);
  EXPECT_NEAR(p.accel_time_s, 0.1, 1e-12);
  for (int i = 0; i < 2; ++i) {
    const double peak_v = std::abs(p.velocity(p.duration_s / 2)[i]);
    const double peak_a = std::abs(p.acceleration(p.accel_time_s / 2)[i]);
    EXPECT_LE(peak_v, v[i] * (1 + 1e-12));
    EXPECT_LE(peak_a, a[i] * (1 + 1e-12));
  }
  // Brute-force oracle: scan the cruise end c; for each, the smallest shared acceleration time
  // that keeps every joint within both limits; keep the fastest feasible total.
  double best = INFINITY;
  for (double c = 1e-3; c < 3.0; c += 1e-5) {
    bool ok = true;
    double ta = 0.0;
    for (int i = 0; i < 2; ++i) {
      ok = ok && d[i] / c <= v[i];                 // peak speed d / c
      ta = std::max(ta, d[i] / (a[i] * c));        // acceleration d / (c ta)
    }
    if (ok && ta <= c) best = std::min(best, c + ta);
  }
  EXPECT_NEAR(p.duration_s, best, 1e-4);
  EXPECT_LE(p.duration_s, best + 1e-12);
}

TEST(PtpProfile, NothingToMoveTakesNoTimeAndBadLimitsAreRefused) {
  const PtpProfile p = planPtp(vec({0.3, 0.1}), vec({0.3, 0.1}), vec({0.0, 1.0}), vec({0.0, 1.0}));
  EXPECT_EQ(p.duration_s, 0.0);
  EXPECT_EQ(p.position(0.0), vec({0.3, 0.1}));
  EXPECT_THROW(planPtp(vec({0.0}), vec({1.0}), vec({0.0}), vec({1.0})), std::invalid_argument);
  EXPECT_THROW(planPtp(vec({0.0}), vec({1.0}), vec({1.0}), vec({-1.0})), std::invalid_argument);
  EXPECT_THROW(planPtp(vec({0.0}), vec({1.0, 2.0}), vec({1.0}), vec({1.0})),
               std::invalid_argument);
}

const char* kProgram = R"(program: demo
start_deg: {a1: 0, a2: 0, e1: 0, a3: 0}
steps:
  - ptp: {a1: 90}
    velocity: 0.5
    acceleration: 0.25
  - wait: 0.75
  - ptp: {a1: -100, a2: -110, e1: 400, a3: 300}
  - ptp: {a2: -100}
    velocity: 0.2
  - ptp: {a2: -100}
  - ptp: {a1: 160, e1: 10}
    acceleration: 0.6
)";

TEST(PlanProgram, SingleJointMoveWithFractionsMatchesTheFormula) {
  const RobotModel robot = test::trajectoryTestRobot();
  const TimedProgram tp = planProgram(parseProgram(kProgram, "p.yaml", robot), robot);
  ASSERT_EQ(tp.steps.size(), 6u);
  // a1: 90 deg at v = 0.5 * 2 rad/s, a = 0.25 * 4 rad/s^2: d = 1.5708 > v^2/a = 1 -> trapezoid.
  const double d = M_PI / 2, v = 1.0, a = 1.0;
  EXPECT_NEAR(tp.steps[0].end_s, d / v + v / a, 1e-12);
  EXPECT_NEAR(tp.steps[1].end_s - tp.steps[1].begin_s, 0.75, 1e-15);
  EXPECT_EQ(tp.steps[4].end_s, tp.steps[4].begin_s);  // already at the target: no time
  for (std::size_t i = 1; i < tp.steps.size(); ++i) {
    EXPECT_EQ(tp.steps[i].begin_s, tp.steps[i - 1].end_s);
  }
  EXPECT_EQ(tp.duration(), tp.steps.back().end_s);
}

TEST(PlanProgram, EveryMoveEndsExactlyOnItsTargetWithAllJointsTogether) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Program program = parseProgram(kProgram, "p.yaml", robot);
  const TimedProgram tp = planProgram(program, robot);
  Eigen::VectorXd expected = programStart(program, robot, Eigen::VectorXd());
  for (const TimedStep& ts : tp.steps) {
    const ProgramStep& step = program.steps[std::size_t(ts.step)];
    if (step.kind == ProgramStep::Kind::kPtp) expected = applyJointValues(expected, step.target);
    EXPECT_EQ(tp.position(ts.end_s), expected) << "step " << ts.step;
    if (ts.end_s == ts.begin_s) continue;
    // Same phase timing: every moving joint has covered the same fraction of its distance.
    const PtpProfile& p = ts.profile;
    for (double f : {0.1, 0.37, 0.5, 0.81, 0.99}) {
      const double t = f * p.duration_s;
      const Eigen::VectorXd q = p.position(t);
      double fraction = -1.0;
      for (Eigen::Index k = 0; k < q.size(); ++k) {
        if (p.delta[k] == 0.0) {
          EXPECT_EQ(q[k], p.start[k]);
          continue;
        }
        const double fk = (q[k] - p.start[k]) / p.delta[k];
        if (fraction < 0) fraction = fk;
        EXPECT_NEAR(fk, fraction, 1e-12) << "step " << ts.step << " joint " << k;
      }
    }
    // Still at zero speed at both ends.
    EXPECT_EQ(p.velocity(0.0).norm(), 0.0);
    EXPECT_EQ(p.velocity(p.duration_s).norm(), 0.0);
  }
}

TEST(PlanProgram, AnalyticLimitsAreNeverExceededAndOneIsReached) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Program program = parseProgram(kProgram, "p.yaml", robot);
  const TimedProgram tp = planProgram(program, robot);
  for (const TimedStep& ts : tp.steps) {
    const ProgramStep& step = program.steps[std::size_t(ts.step)];
    if (step.kind != ProgramStep::Kind::kPtp || ts.end_s == ts.begin_s) continue;
    double v_use = 0.0, a_use = 0.0;  // highest fraction of a limit any joint uses
    for (double t = 0.0; t <= ts.profile.duration_s; t += ts.profile.duration_s / 997) {
      const Eigen::VectorXd vel = ts.profile.velocity(t), acc = ts.profile.acceleration(t);
      for (int k = 0; k < robot.dof(); ++k) {
        const JointLimits& lim = robot.joints[std::size_t(robot.actuated_joints[k])].limits;
        const double vmax = step.velocity_fraction * lim.velocity;
        const double amax = step.acceleration_fraction * lim.acceleration;
        EXPECT_LE(std::abs(vel[k]), vmax * (1 + 1e-12));
        EXPECT_LE(std::abs(acc[k]), amax * (1 + 1e-12));
        v_use = std::max(v_use, std::abs(vel[k]) / vmax);
        a_use = std::max(a_use, std::abs(acc[k]) / amax);
      }
    }
    // Minimal time: some joint runs at its acceleration limit, and a trapezoid at its speed limit.
    EXPECT_NEAR(a_use, 1.0, 1e-12) << "step " << ts.step;
    if (!ts.profile.triangular) {
      EXPECT_NEAR(v_use, 1.0, 1e-9) << "step " << ts.step;
    }
  }
}

TEST(PlanProgram, SampledTrajectoryStaysWithinLimitsByFiniteDifferences) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Program program = parseProgram(kProgram, "p.yaml", robot);
  const TimedProgram tp = planProgram(program, robot);
  for (double dt : {0.004, 0.0137, 0.1}) {
    SCOPED_TRACE(dt);
    const Trajectory tr = tp.sample(dt);
    EXPECT_EQ(tr.times.back(), tp.duration());
    EXPECT_EQ(tr.positions.back(), tp.position(tp.duration()));
    EXPECT_EQ(tr.times.size(), std::size_t(std::ceil(tp.duration() / dt)) + 1);
    for (std::size_t i = 1; i + 1 < tr.times.size(); ++i) {
      EXPECT_NEAR(tr.times[i] - tr.times[i - 1], dt, 1e-12);
    }
    // Mean-value theorem: a chord is never steeper than the profile's peak, so the sampled
    // speeds are within the URDF limits (the fastest step uses the full limits).
    TrajectoryCheckOptions strict;
    strict.velocity_tolerance = 1e-12;
    EXPECT_NO_THROW(tr.validate(robot, "sampled", strict));
    for (std::size_t i = 1; i + 1 < tr.times.size(); ++i) {
      const double h0 = tr.times[i] - tr.times[i - 1], h1 = tr.times[i + 1] - tr.times[i];
      const Eigen::VectorXd acc =
          2.0 * ((tr.positions[i + 1] - tr.positions[i]) / h1 -
                 (tr.positions[i] - tr.positions[i - 1]) / h0) / (h0 + h1);
      for (int k = 0; k < robot.dof(); ++k) {
        const double amax = robot.joints[std::size_t(robot.actuated_joints[k])].limits.acceleration;
        EXPECT_LE(std::abs(acc[k]), amax * (1 + 1e-6) + 1e-9) << "t = " << tr.times[i];
      }
    }
  }
}

TEST(PlanProgram, WaitsHoldPositionAndScanStateFillsTheStart) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Program program = parseProgram(
      "program: w\nsteps:\n  - wait: 2\n  - ptp: {a2: 20}\n  - wait: 1\n", "w.yaml", robot);
  Eigen::VectorXd scan = vec({0.5, 0.1, 0.2, -1.0});
  const TimedProgram tp = planProgram(program, robot, scan);
  // No start_deg: the program starts at its first PTP target, so the move takes no time.
  Eigen::VectorXd target = scan;
  target[1] = 20 * kDeg;
  EXPECT_EQ(tp.start, target);
  EXPECT_EQ(tp.duration(), 3.0);
  const Trajectory tr = tp.sample(0.25);
  ASSERT_EQ(tr.size(), 13u);
  for (const auto& q : tr.positions) EXPECT_EQ(q, target);
}

TEST(PlanProgram, ErrorsNameTheProgramLine) {
  RobotModel robot = test::trajectoryTestRobot();
  robot.joints[1].limits.velocity = 0.0;  // a2 cannot move
  const Program program =
      parseProgram("program: z\nsteps:\n  - ptp: {a1: 10}\n  - ptp: {a2: 10}\n", "z.yaml", robot);
  const InputError e = inputErrorOf([&] { planProgram(program, robot); });
  EXPECT_EQ(e.file(), "z.yaml");
  EXPECT_EQ(e.where(), "line 4");
  EXPECT_EQ(e.field(), "a2");
  EXPECT_THAT(e.what(), HasSubstr("hand_robot.urdf"));

  const RobotModel good = test::trajectoryTestRobot();
  const Program long_wait = parseProgram("program: l\nsteps: [{wait: 80000}]\n", "l.yaml", good);
  const InputError too_many = inputErrorOf([&] {
    programTrajectory(long_wait, good, {.sample_dt_s = 1e-3, .max_samples = 1'000'000});
  });
  EXPECT_EQ(too_many.file(), "l.yaml");
  EXPECT_THAT(too_many.what(), HasSubstr("80000 s"));
}

}  // namespace
}  // namespace twin
