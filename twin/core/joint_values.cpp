#include "twin/core/joint_values.h"

#include <algorithm>
#include <cmath>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin {

using internal::formatForMessage;

bool isAngular(const Joint& joint) {
  return joint.type == JointType::kRevolute || joint.type == JointType::kContinuous;
}

double displayToSi(const Joint& joint, double v) {
  return isAngular(joint) ? v * (M_PI / 180.0) : v * 1e-3;
}

double siToDisplay(const Joint& joint, double v) {
  return isAngular(joint) ? v * (180.0 / M_PI) : v * 1e3;
}

const char* displayUnit(const Joint& joint) { return isAngular(joint) ? "deg" : "mm"; }

std::string describeLimits(const Joint& joint) {
  const double lo = joint.limits.lower, hi = joint.limits.upper;
  if (!std::isfinite(lo) && !std::isfinite(hi)) return "unlimited";
  return "[" + formatForMessage(siToDisplay(joint, lo)) + ", " +
         formatForMessage(siToDisplay(joint, hi)) + "] " + displayUnit(joint);
}

std::vector<JointDisplayValue> readJointDisplayMap(const ConfigNode& map) {
  map.requireMap();
  std::vector<JointDisplayValue> out;
  out.reserve(map.entries.size());
  for (const auto& [name, value] : map.entries) {
    out.push_back({name, value.asDouble(), value.line});
  }
  return out;
}

namespace {

std::string actuatedList(const RobotModel& robot) {
  std::string s;
  for (const auto& n : robot.jointNames()) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? std::string("(the robot has no actuated joints)") : s;
}

}  // namespace

std::vector<JointValue> resolveJointValues(const std::vector<JointDisplayValue>& values,
                                           const RobotModel& robot, const std::string& file,
                                           const std::string& field) {
  std::vector<JointValue> out;
  out.reserve(values.size());
  for (const auto& v : values) {
    const std::string where = lineRef(v.line);
    const std::string what = field.empty() ? v.joint : field + "." + v.joint;
    const int j = robot.jointIndex(v.joint);
    if (j < 0) {
      throw InputError(file, where, what,
                       "an actuated joint of robot " + internal::quoteForMessage(robot.name) + " (" +
                           actuatedList(robot) + ")",
                       "the unknown joint " + internal::quoteForMessage(v.joint));
    }
    const Joint& joint = robot.joints[std::size_t(j)];
    if (!joint.actuated()) {
      std::string why = joint.moves() ? "a mimic joint (it follows another joint)" : "a fixed joint";
      throw InputError(file, where, what, "an actuated joint (" + actuatedList(robot) + ")", why);
    }
    const double lo = siToDisplay(joint, joint.limits.lower);
    const double hi = siToDisplay(joint, joint.limits.upper);
    if (v.value < lo - kDisplayLimitSlack || v.value > hi + kDisplayLimitSlack) {
      throw InputError(file, where, what, "a value within the limits " + describeLimits(joint),
                       formatForMessage(v.value) + " " + displayUnit(joint));
    }
    double si = displayToSi(joint, v.value);
    si = std::clamp(si, joint.limits.lower, joint.limits.upper);
    out.push_back({joint.q_index, si});
  }
  return out;
}

Eigen::VectorXd neutralJointVector(const RobotModel& robot) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(i)])];
    q[i] = std::clamp(0.0, joint.limits.lower, joint.limits.upper);
  }
  return q;
}

Eigen::VectorXd applyJointValues(Eigen::VectorXd base, const std::vector<JointValue>& values) {
  for (const auto& v : values) {
    if (v.q_index < 0 || v.q_index >= base.size()) {
      throw InternalError("applyJointValues: q index out of range");
    }
    base[v.q_index] = v.value;
  }
  return base;
}

}  // namespace twin
