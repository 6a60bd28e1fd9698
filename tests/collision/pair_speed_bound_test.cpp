// The closing-speed bound of two parts of one robot (CollisionScene::commonLink and
// pointSpeedBound relative to it) against finite differences of the real motion: on ht_r6, at
// random configurations and joint velocities within the bounds, every mesh vertex of either link
// moves no faster in the common link's frame than its bound, and the measured distance of the pair
// changes no faster than the sum. And the bound is the point of it: two wrist links close far
// slower than the sum of their speeds in the world.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision/clearance_sampling.h"
#include "collision/collision_scene.h"
#include "test_paths.h"
#include "twin/core/kinematics.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

RobotModel htR6() {
  RobotLoadOptions lo;
  lo.load_visual = false;
  return loadRobotModel(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf", lo);
}

// A pose within 90 % of every joint's range and a velocity within `speed`, drawn from rng.
void randomMotion(const RobotModel& robot, const Eigen::VectorXd& speed, std::mt19937& rng, Eigen::VectorXd& q,
                  Eigen::VectorXd& qdot) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q.resize(robot.dof());
  qdot.resize(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joints[std::size_t(robot.actuated_joints[std::size_t(i)])];
    q[i] = 0.5 * (j.limits.lower + j.limits.upper) + 0.5 * (j.limits.upper - j.limits.lower) * 0.9 * u(rng);
    qdot[i] = speed[i] * u(rng);
  }
}

int pairOf(const CollisionScene& scene, const std::string& a, const std::string& b) {
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
    const ObjectPair& q = scene.pairs()[p];
    if (q.b == kEnvironmentObject) continue;
    const std::string na = scene.ref(q.a).name, nb = scene.ref(q.b).name;
    if ((na == a && nb == b) || (na == b && nb == a)) return int(p);
  }
  return -1;
}

TEST(PairSpeedBound, CommonLinkIsTheNearestSharedAncestor) {
  const RobotModel robot = htR6();
  SceneDescription desc;
  desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  RopeSpec rope;
  rope.name = "rope";
  rope.radius_m.assign(4, 0.01);
  desc.ropes.push_back(rope);
  const CollisionScene scene(desc, nullptr);
  const int link_4 = scene.findObject("link_4"), tool = scene.findObject("tool"), link_1 = scene.findObject("link_1");
  ASSERT_GE(link_4, 0);
  ASSERT_GE(tool, 0);
  ASSERT_GE(link_1, 0);
  EXPECT_EQ(scene.commonLink(link_4, tool), robot.linkIndex("link_4"));
  EXPECT_EQ(scene.commonLink(tool, link_4), robot.linkIndex("link_4"));
  EXPECT_EQ(scene.commonLink(link_1, tool), robot.linkIndex("link_1"));
  EXPECT_EQ(scene.commonLink(tool, scene.findObject("rope")), -1);
  EXPECT_EQ(scene.commonLink(tool, kEnvironmentObject), -1);
}

