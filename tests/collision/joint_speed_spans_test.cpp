// Per-span joint speed bounds of the scenario program against brute force: the joint velocities
// on a dense sweep never exceed their span's bound, and in every moving span some sample comes
// close to it (the bound is the profile's own peak over the span, not a global one).
#include "twin/core/program.h"

#include <gtest/gtest.h>

#include "collision/joint_speed_spans.h"
#include "test_paths.h"
#include "twin/core/robot_loader.h"
#include "twin/core/time_parameterization.h"

namespace twin {
namespace {

TEST(JointSpeedSpans, BoundTheScenarioProgramTightly) {
  RobotLoadOptions lo;
  lo.load_visual = false;
  const RobotModel robot = loadRobotModel(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf", lo);
  const TimedProgram timed = planProgram(loadProgram(test::sourceDir() / "scenarios/demo/programs/weld_fixture.yaml", robot), robot);
  const std::vector<JointSpeedSpan> spans = programJointSpeedSpans(timed, 0.05);
  ASSERT_FALSE(spans.empty());
  EXPECT_DOUBLE_EQ(spans.front().t0_s, 0.0);
  EXPECT_NEAR(spans.back().t1_s, timed.duration(), 1e-12);
  int still = 0;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    const JointSpeedSpan& s = spans[k];
    if (k > 0) {
      EXPECT_NEAR(s.t0_s, spans[k - 1].t1_s, 1e-12);  // contiguous
    }
    if (s.speed.maxCoeff() > 0.0) {
      EXPECT_LE(s.t1_s - s.t0_s, 0.05 + 1e-12);  // waits are one span
    }
    Eigen::VectorXd seen = Eigen::VectorXd::Zero(robot.dof());
    for (int i = 0; i <= 200; ++i) {
      const double t = s.t0_s + (s.t1_s - s.t0_s) * i / 200.0;
      const Eigen::VectorXd qdot = timed.velocity(t);
      const Eigen::VectorXd v = qdot.cwiseAbs();
      for (int j = 0; j < robot.dof(); ++j) EXPECT_LE(v[j], s.speed[j] * (1 + 1e-9) + 1e-12) << "t " << t << " joint " << j;
      seen = seen.cwiseMax(v);
      // The joints move along the signed velocity: qdot = lambda velocity, 0 <= lambda <= 1.
      ASSERT_EQ(s.velocity.size(), robot.dof());
      EXPECT_NEAR((s.velocity.cwiseAbs() - s.speed).norm(), 0.0, 1e-12);
      if (s.velocity.norm() > 0.0) {
        const double lambda = qdot.dot(s.velocity) / s.velocity.squaredNorm();
        EXPECT_GE(lambda, -1e-9);
        EXPECT_LE(lambda, 1.0 + 1e-9);
        EXPECT_NEAR((qdot - lambda * s.velocity).norm(), 0.0, 1e-9 * (1.0 + s.velocity.norm())) << "t " << t;
      } else {
        EXPECT_NEAR(qdot.norm(), 0.0, 1e-12);
      }
    }
    if (s.speed.maxCoeff() == 0.0) {
      ++still;
      continue;
    }
    for (int j = 0; j < robot.dof(); ++j) EXPECT_GE(seen[j], 0.98 * s.speed[j] - 1e-12) << "span " << k << " joint " << j;
  }
  EXPECT_GE(still, 3);  // the three waits
  const JointSpeedSpan* at = jointSpeedSpanAt(spans, 0.5 * timed.duration());
  ASSERT_NE(at, nullptr);
  EXPECT_LE(at->t0_s, 0.5 * timed.duration());
  EXPECT_GE(at->t1_s, 0.5 * timed.duration());
  EXPECT_EQ(jointSpeedSpanAt(spans, timed.duration() + 1.0), nullptr);
}

}  // namespace
}  // namespace twin
