// Forward kinematics and point Jacobians against independent oracles: the UR10's published
// Denavit-Hartenberg parameters, the tool0 positions of the shared robots' README, a hand-made
// robot whose poses are written out by hand, and central finite differences of FK itself.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

RobotModel loadShared(const std::string& folder, const std::string& file) {
  RobotLoadOptions options;
  options.load_meshes = false;  // kinematics only
  return loadRobotModel(test::sharedAssets() / "robots" / folder / file, options);
}

Eigen::Isometry3d rotZ(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }

// Standard DH: A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
Eigen::Isometry3d dh(double theta, double d, double a, double alpha) {
  Eigen::Isometry3d T = rotZ(theta);
  T.translate(Eigen::Vector3d(a, 0.0, d));  // Tz(d) Tx(a) commute
  T.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  return T;
}

// UR10 (CB3) DH parameters, shared/assets/README.md and Universal Robots' published table.
Eigen::Isometry3d ur10Dh(const Eigen::VectorXd& q) {
  const double d[6] = {0.1273, 0.0, 0.0, 0.163941, 0.1157, 0.0922};
  const double a[6] = {0.0, -0.612, -0.5723, 0.0, 0.0, 0.0};
  const double alpha[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) T = T * dh(q[i], d[i], a[i], alpha[i]);
  return T;
}

Eigen::Isometry3d randomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond r(u(rng), u(rng), u(rng), u(rng));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = r.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(3 * u(rng), 3 * u(rng), u(rng));
  return T;
}

// Uniform in the limits; continuous joints in [-pi, pi].
Eigen::VectorXd randomJoints(const RobotModel& robot, std::mt19937_64& rng) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const JointLimits& l = robot.joints[robot.actuated_joints[i]].limits;
    const double lo = std::isfinite(l.lower) ? l.lower : -kPi;
    const double hi = std::isfinite(l.upper) ? l.upper : kPi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

TEST(KinematicsTest, Ur10MatchesDenavitHartenberg) {
  const RobotModel robot = loadShared("ur10", "ur10.urdf");
  ASSERT_EQ(robot.dof(), 6);
  const int tool0 = robot.linkIndex("tool0");
  ASSERT_GE(tool0, 0);
  EXPECT_EQ(robot.jointNames(),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  // Frame conventions (found by composing the URDF's fixed joints, checked below at every q):
  // - the DH base frame is base_link turned by pi about z (the URDF's base_link_inertia and its
  //   "base" link, which ROS-Industrial aligns with the controller's base frame);
  // - tool0 is exactly the DH frame 6: the two fixed rotations wrist_3_link -> flange
  //   (rpy 0 -pi/2 -pi/2) and flange -> tool0 (rpy pi/2 0 pi/2) cancel, and wrist_3_link's frame
  //   is DH frame 6 (the URDF bakes the DH alphas into the joint origins' roll).
  const Eigen::Isometry3d T_baselink_dh0 = rotZ(kPi);
  std::mt19937_64 rng(20240611);
  double worst_position = 0.0, worst_rotation = 0.0;
  for (int trial = 0; trial < 250; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    const Eigen::Isometry3d T_world_base = trial % 2 ? randomPose(rng) : Eigen::Isometry3d::Identity();
    const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, T_world_base, q);
    const Eigen::Isometry3d expected = T_world_base * T_baselink_dh0 * ur10Dh(q);
    worst_position = std::max(worst_position, (T[tool0].translation() - expected.translation()).norm());
    worst_rotation = std::max(
        worst_rotation, (T[tool0].linear() - expected.linear()).cwiseAbs().maxCoeff());
  }
  // The URDF writes pi/2 as 1.570796327 and 1.570796326589793 (about 2e-10 rad off) and carries
  // offsets of 2e-11 m: the two agree to a few 1e-10, not to round-off.
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_LT(worst_rotation, 1e-9);
}

struct ToolCase {
  const char* folder;
  const char* file;
  const char* tool_link;
  Eigen::Vector3d expected;  // base_link frame, metres, shared/assets/README.md (3 decimals)
};

TEST(KinematicsTest, ToolAtZeroJointsMatchesReadmeTable) {
  const std::vector<ToolCase> cases = {
      {"kuka_kr210l150", "kuka_kr210l150.urdf", "tool0", {2.080, 0.0, 1.945}},
      {"kuka_kr16_2", "kuka_kr16_2.urdf", "tool0", {1.768, 0.0, 0.640}},
      {"ur10", "ur10.urdf", "tool0", {1.184, 0.256, 0.012}},
      {"franka_panda", "franka_panda.urdf", "panda_link8", {0.088, 0.0, 0.926}},
      {"fanuc_m10ia", "fanuc_m10ia.urdf", "tool0", {0.890, 0.0, 1.250}},
  };
  for (const ToolCase& c : cases) {
    SCOPED_TRACE(c.folder);
    const RobotModel robot = loadShared(c.folder, c.file);
    const int tool = robot.linkIndex(c.tool_link);
    ASSERT_GE(tool, 0);
    const std::vector<Eigen::Isometry3d> T =
        forwardKinematics(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(robot.dof()));
    EXPECT_EQ(robot.links[robot.root_link].name, c.folder == std::string("franka_panda") ? "panda_link0" : "base_link");
    EXPECT_LT((T[tool].translation() - c.expected).cwiseAbs().maxCoeff(), 0.6e-3)
        << T[tool].translation().transpose();
  }
}

