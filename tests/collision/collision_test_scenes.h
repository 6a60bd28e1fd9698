// Small scenes for the collision tests: a one-joint arm swinging a box about z, and point sheets
// sampled on planes and box faces (the "scans" of analytic obstacles).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "collision/environment_distance_field.h"
#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/robot_loader.h"

namespace twin::test {

// base -> j1 (revolute about z) -> arm: a box of edge `edge` centred at (radius, 0, 0) of the
// arm frame; optionally a second joint j2 (about z at x = radius) with a box `tip` beyond it, and
// a geometry-less tool0 between arm and tip so adjacency through it is exercised.
inline RobotModel swingArm(double radius = 1.0, double edge = 0.1, bool with_tip = false) {
  const std::string r = std::to_string(radius), e = std::to_string(edge);
  std::string urdf = "<robot name=\"swing\"><link name=\"base\"><collision><geometry><box size=\"0.2 0.2 0.2\"/></geometry></collision></link>"
                     "<link name=\"arm\"><collision><origin xyz=\"" + r + " 0 0\"/><geometry><box size=\"" + e + " " + e + " " + e +
                     "\"/></geometry></collision></link>"
                     "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 0 1\"/>"
                     "<limit lower=\"-3\" upper=\"3\" velocity=\"40\" effort=\"1\"/></joint>";
  if (with_tip) {
    urdf += "<link name=\"tool0\"/><joint name=\"fix\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tool0\"/><origin xyz=\"" + r +
            " 0 0\"/></joint><link name=\"tip\"><collision><origin xyz=\"0.2 0 0\"/><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>"
            "<joint name=\"j2\" type=\"revolute\"><parent link=\"tool0\"/><child link=\"tip\"/><axis xyz=\"0 0 1\"/>"
            "<limit lower=\"-3\" upper=\"3\" velocity=\"40\" effort=\"1\"/></joint>";
  }
  urdf += "</robot>";
  return parseRobotModel(urdf, "swing.urdf", [](const std::string& f) -> Mesh {
    throw InputError("swing.urdf", "mesh", f, "no meshes", f);
  });
}

// Points on the rectangle origin + u * a + v * b, u, v in [0, 1], at `spacing`.
inline void addSheet(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3d& origin, const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b, double spacing) {
  const int na = std::max(1, int(std::ceil(a.norm() / spacing))), nb = std::max(1, int(std::ceil(b.norm() / spacing)));
  for (int i = 0; i <= na; ++i) {
    for (int j = 0; j <= nb; ++j) out.push_back((origin + a * (double(i) / na) + b * (double(j) / nb)).cast<float>());
  }
}

// The six faces of an axis-aligned box.
inline void addBoxSurface(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          double spacing) {
  const Eigen::Vector3d d = hi - lo;
  const Eigen::Vector3d ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  addSheet(out, lo, ey, ez, spacing);
  addSheet(out, lo + ex, ey, ez, spacing);
  addSheet(out, lo, ex, ez, spacing);
  addSheet(out, lo + ey, ex, ez, spacing);
  addSheet(out, lo, ex, ey, spacing);
  addSheet(out, lo + ez, ex, ey, spacing);
}

// Points on the faces of a box of `size` centred at `centre`, turned by yaw about z.
inline void addTurnedBox(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                         double yaw_deg, double spacing) {
  std::vector<Eigen::Vector3f> local;
  addBoxSurface(local, -size / 2, size / 2, spacing);
  const Eigen::Isometry3d T = Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  for (const auto& p : local) out.push_back((T * p.cast<double>()).cast<float>());
}

// scenarios/demo/cell.yaml's fixture_table (1.2 x 0.8, top at 0.85) and fixture_part (0.6 x 0.35 x
// 0.25 on it), both at (2.1, 0.6) turned 15 deg, raised by dz; points at the given spacings.
inline void addDemoFixture(std::vector<Eigen::Vector3f>& out, double dz, double table_spacing, double part_spacing) {
  addTurnedBox(out, {2.1, 0.6, 0.835 + dz}, {1.2, 0.8, 0.03}, 15.0, table_spacing);
  addTurnedBox(out, {2.1, 0.6, 0.975 + dz}, {0.6, 0.35, 0.25}, 15.0, part_spacing);
}

// The distance field of `twin check` on the demo cell's scale: 15 mm voxels, 0.3 m truncation.
inline DistanceFieldParams demoFieldParams() {
  DistanceFieldParams fp;
  fp.voxel_m = 0.015;
  fp.truncation_m = 0.3;
  return fp;
}

// HarnessTwin's demo robot ht_r6 (collision meshes only).
inline RobotModel demoRobot() {
  RobotLoadOptions lo;
  lo.load_visual = false;
  return loadRobotModel(sourceDir() / "assets/robots/ht_r6/ht_r6.urdf", lo);
}

// A joint state drawn uniformly within the robot's limits, clipped to [-bound, bound].
template <class Rng>
Eigen::VectorXd randomJointState(const RobotModel& robot, Rng& rng, double bound) {
  Eigen::VectorXd q(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) {
    const auto& lim = robot.joints[std::size_t(robot.actuated_joints[std::size_t(j)])].limits;
    q[j] = std::uniform_real_distribution<double>(std::max(lim.lower, -bound), std::min(lim.upper, bound))(rng);
  }
  return q;
}

}  // namespace twin::test
