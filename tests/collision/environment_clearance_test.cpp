// CollisionScene's clearance against the scanned environment (environment_clearance.cpp), query by
// query, against brute force: the demo robot along scenarios/demo's weld program and at random
// states, over point copies of the demo cell's fixture table and part and a floor. The oracle
// measures every scan point's exact distance to the posed link mesh (MeshPointDistance of the
// posed mesh: no distance field, no k-d tree, no surface samples) and asks which points are inside.
// Both methods must give that distance wherever it is below exact_below and no point is inside,
// never a lower bound above it, and in contact minus the depth of the deepest point inside.
// Then the mesh pairs' estimates (the timeline's refreshes) against the exact distance.
#include "twin/core/program.h"  // first: <signal.h> from gtest defines a si_value macro

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision/collision_scene.h"
#include "collision/mesh_point_distance.h"
#include "collision_test_scenes.h"
#include "test_paths.h"
#include "twin/core/robot_loader.h"
#include "twin/core/time_parameterization.h"

namespace twin {
namespace {

struct Truth {
  double distance = INFINITY;  // smallest unsigned distance of a scan point to the surface
  double deepest = 0.0;        // largest depth of a point inside (0: none)
};

Truth bruteForce(const Mesh& posed, const std::vector<Eigen::Vector3f>& points) {
  const MeshPointDistance mesh(posed);
  Eigen::AlignedBox3d box = posed.bounds();
  Truth t;
  for (const auto& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    const MeshPointHit hit = mesh.closest(p);
    t.distance = std::min(t.distance, hit.distance);
    if (box.contains(p) && hit.distance > 0.0 && mesh.inside(p)) {
      t.deepest = std::max(t.deepest, hit.distance);
    }
  }
  return t;
}

// The swing arm (collision_test_scenes.h) with its base standing on the scan by design.
SceneDescription swingScene(const RobotModel& arm) {
  SceneDescription desc;
  desc.robots.push_back({"swing", arm, Eigen::Isometry3d::Identity(), ""});
  desc.environment_allowed.push_back("base");
  return desc;
}

DistanceFieldParams swingFieldParams() {
  DistanceFieldParams fp;
  fp.voxel_m = 0.015;
  return fp;
}

int armEnvironmentPair(const CollisionScene& scene) {
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
    if (scene.pairs()[p].b == kEnvironmentObject && scene.ref(scene.pairs()[p].a).name == "arm") return int(p);
  }
  return -1;
}

TEST(EnvironmentClearance, FastAndExactAgreeWithBruteForceBelowTheThresholdAndBoundItAbove) {
  const RobotModel robot = test::demoRobot();
  const Program program = loadProgram(test::sourceDir() / "scenarios/demo/programs/weld_fixture.yaml", robot);
  const TimedProgram timed = planProgram(program, robot);
  std::vector<Eigen::VectorXd> states;
  for (int k = 0; k <= 16; ++k) states.push_back(timed.position(timed.duration() * k / 16.0));
  std::mt19937 rng(3);
  for (int k = 0; k < 6; ++k) states.push_back(test::randomJointState(robot, rng, 2.0));
  const double exact_below = 0.07;
  int exact_cases = 0, contact_cases = 0, bound_cases = 0;
  // The fixture where the program touches it, and lowered so that the touches become near misses.
  for (const double dz : {0.0, -0.02, -0.045}) {
    std::vector<Eigen::Vector3f> points;
    test::addDemoFixture(points, dz, 0.02, 0.012);
    test::addSheet(points, {-1.0, -1.5, 0.0}, {4.0, 0, 0}, {0, 3.0, 0}, 0.05);
    const EnvironmentDistanceField field(points, test::demoFieldParams());
    SceneDescription desc;
    desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
    CollisionScene scene(desc, &field);
    for (const Eigen::VectorXd& q : states) {
      scene.setState({{q}, {}});
      for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
        const ObjectPair& pair = scene.pairs()[p];
        if (pair.b != kEnvironmentObject) continue;
        const Truth truth = bruteForce(scene.posedMesh(pair.a), points);
        const std::string what = scene.ref(pair.a).name + " at q = " + ::testing::PrintToString(std::vector<double>(q.data(), q.data() + q.size()));
        for (const DistanceMethod method : {DistanceMethod::kFast, DistanceMethod::kExact}) {
          const PairClearance c = scene.clearance(int(p), method, exact_below);
          ASSERT_LE(c.lower_bound, c.clearance + 1e-12) << what;
          if (truth.deepest > 0.0) {
            // In contact: minus the depth of the deepest point inside, its witnesses that point
            // and its nearest point on the surface.
            ASSERT_TRUE(c.exact) << what;
            ASSERT_NEAR(c.clearance, -truth.deepest, 1e-9) << what;
            ASSERT_NEAR((c.witness_a - c.witness_b).norm(), truth.deepest, 1e-9) << what;
            ASSERT_LT(MeshPointDistance(scene.posedMesh(pair.a)).closest(c.witness_a).distance, 1e-9) << what;
            contact_cases += method == DistanceMethod::kFast;
          } else if (truth.distance < exact_below) {
            ASSERT_TRUE(c.exact) << what;
            ASSERT_NEAR(c.clearance, truth.distance, 1e-9) << what;
            ASSERT_NEAR((c.witness_a - c.witness_b).norm(), truth.distance, 1e-9) << what;
            exact_cases += method == DistanceMethod::kFast;
          } else {
            ASSERT_LE(c.lower_bound, truth.distance + 1e-9) << what;
            bound_cases += method == DistanceMethod::kFast;
          }
        }
      }
    }
  }
  // The states cover all three cases.
  EXPECT_GT(exact_cases, 5);
  EXPECT_GT(contact_cases, 2);
  EXPECT_GT(bound_cases, 50);
}

