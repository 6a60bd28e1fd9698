// A ring clamp of the tests on analytic tubes: a 36 x 90 x 90 mm body with a 25 mm bore, its
// harness axis along x turned by `yaw` about z, at `at` (world frame).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "reconstruction/clamp_cutting_planes.h"

namespace twin::test {

inline ClampCuttingPlanes ringClampAt(const Eigen::Vector3d& at, double yaw, int index) {
  HarnessClamp c;
  c.name = "c" + std::to_string(index);
  c.body = Eigen::AlignedBox3d(Eigen::Vector3d(-0.018, -0.045, -0.045), Eigen::Vector3d(0.018, 0.045, 0.045));
  c.bore_radius_m = 0.025;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = at;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return clampCuttingPlanes(c, T, index);
}

}  // namespace twin::test
