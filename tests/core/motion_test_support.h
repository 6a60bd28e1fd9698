// Shared by the trajectory, program, time-parameterization and cell tests: a small robot built by
// hand (base -> a1 (revolute, +-170 deg) -> a2 (revolute, -120..60 deg) -> e1 (prismatic,
// 0..500 mm) -> a3 (continuous), a fixed tool joint and a mimic finger; limits chosen so the
// analytic profile times are simple) and a helper that captures the InputError of a call.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "twin/core/error.h"
#include "twin/core/robot_model.h"

namespace twin::test {

inline RobotModel trajectoryTestRobot() {
  RobotModel r;
  r.name = "hand_robot";
  r.source_file = "hand_robot.urdf";
  const char* link_names[] = {"base_link", "link_1", "link_2", "slide", "link_3", "tool", "finger"};
  for (const char* n : link_names) {
    Link l;
    l.name = n;
    r.links.push_back(l);
  }
  r.root_link = 0;
  auto add = [&](const std::string& name, JointType type, int parent, int child, double lo,
                 double hi, double v, double a) {
    Joint j;
    j.name = name;
    j.type = type;
    j.parent_link = parent;
    j.child_link = child;
    j.limits.lower = lo;
    j.limits.upper = hi;
    j.limits.velocity = v;
    j.limits.acceleration = a;
    r.joints.push_back(j);
    const int index = int(r.joints.size()) - 1;
    r.links[std::size_t(child)].parent_joint = index;
    r.links[std::size_t(parent)].child_joints.push_back(index);
    return index;
  };
  const double deg = M_PI / 180.0;
  add("a1", JointType::kRevolute, 0, 1, -170 * deg, 170 * deg, 2.0, 4.0);
  add("a2", JointType::kRevolute, 1, 2, -120 * deg, 60 * deg, 1.0, 2.0);
  add("e1", JointType::kPrismatic, 2, 3, 0.0, 0.5, 0.25, 0.5);
  add("a3", JointType::kContinuous, 3, 4, -INFINITY, INFINITY, 3.0, 6.0);
  add("tool_joint", JointType::kFixed, 4, 5, 0, 0, 0, 0);
  const int finger = add("finger_joint", JointType::kPrismatic, 5, 6, 0.0, 0.04, 0.1, 0.2);
  r.joints[std::size_t(finger)].mimic = Mimic{2, 0.1, 0.0};
  for (int i = 0; i < 4; ++i) {
    r.joints[std::size_t(i)].q_index = i;
    r.actuated_joints.push_back(i);
  }
  return r;
}

// The InputError `f` throws; a test failure (and an empty error) when it throws none.
template <typename F>
InputError inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", "", "", "", "");
}

}  // namespace twin::test