// Central differences of FK: joint columns by q_i +- h, base columns by Exp(+-h e_i) * T_world_base
// (a pure translation for rho, a rotation about the world origin for phi).
void expectJacobianMatchesFiniteDifferences(const RobotModel& robot, std::mt19937_64& rng, int trials) {
  const double h = 1e-6;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd q = randomJoints(robot, rng);
    const Eigen::Isometry3d T_world_base = randomPose(rng);
    const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, T_world_base, q);
    for (int link = 0; link < int(robot.links.size()); ++link) {
      const Eigen::Vector3d p_link = Eigen::Vector3d::Random() * 0.3;
      const Eigen::MatrixXd J = pointJacobian(robot, T, q, link, p_link);
      ASSERT_EQ(J.rows(), 3);
      ASSERT_EQ(J.cols(), 6 + robot.dof());
      auto point = [&](const Eigen::Isometry3d& base, const Eigen::VectorXd& qq) {
        return Eigen::Vector3d(forwardKinematics(robot, base, qq)[link] * p_link);
      };
      Eigen::MatrixXd numeric(3, 6 + robot.dof());
      for (int i = 0; i < 6; ++i) {
        Eigen::Isometry3d plus = Eigen::Isometry3d::Identity(), minus = plus;
        if (i < 3) {
          plus.translation()[i] = h;
          minus.translation()[i] = -h;
        } else {
          plus.linear() = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(i - 3)).toRotationMatrix();
          minus.linear() = Eigen::AngleAxisd(-h, Eigen::Vector3d::Unit(i - 3)).toRotationMatrix();
        }
        numeric.col(i) = (point(plus * T_world_base, q) - point(minus * T_world_base, q)) / (2 * h);
      }
      for (int i = 0; i < robot.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        numeric.col(6 + i) = (point(T_world_base, qp) - point(T_world_base, qm)) / (2 * h);
      }
      EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-7)
          << "link " << robot.links[link].name << "\nanalytic\n" << J << "\nnumeric\n" << numeric;
    }
  }
}

TEST(KinematicsTest, JacobianMatchesFiniteDifferencesOnSharedRobots) {
  std::mt19937_64 rng(7);
  for (const auto& [folder, file] : std::vector<std::pair<std::string, std::string>>{
           {"kuka_kr210l150", "kuka_kr210l150.urdf"},
           {"kuka_kr16_2", "kuka_kr16_2.urdf"},
           {"ur10", "ur10.urdf"},
           {"franka_panda", "franka_panda.urdf"},
           {"fanuc_m10ia", "fanuc_m10ia.urdf"}}) {
    SCOPED_TRACE(folder);
    expectJacobianMatchesFiniteDifferences(loadShared(folder, file), rng, 5);
  }
}

// A prismatic joint with an unnormalised axis, a revolute joint, a mimic of it, a mimic of that
// mimic, and a continuous joint on a side branch declared first.
const char* kMimicRobot = R"(<?xml version="1.0"?>
<robot name="mimic_bot">
  <link name="base"/>
  <link name="side"/>
  <link name="slider"/>
  <link name="arm"/>
  <link name="finger"/>
  <link name="finger2"/>
  <link name="tip"/>
  <joint name="spin" type="continuous">
    <parent link="base"/><child link="side"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="slider"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 2 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="0.25"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="slider"/><child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
    <twin:acceleration value="4.5"/>
  </joint>
  <joint name="finger_joint" type="revolute">
    <parent link="arm"/><child link="finger"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="4" effort="10" velocity="2"/>
    <mimic joint="shoulder" multiplier="-2" offset="0.3"/>
  </joint>
  <joint name="finger2_joint" type="revolute">
    <parent link="finger"/><child link="finger2"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4" upper="4" effort="10" velocity="2"/>
    <mimic joint="finger_joint" multiplier="0.5" offset="0.1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="finger2"/><child link="tip"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
</robot>
)";