TEST(PairSpeedBound, BoundsTheRelativeMotionOfEveryVertex) {
  const RobotModel robot = htR6();
  SceneDescription desc;
  desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  CollisionScene scene(desc, nullptr);
  const Eigen::VectorXd speed = (Eigen::VectorXd(6) << 1.5, 1.2, 1.8, 2.5, 2.5, 3.0).finished();
  const std::vector<Eigen::VectorXd> speeds{speed};
  std::mt19937 rng(5);
  const double dt = 1e-5;
  int checked_pairs = 0;
  double tightest_ratio = 1.0;
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
    const ObjectPair& pair = scene.pairs()[p];
    const int c = scene.commonLink(pair.a, pair.b);
    if (c < 0) continue;
    ++checked_pairs;
    const double va = scene.pointSpeedBound(pair.a, speeds, 0.0, c), vb = scene.pointSpeedBound(pair.b, speeds, 0.0, c);
    const double world = scene.pointSpeedBound(pair.a, speeds, 0.0) + scene.pointSpeedBound(pair.b, speeds, 0.0);
    EXPECT_LE(va + vb, world + 1e-12);
    tightest_ratio = std::min(tightest_ratio, (va + vb) / world);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q, qdot;
      randomMotion(robot, speed, rng, q, qdot);
      const auto T0 = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q);
      const auto T1 = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q + qdot * dt);
      for (const auto& [object, bound] : {std::pair{pair.a, va}, std::pair{pair.b, vb}}) {
        const int link = scene.objects()[std::size_t(object)].link;
        const Mesh& mesh = robot.links[std::size_t(link)].collision.mesh;
        const Eigen::Isometry3d rel0 = T0[std::size_t(c)].inverse() * T0[std::size_t(link)];
        const Eigen::Isometry3d rel1 = T1[std::size_t(c)].inverse() * T1[std::size_t(link)];
        double fastest = 0.0;
        for (const Eigen::Vector3d& v : mesh.vertices) fastest = std::max(fastest, (rel1 * v - rel0 * v).norm() / dt);
        EXPECT_LE(fastest, bound * (1 + 1e-3) + 1e-6) << scene.ref(object).name << " in the frame of link " << c;
      }
      // The measured distance of the pair changes no faster than the two bounds together.
      SceneState s0, s1;
      s0.q.push_back(q);
      s1.q.push_back(q + qdot * 1e-3);
      scene.setState(s0);
      const double d0 = scene.clearance(int(p), DistanceMethod::kExact, INFINITY).clearance;
      scene.setState(s1);
      const double d1 = scene.clearance(int(p), DistanceMethod::kExact, INFINITY).clearance;
      if (d0 > 0.0 && d1 > 0.0) {
        EXPECT_LE(std::abs(d1 - d0), (va + vb) * 1e-3 + 1e-7) << scene.ref(pair.a).name << " - " << scene.ref(pair.b).name;
      }
    }
  }
  EXPECT_GT(checked_pairs, 5);
  // The wrist pairs: well below the world sum (which counts the whole arm's swing twice).
  const int wrist = pairOf(scene, "link_4", "tool");
  ASSERT_GE(wrist, 0);
  const ObjectPair& w = scene.pairs()[std::size_t(wrist)];
  const int c = scene.commonLink(w.a, w.b);
  const double relative = scene.pointSpeedBound(w.a, speeds, 0.0, c) + scene.pointSpeedBound(w.b, speeds, 0.0, c);
  const double world = scene.pointSpeedBound(w.a, speeds, 0.0) + scene.pointSpeedBound(w.b, speeds, 0.0);
  EXPECT_LT(relative, 0.5 * world);
  EXPECT_LT(tightest_ratio, 0.5);
}

TEST(PairSpeedBound, FromTheStartPoseHoldsOverTheSpan) {
  // The bound from the configuration at a span's start (SpanStart), with and without the direction
  // the joints move along, against finite differences at the start, middle and end of a straight
  // joint-space move of that duration, in the world and in the common link's frame; and it is
  // never above the bound for any configuration.
  const RobotModel robot = htR6();
  SceneDescription desc;
  desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  const CollisionScene scene(desc, nullptr);
  const Eigen::VectorXd speed = (Eigen::VectorXd(6) << 1.5, 1.2, 1.8, 2.5, 2.5, 3.0).finished();
  const std::vector<Eigen::VectorXd> speeds{speed};
  std::mt19937 rng(9);
  const double dt = 1e-5;
  double sum_from_start = 0.0, sum_any = 0.0, sum_along = 0.0, sum_axes = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::VectorXd q, qdot;
    randomMotion(robot, speed, rng, q, qdot);
    SpanStart start;
    start.T_world_link.push_back(forwardKinematics(robot, Eigen::Isometry3d::Identity(), q));
    start.duration_s = trial % 2 ? 0.05 : 0.5;
    // Every other trial also tells the direction the joints move along (the motion below is the
    // straight line q + qdot t, so it may).
    if (trial % 4 >= 2) start.joint_velocity.push_back(qdot);
    for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
      const ObjectPair& pair = scene.pairs()[p];
      const int c = scene.commonLink(pair.a, pair.b);
      for (const int object : {pair.a, pair.b}) {
        for (const int frame : {-1, c}) {
          const double bound = scene.pointSpeedBound(object, speeds, 0.0, frame, &start);
          const double any = scene.pointSpeedBound(object, speeds, 0.0, frame);
          EXPECT_LE(bound, any + 1e-12);
          sum_from_start += bound;
          sum_any += any;
          if (!start.joint_velocity.empty()) {
            SpanStart axes_only = start;
            axes_only.joint_velocity.clear();
            const double from_axes = scene.pointSpeedBound(object, speeds, 0.0, frame, &axes_only);
            EXPECT_LE(bound, from_axes + 1e-12);
            sum_along += bound;
            sum_axes += from_axes;
          }
          const int link = scene.objects()[std::size_t(object)].link;
          const Mesh& mesh = robot.links[std::size_t(link)].collision.mesh;
          for (const double t : {0.0, 0.5 * start.duration_s, start.duration_s - dt}) {
            const auto T0 = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q + qdot * t);
            const auto T1 = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q + qdot * (t + dt));
            const Eigen::Isometry3d rel0 = frame < 0 ? T0[std::size_t(link)] : T0[std::size_t(frame)].inverse() * T0[std::size_t(link)];
            const Eigen::Isometry3d rel1 = frame < 0 ? T1[std::size_t(link)] : T1[std::size_t(frame)].inverse() * T1[std::size_t(link)];
            double fastest = 0.0;
            for (const Eigen::Vector3d& v : mesh.vertices) fastest = std::max(fastest, (rel1 * v - rel0 * v).norm() / dt);
            EXPECT_LE(fastest, bound * (1 + 1e-3) + 1e-6) << scene.ref(object).name << " frame " << frame << " t " << t;
          }
        }
      }
    }
  }
  // Tighter on the whole than the configuration-free bound (arms are seldom stretched along
  // every axis at once).
  EXPECT_LT(sum_from_start, 0.9 * sum_any);
  // Knowing the direction can only help (the joints' contributions add as vectors), and it does.
  EXPECT_LT(sum_along, sum_axes);
}

