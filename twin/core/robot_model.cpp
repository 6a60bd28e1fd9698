#include "twin/core/robot_model.h"

#include <cmath>
#include <string>

#include "twin/core/error.h"

namespace twin {

const char* toString(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "unknown";
}

int RobotModel::linkIndex(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return int(i);
  }
  return -1;
}

int RobotModel::jointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return int(i);
  }
  return -1;
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  names.reserve(actuated_joints.size());
  for (int j : actuated_joints) names.push_back(joints[j].name);
  return names;
}

double RobotModel::jointPosition(int joint, const Eigen::VectorXd& q) const {
  if (q.size() != dof()) {
    throw InternalError("RobotModel::jointPosition: q has " + std::to_string(q.size()) +
                        " entries, robot '" + name + "' has " + std::to_string(dof()) + " dof");
  }
  if (joint < 0 || joint >= int(joints.size())) {
    throw InternalError("RobotModel::jointPosition: no joint " + std::to_string(joint));
  }
  const Joint& j = joints[joint];
  if (!j.moves()) return 0.0;
  if (j.mimic) {
    const Mimic& m = *j.mimic;
    return m.multiplier * q[joints[m.joint].q_index] + m.offset;
  }
  return q[j.q_index];
}

bool RobotModel::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof()) return false;
  if (!q.allFinite()) return false;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = joints[i];
    if (!j.moves() || j.type == JointType::kContinuous) continue;
    const double v = jointPosition(int(i), q);
    if (v < j.limits.lower - tolerance || v > j.limits.upper + tolerance) return false;
  }
  return true;
}

std::vector<int> RobotModel::linksBelow(int joint) const {
  std::vector<int> result;
  if (joint < 0 || joint >= int(joints.size())) return result;
  std::vector<int> stack{joints[joint].child_link};
  while (!stack.empty()) {
    const int link = stack.back();
    stack.pop_back();
    result.push_back(link);
    // Push in reverse so the walk visits children in the URDF's order.
    const std::vector<int>& children = links[link].child_joints;
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      stack.push_back(joints[*it].child_link);
    }
  }
  return result;
}

}  // namespace twin
