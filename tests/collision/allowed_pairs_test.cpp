// The allowed-pairs table: adjacent links (through geometry-less links), a harness and its links,
// the rope's end segments against their clamp links, and what remains checked.
#include <gtest/gtest.h>

#include <algorithm>

#include "collision/collision_scene.h"
#include "collision_test_scenes.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

bool checked(const CollisionScene& s, const std::string& a, const std::string& b) {
  const int ia = s.findObject(a), ib = b == "environment" ? kEnvironmentObject : s.findObject(b);
  return std::any_of(s.pairs().begin(), s.pairs().end(), [&](const ObjectPair& p) {
    return (p.a == ia && p.b == ib) || (p.a == ib && p.b == ia);
  });
}

TEST(AllowedPairs, AdjacentHarnessAndRopeEnds) {
  SceneDescription desc;
  desc.robots.push_back({"r1", test::swingArm(1.0, 0.1, true), Eigen::Isometry3d::Identity(), ""});
  desc.robots.push_back({"r2", test::swingArm(), Eigen::Isometry3d(Eigen::Translation3d(3, 0, 0)), "r2/"});
  AttachedMesh pack;
  pack.name = "harness_0";
  pack.robot = 0;
  pack.link = "arm";
  pack.mesh = makeBox({0.3, 0.05, 0.05});
  pack.T_link_mesh = Eigen::Translation3d(0.6, 0.08, 0.0);
  pack.allowed_with = {"tip"};
  desc.attached.push_back(pack);
  RopeSpec rope;
  rope.name = "rope_1";
  rope.radius_m.assign(6, 0.01);
  rope.first_allowed = {"arm"};
  rope.last_allowed = {"tip"};
  desc.ropes.push_back(rope);
  std::vector<Eigen::Vector3f> env{{5, 5, 5}};
  const EnvironmentDistanceField field(env);
  CollisionScene scene(desc, &field);

  EXPECT_EQ(scene.ref(scene.findObject("harness_0")).kind, ObjectKind::kHarness);
  EXPECT_EQ(scene.ref(scene.findObject("rope_1")).kind, ObjectKind::kRope);
  EXPECT_EQ(scene.findObject("tool0"), -1);  // no geometry, no object
  EXPECT_TRUE(scene.allowed(scene.findObject("base"), scene.findObject("arm")));
  EXPECT_TRUE(scene.allowed(scene.findObject("arm"), scene.findObject("tip")));  // through tool0
  EXPECT_FALSE(checked(scene, "base", "arm"));
  EXPECT_TRUE(checked(scene, "base", "tip"));
  EXPECT_FALSE(checked(scene, "harness_0", "arm"));
  EXPECT_FALSE(checked(scene, "harness_0", "tip"));
  EXPECT_TRUE(checked(scene, "harness_0", "base"));
  // Other robots are checked against ours, never adjacent to them.
  EXPECT_TRUE(checked(scene, "r2/arm", "arm"));
  EXPECT_FALSE(checked(scene, "r2/arm", "r2/base"));
  // The rope is checked against its clamp links (only its end segments are left out).
  EXPECT_TRUE(checked(scene, "rope_1", "arm"));
  EXPECT_TRUE(checked(scene, "rope_1", "tip"));
  EXPECT_TRUE(checked(scene, "rope_1", "environment"));
  for (const char* name : {"base", "arm", "tip", "harness_0", "r2/base", "r2/arm", "rope_1"}) {
    EXPECT_TRUE(checked(scene, name, "environment")) << name;
  }

  // End segments: a rope lying on `arm` along its first segment only is clear of it, but the
  // same rope touching `arm` with its middle is not.
  SceneState state;
  state.q = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1)};
  std::vector<Eigen::Vector3d> nodes;
  for (int i = 0; i < 6; ++i) nodes.emplace_back(0.9 + 0.1 * i, 0.3, 0.0);
  nodes[0] = {1.0, 0.0, 0.0};  // inside the arm box: first segment starts there
  state.rope_nodes = {nodes};
  scene.setState(state);
  int rope_arm = -1;
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
    const auto& pr = scene.pairs()[p];
    if (scene.ref(pr.a).name == "arm" && scene.ref(pr.b).name == "rope_1") rope_arm = int(p);
  }
  ASSERT_GE(rope_arm, 0);
  const PairClearance end_touch = scene.clearance(rope_arm, DistanceMethod::kExact, INFINITY);
  EXPECT_GT(end_touch.clearance, 0.1);  // the second segment and beyond are 0.25 m away
  nodes[0] = {0.9, 0.3, 0.0};
  nodes[2] = {1.0, 0.0, 0.0};
  state.rope_nodes = {nodes};
  scene.setState(state);
  EXPECT_LE(scene.clearance(rope_arm, DistanceMethod::kExact, INFINITY).clearance, 0.0);
}

// Objects fixed to the world where they were scanned (a base on its plinth) are left out against
// the environment and listed as allowed; everything else is still checked against it.
TEST(AllowedPairs, FixedToTheWorldAgainstTheEnvironment) {
  SceneDescription desc;
  desc.robots.push_back({"r1", test::swingArm(1.0, 0.1, true), Eigen::Isometry3d::Identity(), ""});
  desc.environment_allowed = {"base", "no_such_object"};
  std::vector<Eigen::Vector3f> env{{0, 0, 0}, {5, 5, 5}};
  const EnvironmentDistanceField field(env);
  const CollisionScene scene(desc, &field);
  EXPECT_FALSE(checked(scene, "base", "environment"));
  EXPECT_TRUE(checked(scene, "arm", "environment"));
  EXPECT_TRUE(checked(scene, "tip", "environment"));
  const int base = scene.findObject("base");
  EXPECT_TRUE(std::any_of(scene.allowedPairs().begin(), scene.allowedPairs().end(), [&](const ObjectPair& p) {
    return p.a == base && p.b == kEnvironmentObject;
  }));
  EXPECT_EQ(scene.ref(kEnvironmentObject).name, "environment");
}

}  // namespace
}  // namespace twin
