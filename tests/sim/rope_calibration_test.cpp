// Sim-to-scan comparison and calibration against analytic and synthetic oracles: a perfectly
// flexible rope (EI = 0) between clamps holding the catenary's own end tangents settles onto the
// analytic catenary (mean and max distance well under a radius); a "scan" made by settling a
// rope of known stiffness is matched after calibration from a wrong starting stiffness.
#include "sim/rope_calibration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "sim/catenary.h"
#include "twin/core/error.h"
#include "twin/core/robot_loader.h"

namespace twin::sim {
namespace {

// A robot that is only its root link (no geometry): the clamps are fixed in the world.
RobotModel fixedWorld() {
  return parseRobotModel("<robot name=\"w\"><link name=\"world\"/></robot>", "w.urdf",
                         [](const std::string& f) -> Mesh { throw InputError(f, "", "mesh", "none", f); });
}

// A clamp frame at p whose x axis is t.
Eigen::Isometry3d frameAlong(const Eigen::Vector3d& p, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), t.normalized()).toRotationMatrix();
  T.translation() = p;
  return T;
}

RopeSpec catenarySpec(double ei) {
  const Eigen::Vector3d a(0, 0, 1), b(0.9, 0.2, 1.1);
  const double L = 1.4;
  const Catenary cat = Catenary::between(a, b, L);
  RopeSpec s;
  s.harness_id = 1;
  s.name = "cat";
  s.centerline = cat.sample(200);
  s.radius = {0.015};
  s.length_m = L;
  s.material.bending_stiffness_Nm2 = ei;
  s.clamp_a = {"a", 0, frameAlong(a, cat.tangentAt(0.0))};
  s.clamp_b = {"b", 0, frameAlong(b, -cat.tangentAt(L))};
  return s;
}

TEST(RopeCalibration, FlexibleRopeMatchesTheAnalyticCatenary) {
  const RobotModel world = fixedWorld();
  const RobotColliders colliders(world);
  const SimToScan r = compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), catenarySpec(0.0), {});
  std::cout << "[ measured ] EI 0 vs catenary: mean " << r.mean_over_radius << ", max " << r.max_over_radius << " radii\n";
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.mean_over_radius, 0.3);
  EXPECT_LT(r.max_over_radius, 1.0);
  // A stiff rope does not hang on the catenary.
  const SimToScan stiff = compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), catenarySpec(3.0), {});
  EXPECT_GT(stiff.mean_over_radius, 2.0 * r.mean_over_radius);
}

TEST(RopeCalibration, RecoversTheStiffnessOfASyntheticScan) {
  const RobotModel world = fixedWorld();
  const RobotColliders colliders(world);
  RopeSpec truth = catenarySpec(0.8);
  const SimToScan scan = compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), truth, {});
  RopeSpec start = truth;
  start.centerline = scan.settled;  // the "scanned" centerline
  start.material.bending_stiffness_Nm2 = 0.02;
  RopeCalibrationParams p;
  p.length_evaluations = 0;
  const RopeCalibrationResult res =
      calibrateRope(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), start, {}, p);
  std::cout << "[ measured ] calibration: EI " << res.bending_stiffness_Nm2 << " (truth 0.8), mean "
            << res.initial.mean_over_radius << " -> " << res.calibrated.mean_over_radius << " radii, "
            << res.evaluations << " settles\n";
  EXPECT_LT(res.calibrated.mean_over_radius, res.initial.mean_over_radius);
  EXPECT_LT(res.calibrated.mean_over_radius, 0.2);
  EXPECT_GT(res.bending_stiffness_Nm2, 0.4);
  EXPECT_LT(res.bending_stiffness_Nm2, 1.6);
  EXPECT_NEAR(res.rest_length_m, 1.4, 1e-12);
}

}  // namespace
}  // namespace twin::sim
