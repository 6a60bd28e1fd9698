// Taught program -> trajectory. Each PTP move is a synchronized trapezoidal velocity profile: all
// joints accelerate, cruise and decelerate in the same phases and arrive together, the way
// industrial controllers execute PTP ("synchro-PTP").
//
// For a move with per-joint distances d_i and limits v_i = fraction_v * URDF velocity,
// a_i = fraction_a * acceleration, the shared profile has acceleration time t_a, cruise end c and
// duration T = c + t_a; joint i moves with peak speed d_i / c and acceleration d_i / (c t_a). The
// limits require c >= d_i / v_i and c t_a >= d_i / a_i for every joint, and t_a <= c. With
// Dv = max d_i / v_i and Da = max d_i / a_i, T = c + Da / c is smallest at
//   c = max(Dv, sqrt(Da)),  t_a = Da / c.
// Dv >= sqrt(Da): trapezoid, T = Dv + Da / Dv (one joint: d/v + v/a).
// Dv <  sqrt(Da): triangle (no cruise), T = 2 sqrt(Da) (one joint: 2 sqrt(d/a)).
// The velocity-limiting and the acceleration-limiting joints may differ; no joint exceeds either
// of its limits, and none is faster than needed.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "twin/core/program.h"
#include "twin/core/robot_model.h"
#include "twin/core/trajectory.h"

namespace twin {

struct TimeParameterizationParams {
  double sample_dt_s = 0.01;             // sampling of the resulting trajectory
  std::size_t max_samples = 20'000'000;  // refuse programs that would sample to more
};

// One synchronized move from `start` by `delta` (SI, q order); time runs from 0 to duration_s.
struct PtpProfile {
  Eigen::VectorXd start;
  Eigen::VectorXd target;  // returned exactly at t >= duration_s
  Eigen::VectorXd delta;   // target - start
  double accel_time_s = 0.0;   // t_a: accelerate on [0, t_a], decelerate on [c, T]
  double cruise_end_s = 0.0;   // c
  double duration_s = 0.0;     // T = c + t_a; 0 when nothing moves
  bool triangular = false;     // no cruise phase (t_a == c)

  // Normalized progress s(t) in [0, 1] and its derivatives; clamped outside [0, T].
  double progress(double t) const;
  double progressRate(double t) const;
  double progressAcceleration(double t) const;
  // Joint positions (exactly start + delta at t >= T), velocities, accelerations.
  Eigen::VectorXd position(double t) const;
  Eigen::VectorXd velocity(double t) const;
  Eigen::VectorXd acceleration(double t) const;
};

// Plans one move. `max_velocity` and `max_acceleration` are per joint (already scaled by the
// fractions); a joint that must move with a non-positive or non-finite limit is a
// std::invalid_argument (planProgram reports it as an InputError naming the robot and joint).
PtpProfile planPtp(const Eigen::VectorXd& start, const Eigen::VectorXd& target,
                   const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration);

struct TimedStep {
  int step = -1;           // index into Program::steps
  double begin_s = 0.0;    // program time
  double end_s = 0.0;
  PtpProfile profile;      // waits: zero delta, duration = wait
};

struct TimedProgram {
  std::string program;
  std::string source_file;
  std::vector<std::string> joint_names;
  Eigen::VectorXd start;
  std::vector<TimedStep> steps;  // in program order, contiguous in time from 0

  double duration() const { return steps.empty() ? 0.0 : steps.back().end_s; }
  // At program time t (clamped to [0, duration]).
  Eigen::VectorXd position(double t) const;
  Eigen::VectorXd velocity(double t) const;
  Eigen::VectorXd acceleration(double t) const;
  // Samples at k * dt and exactly at duration() (see Trajectory::resample); throws InputError
  // naming the program when more than max_samples would be needed.
  Trajectory sample(double dt, std::size_t max_samples = 20'000'000) const;
};

// Times every step of `program` on `robot` from programStart(program, robot, scan_state).
// Throws InputError(program file, step's line, joint, ...) when a joint must move but the robot
// (its URDF named in the message) gives it no positive velocity or acceleration limit.
TimedProgram planProgram(const Program& program, const RobotModel& robot,
                         const Eigen::VectorXd& scan_state = Eigen::VectorXd());

// planProgram(...).sample(params.sample_dt_s).
Trajectory programTrajectory(const Program& program, const RobotModel& robot,
                             const TimeParameterizationParams& params = {},
                             const Eigen::VectorXd& scan_state = Eigen::VectorXd());

}  // namespace twin
