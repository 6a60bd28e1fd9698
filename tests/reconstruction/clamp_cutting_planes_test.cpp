// Clamp cutting planes (harness-reconstruction-from-tls, Sec. 4.3, Fig. 7b) against their
// definition: the two faces of the clamp body across the harness axis, posed through the link, and
// the URDF naming rule for clamps (harness_clamps.h).
#include "reconstruction/clamp_cutting_planes.h"

#include <gtest/gtest.h>

#include <numbers>

#include "reconstruction/harness_clamps.h"
#include "twin/core/clamp_model.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

constexpr double kPi = std::numbers::pi;

// A body like ring_clamp_50's bounds: x [-0.018, 0.018], y [-0.045, 0.045], z [-0.066, 0.0455].
Mesh ringLikeBody() {
  Mesh m = makeBox(Eigen::Vector3d(0.036, 0.09, 0.1115));
  m.transform(Eigen::Isometry3d(Eigen::Translation3d(0, 0, (-0.066 + 0.0455) / 2)));
  return m;
}

Eigen::Isometry3d pose(const Eigen::Vector3d& t, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = t;
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return T;
}

TEST(ClampCuttingPlanes, MountingSurfacesAreTheFacesAcrossTheHarnessAxis) {
  const Eigen::Isometry3d T_link_clamp = pose({0.1, 0.2, 0.3}, kPi / 2, Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d T_world_link = pose({1, 0, 0}, kPi / 2, Eigen::Vector3d::UnitZ());
  const HarnessClamp clamp = clampFromModel("c1", 0, 2, T_link_clamp, ringLikeBody(), 0.025);
  EXPECT_EQ(clamp.link, 2);
  EXPECT_NEAR(clamp.body.min().x(), -0.018, 1e-12);
  EXPECT_NEAR(clamp.body.max().z(), 0.0455, 1e-12);
  const ClampCuttingPlanes c = clampCuttingPlanes(clamp, T_world_link, 7);
  EXPECT_EQ(c.clamp, 7);
  const Eigen::Isometry3d T = T_world_link * T_link_clamp;
  const Eigen::Vector3d X = T.linear().col(0);
  EXPECT_NEAR((c.upper.point - T * Eigen::Vector3d(0.018, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((c.lower.point - T * Eigen::Vector3d(-0.018, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((c.upper.normal - X).norm(), 0, 1e-12);
  EXPECT_NEAR((c.lower.normal + X).norm(), 0, 1e-12);
  for (const CuttingPlane* p : {&c.upper, &c.lower}) {
    EXPECT_NEAR((p->x_axis.cross(p->y_axis) - p->normal).norm(), 0, 1e-12);
    EXPECT_NEAR(p->x_axis.dot(p->normal), 0, 1e-12);
  }
  // Sides, body, cross-section.
  EXPECT_EQ(c.side(T * Eigen::Vector3d(0.05, 0, 0)), 1);
  EXPECT_EQ(c.side(T * Eigen::Vector3d(-0.05, 0, 0)), -1);
  EXPECT_EQ(c.side(T * Eigen::Vector3d(0.0, 0.5, 0)), 0);
  EXPECT_TRUE(c.insideBody(T * Eigen::Vector3d(0.0, 0.0, 0.0), 0.0));
  EXPECT_FALSE(c.insideBody(T * Eigen::Vector3d(0.025, 0.0, 0.0), 0.005));
  EXPECT_TRUE(c.insideBody(T * Eigen::Vector3d(0.025, 0.0, 0.0), 0.008));
  // Anisotropic growth: across the axis by 1 cm, along it by 2 mm.
  EXPECT_TRUE(c.insideBody(T * Eigen::Vector3d(0.0, 0.054, 0.0), 0.01, 0.002));
  EXPECT_FALSE(c.insideBody(T * Eigen::Vector3d(0.021, 0.0, 0.0), 0.01, 0.002));
  EXPECT_TRUE(c.withinCrossSection(T * Eigen::Vector3d(3.0, 0.04, -0.06), 0.0));
  EXPECT_FALSE(c.withinCrossSection(T * Eigen::Vector3d(0.0, 0.05, 0.0), 0.0));
  // The world box holds every corner of the posed body.
  const Eigen::AlignedBox3d box = c.worldBounds(0.0);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner = T * clamp.body.corner(Eigen::AlignedBox3d::CornerType(k));
    EXPECT_LE(box.exteriorDistance(corner), 1e-12);
  }
}

TEST(ClampCuttingPlanes, EdgesThroughAMountingSurfaceAreCut) {
  const HarnessClamp clamp = clampFromModel("c", 0, 0, Eigen::Isometry3d::Identity(), ringLikeBody(), 0.025);
  const ClampCuttingPlanes c = clampCuttingPlanes(clamp, Eigen::Isometry3d::Identity(), 0);
  // Across the upper face inside the cross-section: cut; the same beside the clamp: kept.
  EXPECT_TRUE(c.separates({0.010, 0.0, 0.0}, {0.030, 0.0, 0.0}, 0.0));
  EXPECT_TRUE(c.separates({-0.030, 0.01, 0.01}, {0.030, 0.01, 0.01}, 0.0));
  EXPECT_FALSE(c.separates({0.010, 0.2, 0.0}, {0.030, 0.2, 0.0}, 0.0));
  EXPECT_FALSE(c.separates({0.020, 0.0, 0.0}, {0.040, 0.0, 0.0}, 0.0));  // both beyond the face
  EXPECT_FALSE(c.separates({0.0, 0.0, 0.0}, {0.0, 0.01, 0.0}, 0.0));     // inside the slab
  // Where the clamp holds the harness: just beyond a face, in the cross-section.
  EXPECT_TRUE(c.atMountingSurface({0.03, 0.0, 0.0}, 0.05, 0.0));
  EXPECT_TRUE(c.atMountingSurface({-0.06, 0.0, 0.0}, 0.05, 0.0));
  EXPECT_FALSE(c.atMountingSurface({0.10, 0.0, 0.0}, 0.05, 0.0));
  EXPECT_FALSE(c.atMountingSurface({0.0, 0.0, 0.0}, 0.05, 0.0));
  EXPECT_FALSE(c.atMountingSurface({0.03, 0.1, 0.0}, 0.05, 0.0));
}

TEST(ClampCuttingPlanes, RingClampModelBoundsMatchItsYaml) {
  const ClampModel m = loadClampModel("ring_clamp_50", defaultClampRoots());
  const HarnessClamp c = clampFromModel("k", 0, 0, Eigen::Isometry3d::Identity(), m.mesh, m.bore_radius_m);
  EXPECT_NEAR(c.body.min().x(), -0.018, 1e-6);
  EXPECT_NEAR(c.body.max().x(), 0.018, 1e-6);
  EXPECT_NEAR(c.body.min().z(), -0.066, 1e-6);
  EXPECT_NEAR(c.body.max().z(), 0.0455, 1e-6);
  EXPECT_DOUBLE_EQ(c.bore_radius_m, 0.025);
  EXPECT_FALSE(c.mesh.empty());
}

TEST(HarnessClamps, UrdfNamingRule) {
  EXPECT_TRUE(isClampLinkName("clamp_a3"));
  EXPECT_TRUE(isClampLinkName("Clamp2"));
  EXPECT_TRUE(isClampLinkName("CLAMP"));
  EXPECT_FALSE(isClampLinkName("link_clamp"));
  EXPECT_FALSE(isClampLinkName("clam"));
  EXPECT_FALSE(isClampLinkName(""));

  // link_3 -(fixed, origin t)-> clamp_a3 -(fixed, origin u)-> clamp_a3_cap; link_3 moves.
  RobotModel r;
  r.links.resize(4);
  r.links[0].name = "base";
  r.links[1].name = "link_3";
  r.links[2].name = "clamp_a3";
  r.links[2].visual.mesh = ringLikeBody();
  r.links[3].name = "clamp_a3_cap";
  r.links[3].collision.mesh = makeBox(Eigen::Vector3d(0.02, 0.04, 0.08));
  auto join = [&](const char* name, JointType type, int parent, int child, const Eigen::Vector3d& t) {
    Joint j;
    j.name = name;
    j.type = type;
    j.parent_link = parent;
    j.child_link = child;
    j.T_parent_joint = Eigen::Isometry3d(Eigen::Translation3d(t));
    r.joints.push_back(j);
    r.links[std::size_t(child)].parent_joint = int(r.joints.size()) - 1;
    r.links[std::size_t(parent)].child_joints.push_back(int(r.joints.size()) - 1);
  };
  join("a3", JointType::kRevolute, 0, 1, {0, 0, 1});
  join("fix", JointType::kFixed, 1, 2, {0.1, 0.0, 0.2});
  join("fix2", JointType::kFixed, 2, 3, {0.0, 0.05, 0.0});
  r.root_link = 0;
  const std::vector<HarnessClamp> clamps = clampsFromRobot(r, 4);
  ASSERT_EQ(clamps.size(), 2u);
  EXPECT_EQ(clamps[0].name, "clamp_a3");
  EXPECT_EQ(clamps[0].robot, 4);
  EXPECT_EQ(clamps[0].link, 1);
  EXPECT_EQ(clamps[0].clamp_link, 2);
  EXPECT_EQ(clamps[0].source, HarnessClamp::Source::kUrdf);
  EXPECT_NEAR((clamps[0].T_link_clamp.translation() - Eigen::Vector3d(0.1, 0, 0.2)).norm(), 0, 1e-12);
  EXPECT_NEAR(clamps[0].bore_radius_m, 0.25 * 0.09, 1e-12);  // a quarter of min(y, z) extent
  // A clamp on a clamp is held by the same link, through both fixed joints.
  EXPECT_EQ(clamps[1].link, 1);
  EXPECT_NEAR((clamps[1].T_link_clamp.translation() - Eigen::Vector3d(0.1, 0.05, 0.2)).norm(), 0, 1e-12);
  EXPECT_NEAR(clamps[1].bore_radius_m, 0.25 * 0.04, 1e-12);
}

}  // namespace
}  // namespace twin
