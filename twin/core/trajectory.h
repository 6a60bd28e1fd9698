// A joint-space trajectory: samples of the actuated joint vector (the robot's q order, radians and
// metres) over time (seconds), linearly interpolated between samples. Programs become trajectories
// (time_parameterization.h), CSV files are read into them (trajectory_csv.h), and the check stage
// runs them through forward kinematics.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "twin/core/robot_model.h"

namespace twin {

struct TrajectoryCheckOptions {
  // Joint limits: slack for rounding (rad or m).
  double position_tolerance = 1e-9;
  // Finite-difference velocities may exceed the URDF limit by this fraction (samples rounded in a
  // CSV file, e.g. 0.001 deg at 4 ms, look faster than they are) plus the absolute slack.
  double velocity_tolerance = 0.01;
  double velocity_tolerance_abs = 1e-9;  // rad/s or m/s
  bool check_velocity = true;
};

struct Trajectory {
  std::vector<std::string> joint_names;     // the robot's actuated joints, in q order
  std::vector<double> times;                // s, strictly increasing
  std::vector<Eigen::VectorXd> positions;   // one per time, joint_names.size() each

  bool empty() const { return times.empty(); }
  std::size_t size() const { return times.size(); }
  double startTime() const;  // 0 when empty
  double endTime() const;    // 0 when empty
  double duration() const { return endTime() - startTime(); }

  // Linear interpolation between the samples around t, clamped to the first/last sample outside
  // [startTime, endTime]. Throws std::invalid_argument when empty or t is NaN.
  Eigen::VectorXd sample(double t) const;

  // Samples at startTime + k * dt, plus a final sample exactly at endTime (the last step is shorter
  // when dt does not divide the duration; a remainder below 1e-9 dt is merged into the last step).
  // Throws std::invalid_argument for dt <= 0, non-finite dt, or more than `max_samples` samples.
  Trajectory resample(double dt, std::size_t max_samples = 50'000'000) const;

  // Throws InputError(source, "sample N" ...) unless: joint_names are robot.jointNames() in order,
  // there is at least one sample, times are finite and strictly increasing, positions are finite
  // with robot.dof() entries, within the joint limits, and the velocity between consecutive samples
  // is within the URDF velocity limits (with options' tolerance; a limit of 0 means "not given").
  void validate(const RobotModel& robot, const std::string& source,
                const TrajectoryCheckOptions& options = {}) const;
};

// validate() with the place of each sample supplied by the caller (the CSV reader names lines).
using SamplePlace = std::function<std::string(std::size_t sample)>;
void validateTrajectory(const Trajectory& trajectory, const RobotModel& robot,
                        const std::string& source, const SamplePlace& place,
                        const TrajectoryCheckOptions& options = {});

}  // namespace twin
