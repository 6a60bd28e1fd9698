// Joint cutting planes (harness-reconstruction-from-tls, Sec. 4.2, Fig. 6a) on hand-made two-link
// robots whose planes follow on paper: x = the joint axis, y = the bisector of the two links, the
// normal towards the child; a straight arm's plane stands across it; a folded one does not cut.
#include "reconstruction/joint_cutting_planes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "twin/core/kinematics.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

constexpr double kPi = std::numbers::pi;

// Parent: a box along -y from the joint; child: a box along +x of its own frame. Joint about z at
// the origin (revolute) or along x (prismatic).
RobotModel twoLinks(JointType type = JointType::kRevolute, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  RobotModel r;
  r.name = "two";
  r.links.resize(2);
  r.links[0].name = "upper";
  r.links[0].visual.mesh = makeBox(Eigen::Vector3d(0.1, 0.5, 0.1)).transformed(
      Eigen::Isometry3d(Eigen::Translation3d(0, -0.3, 0)));
  r.links[1].name = "lower";
  r.links[1].visual.mesh = makeBox(Eigen::Vector3d(0.5, 0.1, 0.1)).transformed(
      Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)));
  r.links[1].parent_joint = 0;
  r.links[0].child_joints = {0};
  Joint j;
  j.name = "elbow";
  j.type = type;
  j.parent_link = 0;
  j.child_link = 1;
  j.axis = axis;
  j.limits.lower = -3;
  j.limits.upper = 3;
  j.q_index = 0;
  r.joints.push_back(j);
  r.root_link = 0;
  r.actuated_joints = {0};
  return r;
}

std::vector<JointCuttingPlane> planesAt(const RobotModel& r, double q) {
  Eigen::VectorXd qv(1);
  qv << q;
  const auto T = forwardKinematics(r, Eigen::Isometry3d::Identity(), qv);
  std::vector<const Mesh*> surfaces = {&r.links[0].visual.mesh, &r.links[1].visual.mesh};
  return jointCuttingPlanes(r, T, surfaces, 3);
}

void expectVec(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, 1e-9) << got.transpose() << " vs " << want.transpose();
}

TEST(JointCuttingPlanes, RightAngleElbowBisectsTheLinks) {
  const RobotModel r = twoLinks();
  const auto planes = planesAt(r, 0.0);
  ASSERT_EQ(planes.size(), 1u);
  const JointCuttingPlane& p = planes[0];
  EXPECT_EQ(p.robot, 3);
  EXPECT_EQ(p.joint, 0);
  EXPECT_EQ(p.parent_link, 0);
  EXPECT_EQ(p.child_link, 1);
  ASSERT_TRUE(p.valid);
  // Parent along -y, child along +x: y bisects them, the normal points between +x and +y.
  expectVec(p.plane.x_axis, Eigen::Vector3d::UnitZ());
  expectVec(p.plane.y_axis, Eigen::Vector3d(1, -1, 0).normalized());
  expectVec(p.plane.normal, Eigen::Vector3d(1, 1, 0).normalized());
  expectVec(p.plane.x_axis.cross(p.plane.y_axis), p.plane.normal);
  EXPECT_NEAR(p.folding_cosine, std::sqrt(0.5), 1e-9);
  // Child body and parent body on their sides.
  EXPECT_TRUE(p.onChildSide(Eigen::Vector3d(0.4, 0.0, 0.0)));
  EXPECT_FALSE(p.onChildSide(Eigen::Vector3d(0.0, -0.4, 0.0)));
  // A point on the bisector line itself is on neither side.
  EXPECT_NEAR(p.plane.signedDistance(Eigen::Vector3d(0.2, -0.2, 0.05)), 0.0, 1e-12);
}

TEST(JointCuttingPlanes, StraightArmPlaneStandsAcrossIt) {
  const RobotModel r = twoLinks();
  // q = -90 deg turns the child from +x to -y... we want it along +y: q = +90 deg.
  const auto planes = planesAt(r, kPi / 2);
  ASSERT_EQ(planes.size(), 1u);
  const JointCuttingPlane& p = planes[0];
  ASSERT_TRUE(p.valid);
  expectVec(p.plane.normal, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(std::abs(p.plane.x_axis.z()), 1.0, 1e-9);
  EXPECT_NEAR(p.folding_cosine, 1.0, 1e-9);
  EXPECT_TRUE(p.onChildSide(Eigen::Vector3d(0.0, 0.3, 0.0)));
  EXPECT_FALSE(p.onChildSide(Eigen::Vector3d(0.0, -0.3, 0.0)));
}

TEST(JointCuttingPlanes, FoldedLinksDoNotCut) {
  const RobotModel r = twoLinks();
  // q = -90 deg puts the child along -y, onto the parent.
  const auto planes = planesAt(r, -kPi / 2);
  ASSERT_EQ(planes.size(), 1u);
  EXPECT_FALSE(planes[0].valid);
}

TEST(JointCuttingPlanes, PrismaticJointPlaneLiesAcrossTheMotion) {
  const RobotModel r = twoLinks(JointType::kPrismatic, Eigen::Vector3d::UnitX());
  const auto planes = planesAt(r, 0.2);
  ASSERT_EQ(planes.size(), 1u);
  const JointCuttingPlane& p = planes[0];
  ASSERT_TRUE(p.valid);
  expectVec(p.plane.point, Eigen::Vector3d(0.2, 0, 0));  // the child origin after the slide
  expectVec(p.plane.normal, Eigen::Vector3d::UnitX());   // towards the child's body (+x)
  expectVec(p.plane.x_axis.cross(p.plane.y_axis), p.plane.normal);
}

TEST(JointCuttingPlanes, PlacedWhereTheAxisMeetsTheHarness) {
  const RobotModel r = twoLinks();
  auto planes = planesAt(r, 0.0);
  JointCuttingPlane& p = planes[0];
  // Harness points around the axis at heights 0.10 .. 0.14 (median 0.12), one far away.
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 5; ++k) pts.emplace_back(0.05, 0.05, 0.10 + 0.01 * k);
  pts.emplace_back(2.0, 2.0, 5.0);
  ASSERT_TRUE(placeOnHarness(p, pts, 0.2));
  EXPECT_TRUE(p.placed);
  expectVec(p.plane.point, Eigen::Vector3d(0, 0, 0.12));
  // Nothing near the axis: left where it was.
  JointCuttingPlane q = planesAt(r, 0.0)[0];
  EXPECT_FALSE(placeOnHarness(q, {Eigen::Vector3d(1, 1, 0)}, 0.2));
  EXPECT_FALSE(q.placed);
  expectVec(q.plane.point, Eigen::Vector3d::Zero());
}

TEST(JointCuttingPlanes, SurfaceCentroidIsAreaWeighted) {
  // A unit square made of one big and two small triangles: the centroid is the square's centre.
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 4}, {0, 4, 3}};
  expectVec(surfaceCentroid(m), Eigen::Vector3d(0.5, 0.5, 0));
}

}  // namespace
}  // namespace twin
