// The rope contact filter (sim/internal/rope_contact_filter.h) against independent oracles: the
// hull-plane bound against the analytic signed distance of a box and the brute-force distance to
// a cylinder's triangles, and the filtered rope world against Bullet's own contact handler, node
// for node and bit for bit, on a rope swept over a slanted moving bar and a static block.
#include "sim/internal/rope_contact_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <random>

#include "sim/rope_simulation.h"
#include "twin/core/closest_point.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {
namespace {

using internal::HullPlanes;
using internal::hullPlanes;

double boxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(HullPlanes, BoxBoundIsTheSignedDistanceInsideAndInFrontOfFacesAndBelowItElsewhere) {
  const Eigen::Vector3d half(0.15, 0.1, 0.05);
  const Eigen::Isometry3d T = Eigen::Translation3d(0.3, -0.2, 0.5) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const HullPlanes planes = hullPlanes(makeBox(2.0 * half).transformed(T));
  ASSERT_GE(planes.planes.size(), 6u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int exact = 0, below = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d local(u(rng), u(rng), u(rng));
    const double truth = boxSignedDistance(local, half);
    const double bound = planes.lowerBound(T * local);
    ASSERT_LE(bound, truth + 1e-12) << local.transpose();
    // The early-stopping form the filter uses says the same, on either side of the bound.
    const double d = truth + 0.02 * u(rng);
    ASSERT_EQ(planes.boundExceeds(T * local, d), bound > d) << local.transpose() << " d " << d;
    const int outside = ((local.cwiseAbs() - half).array() > 0.0).count();
    if (outside <= 1) {  // inside, or the closest point lies inside a face
      EXPECT_NEAR(bound, truth, 1e-12) << local.transpose();
      ++exact;
    } else {
      ++below;
    }
  }
  EXPECT_GT(exact, 1000);
  EXPECT_GT(below, 1000);
}

TEST(HullPlanes, CylinderBoundStaysBelowTheBruteForceDistanceAndIsTheDepthInside) {
  Mesh hull = makeCylinder(0.06, 0.4, 24);
  std::swap(hull.triangles[3][1], hull.triangles[3][2]);  // one triangle wound inwards
  const HullPlanes planes = hullPlanes(hull);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  int inside = 0, outside = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d p(0.4 * u(rng), 0.4 * u(rng), u(rng));
    const double distance = closestPointOnMesh(p, hull).distance;
    const double bound = planes.lowerBound(p);
    if (bound <= 0.0) {
      EXPECT_NEAR(-bound, distance, 1e-12) << p.transpose();  // convex: depth = nearest face plane
      ++inside;
    } else {
      EXPECT_LE(bound, distance + 1e-12) << p.transpose();
      ++outside;
    }
  }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 2000);
  EXPECT_TRUE(hullPlanes(Mesh{}).planes.empty());
}

// A rope clamped at two fixed points hangs over a bar slanted at 40 degrees (its pieces' boxes are
// mostly empty, so the filter skips nodes in them) that sweeps through the rope and back, beside
// a static block; `filter` switches the contact filter.
std::vector<std::vector<Eigen::Vector3d>> sweepRope(bool filter, int* contact_steps) {
  RopeWorldParams params;
  params.contact_filter = filter;
  params.solver_iterations = 30;
  params.time_step_s = 0.002;
  RopeWorld world(params);
  Collider bar;
  bar.mesh = makeBox(Eigen::Vector3d(0.6, 0.06, 0.06));
  const Eigen::Isometry3d bar0 = Eigen::Translation3d(0, 0.25, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY());
  bar.T_world_body = bar0;
  bar.kinematic = true;
  const int moving = world.addCollider(bar);
  Collider block;
  block.mesh = makeBox(Eigen::Vector3d(0.3, 0.3, 0.2));
  block.T_world_body = Eigen::Translation3d(0.1, 0, -0.15) * Eigen::Isometry3d::Identity();
  world.addCollider(block);
  RopeParams p;
  p.length_m = 1.3;
  p.radius_m = 0.015;
  p.bending_stiffness_Nm2 = 0.1;
  world.addRope(p, RopeEnd{Eigen::Vector3d(-0.45, 0, 0.4), Eigen::Vector3d(0, 0, -1), -1},
                RopeEnd{Eigen::Vector3d(0.45, 0, 0.4), Eigen::Vector3d(0, 0, -1), -1});
  world.settle();
  std::vector<std::vector<Eigen::Vector3d>> states;
  *contact_steps = 0;
  for (int k = 1; k <= 150; ++k) {
    const double s = std::sin(M_PI * k / 150.0);  // out and back
    world.setColliderPose(moving, Eigen::Translation3d(0, -0.5 * s, -0.1 * s) * bar0);
    world.step(0.01);
    states.push_back(world.ropeNodes(0));
    if (!world.ropeContacts(0, 0.002).empty()) ++*contact_steps;
  }
  return states;
}

TEST(RopeContactFilter, GivesBulletsOwnRopeStatesBitForBit) {
  int filtered_contacts = 0, bullet_contacts = 0;
  const std::vector<std::vector<Eigen::Vector3d>> filtered = sweepRope(true, &filtered_contacts);
  const std::vector<std::vector<Eigen::Vector3d>> bullet = sweepRope(false, &bullet_contacts);
  std::cout << "[ measured ] steps with rope contacts: " << filtered_contacts << " of " << filtered.size() << "\n";
  EXPECT_GT(filtered_contacts, 20);  // the sweep really pushes the rope
  EXPECT_EQ(filtered_contacts, bullet_contacts);
  ASSERT_EQ(filtered.size(), bullet.size());
  double moved = 0.0;
  for (std::size_t k = 0; k < filtered.size(); ++k) {
    ASSERT_EQ(filtered[k].size(), bullet[k].size());
    for (std::size_t i = 0; i < filtered[k].size(); ++i) {
      ASSERT_EQ(filtered[k][i].x(), bullet[k][i].x()) << "step " << k << " node " << i;
      ASSERT_EQ(filtered[k][i].y(), bullet[k][i].y()) << "step " << k << " node " << i;
      ASSERT_EQ(filtered[k][i].z(), bullet[k][i].z()) << "step " << k << " node " << i;
      moved = std::max(moved, (filtered[k][i] - filtered[0][i]).norm());
    }
  }
  EXPECT_GT(moved, 0.1);  // the bar carried the rope a long way
}

}  // namespace
}  // namespace twin::sim
