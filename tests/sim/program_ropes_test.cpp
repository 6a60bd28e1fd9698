// Ropes along programs against independent oracles: the clamp points from forward kinematics
// (pinned nodes exactly there at every report time), strain under 2 % on a normal move, exact
// repetition, the explosion error naming rope and step, and a fast bar thinner than the node
// spacing swept through a hanging rope (the rope must end up on the far side of the bar).
#include "sim/program_ropes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "sim/catenary.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/robot_loader.h"

namespace twin::sim {
namespace {

// world -> base (a 20 cm cube at z 1 m) -> arm (60 cm bar turning about z above it).
const char* kUrdf = R"(<robot name="two_link">
  <link name="world"/>
  <link name="base"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <joint name="world_to_base" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 1"/></joint>
  <link name="arm"><collision><origin xyz="0.3 0 0"/><geometry><box size="0.6 0.08 0.08"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.15"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
</robot>)";

RobotModel testRobot() {
  return parseRobotModel(kUrdf, "two_link.urdf", [](const std::string& f) -> Mesh {
    throw InputError(f, "", "mesh", "no meshes", f);
  });
}

Eigen::Isometry3d clampPointingDown(const Eigen::Vector3d& p) {
  return Eigen::Translation3d(p) * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY());
}

// A rope from under the base to under the arm's tip, its centerline the catenary between them.
RopeSpec testRope(const RobotModel& robot) {
  RopeSpec s;
  s.harness_id = 7;
  s.name = "r0";
  s.clamp_a = {"c1", robot.linkIndex("base"), clampPointingDown(Eigen::Vector3d(0, 0, -0.12))};
  s.clamp_b = {"c2", robot.linkIndex("arm"), clampPointingDown(Eigen::Vector3d(0.55, 0, -0.06))};
  s.length_m = 1.2;
  s.centerline = Catenary::between(Eigen::Vector3d(0, 0, 0.88), Eigen::Vector3d(0.55, 0, 1.09), 1.2).sample(60);
  s.radius = {0.015};
  return s;
}

Trajectory turn(double angle, double duration) {
  Trajectory t;
  t.joint_names = {"j1"};
  for (int k = 0; k <= 100; ++k) {
    const double f = k / 100.0;
    t.times.push_back(duration * f);
    t.positions.push_back(Eigen::VectorXd::Constant(1, angle * f * f * (3 - 2 * f)));
  }
  return t;
}

TEST(ProgramRopes, ClampsAreFollowedExactlyAndStrainStaysSmall) {
  const RobotModel robot = testRobot();
  const RopeSpec spec = testRope(robot);
  ProgramRopesParams p;
  p.report_rate_hz = 20;
  const ProgramRopesResult res =
      simulateProgramRopes(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), turn(1.5, 2.0), {spec}, {}, p);
  ASSERT_EQ(res.ropes.size(), 1u);
  const RopeTrack& tr = res.ropes[0];
  ASSERT_EQ(res.times_s.size(), 41u);
  EXPECT_DOUBLE_EQ(res.times_s.back(), 2.0);
  const Trajectory traj = turn(1.5, 2.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < res.times_s.size(); ++k) {
    const auto T = forwardKinematics(robot, Eigen::Isometry3d::Identity(), traj.sample(res.times_s[k]));
    const Eigen::Isometry3d A = T[spec.clamp_a.link] * spec.clamp_a.T_link_clamp;
    const Eigen::Isometry3d B = T[spec.clamp_b.link] * spec.clamp_b.T_link_clamp;
    const auto& x = tr.positions[k];
    worst = std::max({worst, (x.front() - A.translation()).norm(), (x.back() - B.translation()).norm()});
    // The tangent nodes: one rest length along the clamp axis, into the rope (down).
    EXPECT_LT((x[1] - (A.translation() + tr.rest_link_length_m * Eigen::Vector3d(0, 0, -1))).norm(), 1e-6) << k;
    EXPECT_LT((x[x.size() - 2] - (B.translation() + tr.rest_link_length_m * Eigen::Vector3d(0, 0, -1))).norm(), 1e-6) << k;
  }
  std::cout << "[ measured ] clamp error " << worst << " m, max strain " << tr.max_strain * 100 << " %, min bend radius "
            << tr.min_bend_radius_m << " m, h " << res.time_step_s << " s, v " << res.max_link_speed_m_per_s << " m/s\n";
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(std::abs(tr.max_strain), 0.02);
  EXPECT_EQ(tr.nodes, static_cast<int>(tr.positions[0].size()));
  EXPECT_DOUBLE_EQ(tr.bend_radius_limit_m, 0.3);  // 10 x 30 mm
  EXPECT_EQ(tr.bend_radius_ok, tr.min_bend_radius_m >= 0.3);
  EXPECT_GT(res.max_link_speed_m_per_s, 0.5);
}