TEST(KinematicsTest, PrismaticAndMimicJointsByHand) {
  const RobotModel robot = parseRobotModel(kMimicRobot, "mimic_bot.urdf", {});
  ASSERT_EQ(robot.dof(), 3);
  // Depth-first from the root in document order: the side branch's joint is declared first.
  EXPECT_EQ(robot.jointNames(), (std::vector<std::string>{"spin", "slide", "shoulder"}));
  const Joint& slide = robot.joints[robot.jointIndex("slide")];
  EXPECT_EQ(slide.type, JointType::kPrismatic);
  EXPECT_LT((slide.axis - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(slide.limits.acceleration, 0.5);  // default 2 * velocity
  EXPECT_DOUBLE_EQ(robot.joints[robot.jointIndex("shoulder")].limits.acceleration, 4.5);
  const Joint& spin = robot.joints[robot.jointIndex("spin")];
  EXPECT_TRUE(std::isinf(spin.limits.lower) && spin.limits.lower < 0);
  EXPECT_TRUE(std::isinf(spin.limits.upper) && spin.limits.upper > 0);
  // finger2 = 0.5 * (-2 q + 0.3) + 0.1 = -q + 0.25, flattened onto the actuated shoulder.
  const Joint& f2 = robot.joints[robot.jointIndex("finger2_joint")];
  ASSERT_TRUE(f2.mimic.has_value());
  EXPECT_EQ(f2.mimic->joint, robot.jointIndex("shoulder"));
  EXPECT_DOUBLE_EQ(f2.mimic->multiplier, -1.0);
  EXPECT_DOUBLE_EQ(f2.mimic->offset, 0.25);
  EXPECT_EQ(f2.q_index, -1);
  EXPECT_FALSE(f2.actuated());
  for (int j = 0; j < int(robot.joints.size()); ++j) {
    if (robot.joints[j].parent_link >= 0) {
      EXPECT_LT(robot.joints[j].parent_link, robot.joints[j].child_link) << "links parents first";
    }
  }

  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = randomJoints(robot, rng);
    const double s = q[1], th = q[2];
    const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q);
    // By hand: slider at (1, s, 0); arm at (1, s, 0.5) turned th; finger 0.4 further along the
    // arm, turned 0.3 - th in total; finger2 0.2 further, turned 0.3 - th - th + 0.25; tip 0.1.
    const double a_f = th + (-2 * th + 0.3), a_f2 = a_f + (-th + 0.25);
    const Eigen::Vector3d arm(1, s, 0.5);
    const Eigen::Vector3d finger = arm + 0.4 * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
    const Eigen::Vector3d finger2 = finger + 0.2 * Eigen::Vector3d(std::cos(a_f), std::sin(a_f), 0);
    const Eigen::Vector3d tip = finger2 + 0.1 * Eigen::Vector3d(std::cos(a_f2), std::sin(a_f2), 0);
    EXPECT_LT((T[robot.linkIndex("tip")].translation() - tip).norm(), 1e-12);
    EXPECT_LT((T[robot.linkIndex("finger")].linear() -
               Eigen::AngleAxisd(a_f, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-12);
    EXPECT_LT((T[robot.linkIndex("side")].linear() -
               Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitX()).toRotationMatrix()).norm(), 1e-12);
    EXPECT_NEAR(robot.jointPosition(robot.jointIndex("finger2_joint"), q), -th + 0.25, 1e-15);
  }
  expectJacobianMatchesFiniteDifferences(robot, rng, 10);
}

TEST(KinematicsTest, ModelQueries) {
  const RobotModel robot = parseRobotModel(kMimicRobot, "mimic_bot.urdf", {});
  EXPECT_STREQ(toString(JointType::kPrismatic), "prismatic");
  EXPECT_STREQ(toString(JointType::kContinuous), "continuous");
  EXPECT_EQ(robot.linkIndex("nope"), -1);
  EXPECT_EQ(robot.jointIndex("nope"), -1);
  std::vector<int> below = robot.linksBelow(robot.jointIndex("shoulder"));
  std::vector<std::string> names;
  for (int l : below) names.push_back(robot.links[l].name);
  EXPECT_EQ(names, (std::vector<std::string>{"arm", "finger", "finger2", "tip"}));
  Eigen::VectorXd q(3);
  q << 100.0, 0.2, 1.0;  // continuous spin is unbounded
  EXPECT_TRUE(robot.withinLimits(q));
  q[2] = 1.6;  // shoulder beyond 1.5
  EXPECT_FALSE(robot.withinLimits(q));
  q[2] = -1.5;  // shoulder fine, finger = 3.3 within [-2.5, 4], finger2 = 1.75 fine
  EXPECT_TRUE(robot.withinLimits(q));
  q[2] = 1.5;  // shoulder at its limit, but its mimic finger = -2.7 is below -2.5
  EXPECT_FALSE(robot.withinLimits(q));
  q[2] = -1.5;
  q[1] = 0.6;  // slide beyond 0.5
  EXPECT_FALSE(robot.withinLimits(q));
  EXPECT_FALSE(robot.withinLimits(Eigen::VectorXd::Zero(2)));
  EXPECT_THROW(forwardKinematics(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(2)),
               InternalError);
}

}  // namespace
}  // namespace twin
