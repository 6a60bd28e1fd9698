// Taught robot programs (what a robot programmer writes on the teach pendant), read from YAML:
//
//   program: weld_seam_1        # required: the program's name
//   robot: r1                   # optional: the robot's name in the cell; checked when given
//   description: seam 1, left   # optional free text
//   velocity: 1.0               # optional default velocity fraction of PTP steps, (0, 1], 1.0
//   acceleration: 1.0           # optional default acceleration fraction, (0, 1], 1.0
//   start_deg: {joint_a1: 0, joint_a2: -90}   # optional start; see "Start" below
//   steps:                      # required, at least one
//     - ptp: {joint_a1: 30, joint_a2: -60}    # joint targets; joints not named keep their value
//       velocity: 0.5           # optional fraction of the URDF velocity limits, (0, 1]
//       acceleration: 0.3       # optional fraction of the acceleration limits, (0, 1]
//       label: approach         # optional name shown in reports
//     - wait: 1.5               # seconds, [0, 86400]; holds position
//       label: dwell            # optional
//
// Units at the edge (joint_values.h): revolute and continuous joints in degrees, prismatic joints
// in millimetres; inside, Program holds radians and metres in the robot's q order.
//
// Start: start_deg if given (joints it does not name: the scan state, else 0 clamped into the
// limits); without start_deg the program starts at its first PTP target (filled the same way), so
// the motion from wherever the robot was scanned to the first target is not part of the program.
//
// Every error is an InputError naming the file and "line N": unknown keys (a typo is never
// ignored), duplicate keys, wrong types, unknown or non-actuated joints, targets outside the
// limits (the joint, the value and the limits), fractions outside (0, 1], a robot name that is not
// the one the cell assigns the program to.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "twin/core/joint_values.h"
#include "twin/core/robot_model.h"

namespace twin {

struct ProgramStep {
  enum class Kind { kPtp, kWait };
  Kind kind = Kind::kPtp;
  std::string label;
  long line = 0;  // first line of the step in the file
  // kPtp: the joints named in the target (SI, q indices); the others keep their value.
  std::vector<JointValue> target;
  double velocity_fraction = 1.0;
  double acceleration_fraction = 1.0;
  // kWait
  double wait_s = 0.0;
};

struct Program {
  std::string name;
  std::string robot;  // as written in the file (may be empty)
  std::string description;
  std::string source_file;
  std::vector<std::string> joint_names;  // the robot's q order the values refer to
  bool has_start = false;
  std::vector<JointValue> start;  // the joints start_deg names
  std::vector<ProgramStep> steps;
};

// `expected_robot`: the name the cell gives the robot running this program; when both it and the
// file's `robot:` are non-empty they must match.
Program parseProgram(const std::string& yaml_text, const std::string& name_for_errors,
                     const RobotModel& robot, const std::string& expected_robot = "");
Program loadProgram(const std::filesystem::path& file, const RobotModel& robot,
                    const std::string& expected_robot = "");

// The joint vector the program starts from (see "Start" above); `scan_state` may be empty
// (size 0) when no fitted state is known.
Eigen::VectorXd programStart(const Program& program, const RobotModel& robot,
                             const Eigen::VectorXd& scan_state);

}  // namespace twin
