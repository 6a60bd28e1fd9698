#include "twin/core/time_parameterization.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin {

double PtpProfile::progress(double t) const {
  if (t >= duration_s) return 1.0;
  if (t <= 0.0 || accel_time_s <= 0.0) return 0.0;
  const double ta = accel_time_s, c = cruise_end_s;
  if (t < ta) return 0.5 * t * t / (c * ta);
  if (t < c) return (t - 0.5 * ta) / c;
  const double r = duration_s - t;
  return 1.0 - 0.5 * r * r / (c * ta);
}

double PtpProfile::progressRate(double t) const {
  if (t <= 0.0 || t >= duration_s || accel_time_s <= 0.0) return 0.0;
  const double ta = accel_time_s, c = cruise_end_s;
  if (t < ta) return t / (c * ta);
  if (t < c) return 1.0 / c;
  return (duration_s - t) / (c * ta);
}

double PtpProfile::progressAcceleration(double t) const {
  if (t < 0.0 || t > duration_s || accel_time_s <= 0.0) return 0.0;
  const double ta = accel_time_s, c = cruise_end_s;
  if (t < ta) return 1.0 / (c * ta);
  if (t < c) return 0.0;
  return -1.0 / (c * ta);
}

Eigen::VectorXd PtpProfile::position(double t) const {
  if (t >= duration_s) return target;
  return start + progress(t) * delta;
}

Eigen::VectorXd PtpProfile::velocity(double t) const { return progressRate(t) * delta; }

Eigen::VectorXd PtpProfile::acceleration(double t) const {
  return progressAcceleration(t) * delta;
}

PtpProfile planPtp(const Eigen::VectorXd& start, const Eigen::VectorXd& target,
                   const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration) {
  const Eigen::Index n = start.size();
  if (target.size() != n || max_velocity.size() != n || max_acceleration.size() != n) {
    throw std::invalid_argument("planPtp: vectors of different sizes");
  }
  PtpProfile p;
  p.start = start;
  p.target = target;
  p.delta = target - start;
  // Dv, Da of the header: the slowest joint under each limit.
  double dv = 0.0, da = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = std::abs(p.delta[i]);
    if (!std::isfinite(d)) throw std::invalid_argument("planPtp: non-finite joint value");
    if (d == 0.0) continue;
    const double v = max_velocity[i], a = max_acceleration[i];
    if (!(v > 0.0) || !std::isfinite(v) || !(a > 0.0) || !std::isfinite(a)) {
      throw std::invalid_argument("planPtp: joint " + std::to_string(i) +
                                  " must move but has no positive finite limit");
    }
    dv = std::max(dv, d / v);
    da = std::max(da, d / a);
  }
  if (da == 0.0) return p;  // nothing moves: duration 0, position() is the target
  const double root = std::sqrt(da);
  if (dv >= root) {
    p.cruise_end_s = dv;
    p.accel_time_s = da / dv;
  } else {
    p.triangular = true;
    p.cruise_end_s = root;
    p.accel_time_s = root;
  }
  p.duration_s = p.cruise_end_s + p.accel_time_s;
  return p;
}

namespace {

// The step holding program time t (clamped): the last one that begins at or before t.
const TimedStep& stepAt(const std::vector<TimedStep>& steps, double& t) {
  if (steps.empty()) throw std::invalid_argument("TimedProgram: no steps");
  if (std::isnan(t)) throw std::invalid_argument("TimedProgram: t is NaN");
  t = std::clamp(t, 0.0, steps.back().end_s);
  auto it = std::upper_bound(steps.begin(), steps.end(), t,
                             [](double value, const TimedStep& s) { return value < s.begin_s; });
  if (it != steps.begin()) --it;
  return *it;
}

// Time within the step; its end maps to the profile's own duration ((begin + T) - begin need not
// be T in floating point, and the end must give the target exactly).
double localTime(const TimedStep& s, double t) {
  return t >= s.end_s ? s.profile.duration_s : t - s.begin_s;
}

}  // namespace