// The step rule is applied per report interval to the links near the ropes: a fast arm far
// above a rope hanging from the base does not shorten the steps; the same arm carrying the rope
// does, down to the analytic bound at its peak speed.
TEST(ProgramRopes, StepsShortenOnlyForFastLinksNearTheRopes) {
  const RobotModel robot = testRobot();
  const double angle = 2.0, duration = 0.3, radius = 0.015;
  // Smoothstep: peak joint speed 1.5 angle / duration; the arm's farthest box corner is
  // sqrt(0.6^2 + 0.04^2) m from the axis.
  const double v_peak = 1.5 * angle / duration * std::sqrt(0.6 * 0.6 + 0.04 * 0.04);
  ProgramRopesParams p;
  p.settle_at_scan = false;
  RopeSpec under_base = testRope(robot);
  under_base.clamp_b = {"c2", robot.linkIndex("base"), clampPointingDown(Eigen::Vector3d(0.08, 0, -0.12))};
  under_base.length_m = 0.4;
  under_base.centerline = Catenary::between(Eigen::Vector3d(0, 0, 0.88), Eigen::Vector3d(0.08, 0, 0.88), 0.4).sample(30);
  const ProgramRopesResult far = simulateProgramRopes(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd(),
                                                      turn(angle, duration), {under_base}, {}, p);
  const ProgramRopesResult near = simulateProgramRopes(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd(),
                                                       turn(angle, duration), {testRope(robot)}, {}, p);
  std::cout << "[ measured ] global step " << far.time_step_s << " s; far rope steps " << far.min_step_used_s << ".."
            << far.max_step_used_s << " s (" << far.steps << "), near rope " << near.min_step_used_s << ".."
            << near.max_step_used_s << " s (" << near.steps << "); 0.5 r / v_peak = " << 0.5 * radius / v_peak << " s\n";
  EXPECT_LT(far.time_step_s, 0.0015);  // the global rule sees the arm's speed
  EXPECT_NEAR(far.min_step_used_s, p.max_time_step_s, 1e-12);  // nothing fast near the rope
  EXPECT_EQ(far.steps, std::lround(duration / p.max_time_step_s));
  EXPECT_LE(near.min_step_used_s * v_peak, 0.5 * radius * 1.001);
  EXPECT_LE(near.max_step_used_s, p.max_time_step_s + 1e-15);
  EXPECT_GT(near.steps, far.steps);
}

TEST(ProgramRopes, SameInputGivesIdenticalRopesAndReportTimesAreHonoured) {
  const RobotModel robot = testRobot();
  ProgramRopesParams p;
  p.report_times_s = {0.7, 0.2, 1.0};
  auto run = [&] {
    return simulateProgramRopes(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Constant(1, 0.0),
                                turn(1.0, 1.0), {testRope(robot)}, {}, p);
  };
  const ProgramRopesResult a = run(), b = run();
  EXPECT_EQ(a.times_s, (std::vector<double>{0.2, 0.7, 1.0}));
  ASSERT_EQ(a.ropes[0].positions.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < a.ropes[0].positions[k].size(); ++i)
      ASSERT_EQ(a.ropes[0].positions[k][i], b.ropes[0].positions[k][i]);
}

TEST(ProgramRopes, ExplodingRopeNamesRopeAndStep) {
  const RobotModel robot = testRobot();
  ProgramRopesParams p;
  p.settle_at_scan = false;
  p.explode_link_strain = 1e-12;  // any stretch at all counts as an explosion
  try {
    simulateProgramRopes(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), turn(1.0, 1.0), {testRope(robot)}, {}, p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rope 'r0' (harness 7)"), std::string::npos) << m;
    EXPECT_NE(m.find("step "), std::string::npos) << m;
  }
}

TEST(ProgramRopes, RejectsTrajectoriesOfOtherRobots) {
  const RobotModel robot = testRobot();
  Trajectory t = turn(1.0, 1.0);
  t.joint_names = {"joint_x"};
  EXPECT_THROW(simulateProgramRopes(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), t, {testRope(robot)}, {}),
               InputError);
}