TEST(PairSpeedBound, SamplingHoldsEachPairToItsOwnMargin) {
  // A self pair that stays between 0 and the safety margin the whole motion is active (measured
  // at every sample) when held to the safety margin, idle when held to a self margin of 0; a
  // margin list of the wrong length is refused.
  const RobotModel robot = htR6();
  SceneDescription desc;
  desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  CollisionScene scene(desc, nullptr);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(6);
  dq[0] = 0.5;  // the base turns (no self distance changes) and the forearm rolls
  dq[3] = 0.2;
  const SceneStateAt at = [&](double t) {
    SceneState s;
    s.q.push_back(q0 + dq * t);
    return s;
  };
  SceneMotion motion;
  motion.joint_speed_max.push_back(dq.cwiseAbs() * (1 + 1e-9));
  ClearanceSamplingParams p;
  p.safety_margin_m = 0.5;  // every self pair is inside it
  p.tolerance_m = 0.005;
  const ClearanceTimeline held_to_safety = sampleClearance(scene, at, 0.0, 1.0, motion, p);
  p.pair_margin_m.assign(scene.pairs().size(), 0.0);
  const ClearanceTimeline held_to_self = sampleClearance(scene, at, 0.0, 1.0, motion, p);
  auto exactCount = [](const ClearanceTimeline& t, std::size_t pair) {
    int n = 0;
    for (std::uint8_t e : t.exact[pair]) n += e;
    return n;
  };
  const int blocks = int(std::ceil(1.0 / p.block_s));
  int moving_inside = 0;
  for (std::size_t k = 0; k < scene.pairs().size(); ++k) {
    const std::string name = scene.ref(scene.pairs()[k].a).name + " - " + scene.ref(scene.pairs()[k].b).name;
    // Held to the self margin of 0 no pair comes near it: measured at the refreshes only (every
    // 0.1 s), and nothing is reported at or below zero.
    EXPECT_LE(exactCount(held_to_self, k), 12) << name;
    for (double c : held_to_self.clearance[k]) EXPECT_GT(c, 0.0) << name;
    // Held to the safety margin, a pair inside it that moves is measured whenever it may have
    // closed by the tolerance: far more often than the refreshes. (One that stands is measured
    // once per block of the sampling.)
    if (held_to_safety.at_min[k].clearance < p.safety_margin_m - p.tolerance_m && exactCount(held_to_safety, k) > blocks) {
      ++moving_inside;
      EXPECT_GT(exactCount(held_to_safety, k), 2 * 12) << name;
    }
  }
  EXPECT_GE(moving_inside, 1);
  EXPECT_LT(held_to_self.measurements, held_to_safety.measurements);
  p.pair_margin_m.assign(scene.pairs().size() + 1, 0.0);
  EXPECT_THROW(sampleClearance(scene, at, 0.0, 1.0, motion, p), std::invalid_argument);
}

}  // namespace
}  // namespace twin
