// Joint values at the edges (programs, cell joint guesses, CSV): people write angles in degrees and
// prismatic strokes in millimetres; inside everything is radians and metres in the robot's q order.
// These helpers convert, check names against the robot (unknown, fixed and mimic joints named in
// the error) and check limits, with the YAML line of each value in every message.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "twin/core/config_node.h"
#include "twin/core/robot_model.h"

namespace twin {

// Revolute and continuous joints are angular (degrees at the edge), prismatic are linear (mm).
bool isAngular(const Joint& joint);
double displayToSi(const Joint& joint, double display_value);  // deg -> rad, mm -> m
double siToDisplay(const Joint& joint, double si_value);       // rad -> deg, m -> mm
const char* displayUnit(const Joint& joint);                   // "deg" or "mm"
// "[-170, 170] deg" (or "unlimited" for continuous joints).
std::string describeLimits(const Joint& joint);

// A value as written: joint name, number in display units, its line.
struct JointDisplayValue {
  std::string joint;
  double value = 0.0;
  long line = 0;
};

// A checked value: index into q and the value in SI units.
struct JointValue {
  int q_index = -1;
  double value = 0.0;
};

// A map {joint_name: number, ...} (a flow or block map). Duplicate names are refused by the YAML
// reader already.
std::vector<JointDisplayValue> readJointDisplayMap(const ConfigNode& map);

// Rounding slack at the limits, in display units: URDF limits are radians with 3-4 decimals, so a
// target taught at "170 deg" may lie 0.03 deg outside the URDF's 2.967 rad. Values within the
// slack are clamped onto the limit; farther ones are an error.
constexpr double kDisplayLimitSlack = 0.05;  // deg or mm

// Resolves names to q indices and converts to SI. Throws InputError(file, "line N", field + "." +
// joint, ...) for a name that is not an actuated joint of `robot` and for a value outside the
// joint's limits (naming the value and the limits in display units).
std::vector<JointValue> resolveJointValues(const std::vector<JointDisplayValue>& values,
                                           const RobotModel& robot, const std::string& file,
                                           const std::string& field);

// Where unnamed joints start when nothing else is known: 0 clamped into each joint's limits.
Eigen::VectorXd neutralJointVector(const RobotModel& robot);

// `base` with the resolved values written into it.
Eigen::VectorXd applyJointValues(Eigen::VectorXd base, const std::vector<JointValue>& values);

}  // namespace twin
