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
#include "sim/harness_geometry.h"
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

// Where the scan saw no harness the reconstruction bridges the span straight (interpolated). A
// flexible rope hangs on its catenary, below such a chord: compared with the bridge it looks
// wrong, compared only where the scan saw it, it is right.
TEST(RopeCalibration, BridgedSpansOfTheScanAreNotCompared) {
  const RobotModel world = fixedWorld();
  const RobotColliders colliders(world);
  RopeSpec spec = catenarySpec(0.0);
  const std::size_t n = spec.centerline.size(), lo = n / 3, hi = 2 * n / 3;
  const Eigen::Vector3d p = spec.centerline[lo], q = spec.centerline[hi];
  spec.interpolated.assign(n, false);
  for (std::size_t i = lo; i <= hi; ++i) {
    spec.centerline[i] = p + (q - p) * (double(i - lo) / double(hi - lo));
    spec.interpolated[i] = true;
  }
  const SimToScan seen = compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), spec, {});
  RopeSpec unflagged = spec;
  unflagged.interpolated.clear();
  const SimToScan all = compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), unflagged, {});
  std::cout << "[ measured ] catenary vs a scan bridged over its middle third: " << all.mean_over_radius
            << " radii over every node, " << seen.mean_over_radius << " over the " << seen.compared_nodes << " of "
            << seen.settled.size() << " nodes near seen parts\n";
  EXPECT_GT(all.max_over_radius, 2.0);
  EXPECT_LT(seen.mean_over_radius, 0.3);
  EXPECT_LT(seen.max_over_radius, 1.0);
  EXPECT_EQ(all.compared_nodes, int(all.settled.size()));
  EXPECT_LT(seen.compared_nodes, int(0.8 * seen.settled.size()));
  EXPECT_GT(seen.compared_nodes, int(0.5 * seen.settled.size()));
}

// A rope that rests on another harness in the scan: settled without it, it sags through where
// the other one is; with the other harness as a fixed tube it lies where the scan saw it.
TEST(RopeCalibration, ARopeRestingOnAnotherHarnessIsComparedWithItInPlace) {
  const RobotModel world = fixedWorld();
  const RobotColliders colliders(world);
  RopeSpec spec = catenarySpec(0.05);
  double lowest = INFINITY;
  for (const Eigen::Vector3d& c : spec.centerline) lowest = std::min(lowest, c.z());
  // A 30 mm harness crossing under the middle, 10 cm above the free rope's lowest point.
  const Eigen::Vector3d mid = spec.centerline[spec.centerline.size() / 2];
  const double r = 0.03;
  const std::vector<Eigen::Vector3d> under = {Eigen::Vector3d(mid.x() - 0.1, mid.y() - 0.4, lowest + 0.1),
                                              Eigen::Vector3d(mid.x() + 0.1, mid.y() + 0.4, lowest + 0.1)};
  const std::vector<Mesh> other = {tubeObstacle(under, {r, r}, 0.03)};
  // The rope is laid over it: it starts on its catenary with the dip cut off above the other one.
  for (Eigen::Vector3d& c : spec.centerline) c.z() = std::max(c.z(), lowest + 0.1 + r + 0.015 + 0.01);
  const SimToScan scan =
      compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), spec, {}, {}, other);
  // It rests on the other one (the slack hangs in a loop either side): nodes touch its tube, and
  // none is inside it.
  double nearest = INFINITY;
  for (const Eigen::Vector3d& c : scan.settled) nearest = std::min(nearest, distanceToPolyline(c, under));
  ASSERT_LT(nearest, r + 0.015 + 0.005) << "the rope does not touch the other harness";
  ASSERT_GT(nearest, r + 0.015 - 0.005) << "the rope passes through the other harness";
  RopeSpec scanned = spec;
  scanned.centerline = scan.settled;
  const SimToScan with =
      compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), scanned, {}, {}, other);
  const SimToScan without = compareWithScan(world, colliders, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), scanned, {});
  std::cout << "[ measured ] rope resting on another harness: " << with.mean_over_radius << " radii with it, "
            << without.mean_over_radius << " without\n";
  EXPECT_LT(with.mean_over_radius, 0.3);
  EXPECT_GT(without.mean_over_radius, 2.0);
}

}  // namespace
}  // namespace twin::sim