// Sweeps a 5 mm bar along x at z = 0.6 along y at `speed` through a rope hanging from
// (+-0.2, 0, 1) (node spacing 20 mm), poses set every internal step of length h. Returns how many
// times a rope link that crosses the bar's height ahead of the bar (in +y) crosses it behind the
// bar one step later: the link went through the bar (tunnelled). Going round the bar is not
// counted (a link above or below the bar's height in between does not cross it).
int tunnelsThroughSweptBar(double speed, double h, double* closest_mm) {
  const double thickness = 0.005, radius = 0.015;
  RopeWorldParams wp;
  wp.time_step_s = h;
  RopeWorld world(wp);
  Collider bar;
  bar.mesh = makeBox(Eigen::Vector3d(1.0, thickness, thickness));
  bar.kinematic = true;
  const double y0 = -0.3, y1 = 0.3, z = 0.6;
  bar.T_world_body = Eigen::Translation3d(0, y0, z) * Eigen::Isometry3d::Identity();
  const int c = world.addCollider(bar);
  RopeParams rp;
  rp.length_m = 1.6;
  rp.radius_m = radius;
  rp.bending_stiffness_Nm2 = 0.05;
  world.addRope(rp, RopeEnd{Eigen::Vector3d(-0.2, 0, 1), Eigen::Vector3d::Zero(), -1},
                RopeEnd{Eigen::Vector3d(0.2, 0, 1), Eigen::Vector3d::Zero(), -1});
  world.settle();
  EXPECT_LT(world.ropeNodes(0)[40].z(), 0.5);
  // Per link: the y where it crosses the bar's height, minus the bar's y (NaN: no crossing).
  auto crossings = [&](double y_bar) {
    const auto x = world.ropeNodes(0);
    std::vector<double> d(x.size() - 1, std::nan(""));
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      if ((x[i].z() - z) * (x[i + 1].z() - z) > 0.0 || x[i].z() == x[i + 1].z()) continue;
      const double f = (z - x[i].z()) / (x[i + 1].z() - x[i].z());
      d[i] = x[i].y() + f * (x[i + 1].y() - x[i].y()) - y_bar;
    }
    return d;
  };
  std::vector<double> before = crossings(y0);
  int tunnels = 0;
  *closest_mm = 1e9;
  const int steps = static_cast<int>(std::ceil((y1 - y0) / speed / h)) + static_cast<int>(0.05 / h);
  for (int k = 1; k <= steps; ++k) {
    const double y = std::min(y1, y0 + speed * h * k);
    world.setColliderPose(c, Eigen::Translation3d(0, y, z) * Eigen::Isometry3d::Identity());
    world.step(h);
    const std::vector<double> now = crossings(y);
    for (std::size_t i = 0; i < now.size(); ++i) {
      if (!std::isnan(now[i])) *closest_mm = std::min(*closest_mm, 1000 * std::abs(now[i]));
      if (before[i] > 0.0 && now[i] < 0.0) ++tunnels;
    }
    before = now;
  }
  return tunnels;
}

TEST(ProgramRopes, FastThinBarDoesNotTunnelThroughTheRope) {
  // With the step rule (0.5 r per step at 6 m/s: 1.25 ms) the bar never passes a link.
  const double speed = 6.0, radius = 0.015;
  const double h = ropeTimeStep(speed, radius, 0.002);
  ASSERT_LT(h, 0.0013);
  double closest = 0.0;
  const int tunnels = tunnelsThroughSweptBar(speed, h, &closest);
  // The oracle sees tunnelling when it happens: 20 ms steps (120 mm per step) let the bar through.
  double coarse_closest = 0.0;
  const int coarse = tunnelsThroughSweptBar(speed, 0.02, &coarse_closest);
  std::cout << "[ measured ] thin bar at 6 m/s: step " << h << " s: " << tunnels << " tunnels, closest crossing "
            << closest << " mm from the bar axis; 20 ms steps: " << coarse << " tunnels\n";
  EXPECT_EQ(tunnels, 0);
  EXPECT_GT(closest, 2.5);  // no link crossed the bar's height inside the bar (half thickness)
  EXPECT_GT(coarse, 0);
}

}  // namespace
}  // namespace twin::sim