Eigen::VectorXd TimedProgram::position(double t) const {
  const TimedStep& s = stepAt(steps, t);
  return s.profile.position(localTime(s, t));
}

Eigen::VectorXd TimedProgram::velocity(double t) const {
  const TimedStep& s = stepAt(steps, t);
  return s.profile.velocity(localTime(s, t));
}

Eigen::VectorXd TimedProgram::acceleration(double t) const {
  const TimedStep& s = stepAt(steps, t);
  return s.profile.acceleration(localTime(s, t));
}

Trajectory TimedProgram::sample(double dt, std::size_t max_samples) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("TimedProgram::sample: dt must be positive and finite");
  }
  const double total = duration();
  const double steps_needed = std::ceil(total / dt - 1e-9);  // as Trajectory::resample
  if (!(steps_needed + 1.0 <= double(max_samples))) {
    throw InputError(source_file, "", "program " + internal::quoteForMessage(program),
                     "at most " + std::to_string(max_samples) + " samples at dt = " +
                         internal::formatForMessage(dt) + " s",
                     internal::formatForMessage(total) + " s of motion");
  }
  const std::size_t n = std::size_t(std::max(0.0, steps_needed));
  Trajectory tr;
  tr.joint_names = joint_names;
  tr.times.reserve(n + 1);
  tr.positions.reserve(n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = double(k) * dt;
    tr.times.push_back(t);
    tr.positions.push_back(position(t));
  }
  tr.times.push_back(total);
  tr.positions.push_back(position(total));
  return tr;
}

TimedProgram planProgram(const Program& program, const RobotModel& robot,
                         const Eigen::VectorXd& scan_state) {
  TimedProgram timed;
  timed.program = program.name;
  timed.source_file = program.source_file;
  timed.joint_names = robot.jointNames();
  timed.start = programStart(program, robot, scan_state);
  const int dof = robot.dof();
  Eigen::VectorXd v_limit(dof), a_limit(dof);
  for (int k = 0; k < dof; ++k) {
    const JointLimits& lim = robot.joints[std::size_t(robot.actuated_joints[std::size_t(k)])].limits;
    v_limit[k] = lim.velocity;
    a_limit[k] = lim.acceleration;
  }
  Eigen::VectorXd current = timed.start;
  double t = 0.0;
  for (std::size_t i = 0; i < program.steps.size(); ++i) {
    const ProgramStep& step = program.steps[i];
    TimedStep ts;
    ts.step = int(i);
    ts.begin_s = t;
    if (step.kind == ProgramStep::Kind::kWait) {
      ts.profile.start = ts.profile.target = current;
      ts.profile.delta = Eigen::VectorXd::Zero(dof);
      ts.profile.duration_s = step.wait_s;
    } else {
      const Eigen::VectorXd target = applyJointValues(current, step.target);
      for (int k = 0; k < dof; ++k) {
        if (target[k] == current[k] || (v_limit[k] > 0.0 && a_limit[k] > 0.0)) continue;
        const std::string& name = timed.joint_names[std::size_t(k)];
        const bool no_v = !(v_limit[k] > 0.0);
        throw InputError(program.source_file, lineRef(step.line), name,
                         std::string("a joint with a positive ") +
                             (no_v ? "velocity" : "acceleration") + " limit in " +
                             (robot.source_file.empty() ? robot.name : robot.source_file),
                         "a limit of " + internal::formatForMessage(no_v ? v_limit[k] : a_limit[k]));
      }
      ts.profile = planPtp(current, target, step.velocity_fraction * v_limit,
                           step.acceleration_fraction * a_limit);
      current = target;
    }
    t += ts.profile.duration_s;
    ts.end_s = t;
    timed.steps.push_back(std::move(ts));
  }
  return timed;
}

Trajectory programTrajectory(const Program& program, const RobotModel& robot,
                             const TimeParameterizationParams& params,
                             const Eigen::VectorXd& scan_state) {
  return planProgram(program, robot, scan_state).sample(params.sample_dt_s, params.max_samples);
}

}  // namespace twin
