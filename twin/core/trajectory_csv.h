// Trajectories as CSV, the format robot controllers and spreadsheets export:
//
//   # optional comments (anything after '#' on a line), blank lines ignored
//   time, joint_a1_deg, joint_a2_deg, ..., joint_e1
//   0.000, 0.0, -90.0, ..., 0.25
//   0.004, 0.1, -89.9, ..., 0.25
//
// The first column is `time` (seconds; `time_s` also accepted). Every other column is an actuated
// joint of the robot, in any order, each exactly once: a `_deg` suffix means degrees (revolute and
// continuous joints only), no suffix means SI units (radians, metres). Comma separated, spaces
// around values allowed, decimal point '.', parsed with std::from_chars (locale-independent).
//
// Refused with InputError(file, "line N", column/joint, ...): unknown or duplicate columns (the
// header line), missing joints, wrong column counts (also what decimal commas produce), empty,
// non-numeric, NaN or infinite values, non-increasing time, no data rows, values outside the joint
// limits and speeds above the velocity limits (TrajectoryCheckOptions).
#pragma once

#include <filesystem>
#include <string>

#include "twin/core/robot_model.h"
#include "twin/core/trajectory.h"

namespace twin {

Trajectory readTrajectoryCsv(const std::filesystem::path& file, const RobotModel& robot,
                             const TrajectoryCheckOptions& options = {});
Trajectory parseTrajectoryCsv(const std::string& text, const std::string& name_for_errors,
                              const RobotModel& robot, const TrajectoryCheckOptions& options = {});

struct TrajectoryCsvWriteOptions {
  // Angular joints as `<name>_deg` columns in degrees (prismatic joints stay in metres).
  bool angles_in_degrees = true;
};

// Text of the CSV: header, then one row per sample with shortest round-trip numbers (to_chars), so
// an SI file reads back bit-identical. `robot` supplies joint types for the degree columns; the
// trajectory's joint_names must be robot.jointNames().
std::string formatTrajectoryCsv(const Trajectory& trajectory, const RobotModel& robot,
                                const TrajectoryCsvWriteOptions& options = {});
// Written atomically (atomic_file.h).
void writeTrajectoryCsv(const std::filesystem::path& file, const Trajectory& trajectory,
                        const RobotModel& robot, const TrajectoryCsvWriteOptions& options = {});

}  // namespace twin