// Loose points round a box (no surface, so the nearest point is seldom the nearest of the sample
// that bounds the clearance first): the exact pass must still find it.
TEST(EnvironmentClearance, NearestOfLoosePointsRoundABoxIsExact) {
  const RobotModel arm = test::swingArm(1.0, 0.2);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  int exact_cases = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Eigen::Vector3f> points;
    while (points.size() < 40) {
      const Eigen::Vector3d p(1.0 + u(rng), u(rng), u(rng));
      if ((p - Eigen::Vector3d(1.0, 0, 0)).cwiseAbs().maxCoeff() > 0.11) points.push_back(p.cast<float>());
    }
    const EnvironmentDistanceField field(points, swingFieldParams());
    CollisionScene scene(swingScene(arm), &field);
    const int pair = armEnvironmentPair(scene);
    ASSERT_GE(pair, 0);
    Eigen::VectorXd q(1);
    q[0] = 0.002 * (trial % 5);  // the box turns (and shifts) under the points
    scene.setState({{q}, {}});
    const Truth truth = bruteForce(scene.posedMesh(scene.pairs()[std::size_t(pair)].a), points);
    for (const DistanceMethod method : {DistanceMethod::kFast, DistanceMethod::kExact}) {
      const PairClearance c = scene.clearance(pair, method, 0.1);
      if (truth.deepest > 0.0) {
        EXPECT_NEAR(c.clearance, -truth.deepest, 1e-9) << "trial " << trial;
        continue;
      }
      ASSERT_LT(truth.distance, 0.1);
      EXPECT_TRUE(c.exact) << "trial " << trial;
      EXPECT_NEAR(c.clearance, truth.distance, 1e-9) << "trial " << trial;
      exact_cases += method == DistanceMethod::kFast;
    }
  }
  EXPECT_GT(exact_cases, 10);
}

// Scan points swallowed whole by a link, none near its surface (a cable caught inside a link's
// convex collision hull): no surface sample comes near them, yet the clearance is minus the
// deepest one's depth.
TEST(EnvironmentClearance, PointsSwallowedWholeByALinkGiveTheDeepestDepth) {
  const RobotModel arm = test::swingArm(1.0, 0.3);
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 0.02);
  std::vector<Eigen::Vector3f> points;
  for (int k = 0; k < 200; ++k) points.push_back(Eigen::Vector3f(float(1.03 + n(rng)), float(0.02 + n(rng)), float(n(rng))));
  test::addSheet(points, {-1.0, -1.5, -0.6}, {3.0, 0, 0}, {0, 3.0, 0}, 0.05);
  const EnvironmentDistanceField field(points, swingFieldParams());
  CollisionScene scene(swingScene(arm), &field);
  const int pair = armEnvironmentPair(scene);
  ASSERT_GE(pair, 0);
  for (const double q0 : {0.0, 0.05, -0.1}) {
    Eigen::VectorXd q(1);
    q[0] = q0;
    scene.setState({{q}, {}});
    const Truth truth = bruteForce(scene.posedMesh(scene.pairs()[std::size_t(pair)].a), points);
    ASSERT_GT(truth.deepest, 0.05) << q0;  // the cluster's core is deep inside
    for (const DistanceMethod method : {DistanceMethod::kFast, DistanceMethod::kExact}) {
      const PairClearance c = scene.clearance(pair, method, 0.07);
      EXPECT_TRUE(c.exact) << q0;
      EXPECT_NEAR(c.clearance, -truth.deepest, 1e-9) << q0;
    }
  }
}

TEST(EnvironmentClearance, MeshPairEstimatesStayWithinTheirRelativeError) {
  const RobotModel robot = test::demoRobot();
  SceneDescription desc;
  desc.robots.push_back({"r1", robot, Eigen::Isometry3d::Identity(), ""});
  CollisionScene scene(desc, nullptr);
  std::mt19937 rng(8);
  int estimated = 0, pruned = 0;
  for (int k = 0; k < 12; ++k) {
    scene.setState({{test::randomJointState(robot, rng, 2.5)}, {}});
    for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
      const double exact = scene.clearance(int(p), DistanceMethod::kExact, INFINITY).clearance;
      const PairClearance c = scene.clearance(int(p), DistanceMethod::kFast, 0.07, true);
      const std::string what = scene.ref(scene.pairs()[p].a).name + " - " + scene.ref(scene.pairs()[p].b).name;
      if (c.exact) {
        EXPECT_NEAR(c.clearance, exact, 1e-9) << what;
        continue;
      }
      ++estimated;
      EXPECT_GT(c.lower_bound, 0.07) << what;  // only a pair shown to be farther is estimated
      EXPECT_LE(c.lower_bound, exact + 1e-9) << what;
      EXPECT_GE(c.clearance, exact - 1e-9) << what;
      EXPECT_LE(c.clearance, (1.0 + kEstimateRelativeError) * exact + 1e-9) << what;
      // The witnesses lie on the posed meshes, the estimate apart.
      EXPECT_NEAR((c.witness_a - c.witness_b).norm(), c.clearance, 1e-9) << what;
      EXPECT_LT(MeshPointDistance(scene.posedMesh(scene.pairs()[p].a)).closest(c.witness_a).distance, 1e-9) << what;
      EXPECT_LT(MeshPointDistance(scene.posedMesh(scene.pairs()[p].b)).closest(c.witness_b).distance, 1e-9) << what;
      pruned += c.clearance > exact + 1e-9;
    }
  }
  EXPECT_GT(estimated, 50);
  // The traversal does stop early for some (FCL prunes on its relative error only when the
  // absolute one is opened too): else the estimate would cost an exact query.
  EXPECT_GT(pruned, 0);
}

}  // namespace
}  // namespace twin
