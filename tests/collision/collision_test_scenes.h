// Small scenes for the collision tests: a one-joint arm swinging a box about z, and point sheets
// sampled on planes and box faces (the "scans" of analytic obstacles).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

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

}  // namespace twin::test
