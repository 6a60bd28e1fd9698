#include "twin/core/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"
#include "twin/core/joint_values.h"

namespace twin {

using internal::formatForMessage;

double Trajectory::startTime() const { return times.empty() ? 0.0 : times.front(); }
double Trajectory::endTime() const { return times.empty() ? 0.0 : times.back(); }

Eigen::VectorXd Trajectory::sample(double t) const {
  if (times.empty() || positions.size() != times.size()) {
    throw std::invalid_argument("Trajectory::sample: empty or inconsistent trajectory");
  }
  if (std::isnan(t)) throw std::invalid_argument("Trajectory::sample: t is NaN");
  if (t <= times.front()) return positions.front();
  if (t >= times.back()) return positions.back();
  // First sample strictly after t; t lies in [times[i-1], times[i]).
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t i = std::size_t(it - times.begin());
  const double t0 = times[i - 1], t1 = times[i];
  const double u = (t - t0) / (t1 - t0);
  return positions[i - 1] + u * (positions[i] - positions[i - 1]);
}

Trajectory Trajectory::resample(double dt, std::size_t max_samples) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("Trajectory::resample: dt must be positive and finite");
  }
  if (times.empty()) throw std::invalid_argument("Trajectory::resample: empty trajectory");
  const double span = duration();
  // Number of full steps; a remainder below 1e-9 dt is rounding, not a step of its own.
  const double steps = std::ceil(span / dt - 1e-9);
  if (!(steps + 1.0 <= double(max_samples))) {
    throw std::invalid_argument("Trajectory::resample: more than max_samples samples");
  }
  const std::size_t n = std::size_t(std::max(0.0, steps));
  Trajectory out;
  out.joint_names = joint_names;
  out.times.reserve(n + 1);
  out.positions.reserve(n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = startTime() + double(k) * dt;
    out.times.push_back(t);
    out.positions.push_back(sample(t));
  }
  out.times.push_back(endTime());
  out.positions.push_back(positions.back());
  return out;
}

void Trajectory::validate(const RobotModel& robot, const std::string& source,
                          const TrajectoryCheckOptions& options) const {
  validateTrajectory(*this, robot, source,
                     [](std::size_t i) { return "sample " + std::to_string(i); }, options);
}

void validateTrajectory(const Trajectory& tr, const RobotModel& robot, const std::string& source,
                        const SamplePlace& place, const TrajectoryCheckOptions& options) {
  const std::vector<std::string> names = robot.jointNames();
  if (tr.joint_names != names) {
    std::string want, got;
    for (const auto& n : names) want += (want.empty() ? "" : ", ") + n;
    for (const auto& n : tr.joint_names) got += (got.empty() ? "" : ", ") + n;
    throw InputError(source, "joint names", "joint_names",
                     "the actuated joints of robot " + internal::quoteForMessage(robot.name) + " in order (" +
                         want + ")",
                     "(" + got + ")");
  }
  if (tr.times.empty()) {
    throw InputError(source, "", "samples", "at least one sample", "none");
  }
  if (tr.positions.size() != tr.times.size()) {
    throw InputError(source, "", "samples", std::to_string(tr.times.size()) + " position vectors",
                     std::to_string(tr.positions.size()));
  }
  const int dof = robot.dof();
  for (std::size_t i = 0; i < tr.times.size(); ++i) {
    const double t = tr.times[i];
    if (!std::isfinite(t)) {
      throw InputError(source, place(i), "time", "a finite time in seconds", "a non-finite value");
    }
    if (i > 0 && !(t > tr.times[i - 1])) {
      throw InputError(source, place(i), "time",
                       "a time later than the previous sample's " +
                           formatForMessage(tr.times[i - 1]) + " s",
                       formatForMessage(t) + " s");
    }
    const Eigen::VectorXd& q = tr.positions[i];
    if (q.size() != dof) {
      throw InputError(source, place(i), "positions", std::to_string(dof) + " joint values",
                       std::to_string(q.size()));
    }
    for (int k = 0; k < dof; ++k) {
      const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(k)])];
      if (!std::isfinite(q[k])) {
        throw InputError(source, place(i), joint.name, "a finite value", "a non-finite value");
      }
      if (q[k] < joint.limits.lower - options.position_tolerance ||
          q[k] > joint.limits.upper + options.position_tolerance) {
        throw InputError(source, place(i), joint.name,
                         "a value within the limits " + describeLimits(joint),
                         formatForMessage(siToDisplay(joint, q[k])) + " " + displayUnit(joint));
      }
      if (!options.check_velocity || i == 0 || !(joint.limits.velocity > 0.0)) continue;
      const double dt = t - tr.times[i - 1];
      const double v = std::abs(q[k] - tr.positions[i - 1][k]) / dt;
      const double limit = joint.limits.velocity * (1.0 + options.velocity_tolerance) +
                           options.velocity_tolerance_abs;
      if (v > limit) {
        const std::string unit = std::string(displayUnit(joint)) + "/s";
        throw InputError(source, place(i), joint.name,
                         "a speed within the velocity limit " +
                             formatForMessage(siToDisplay(joint, joint.limits.velocity)) + " " +
                             unit,
                         formatForMessage(siToDisplay(joint, v)) + " " + unit + " since t = " +
                             formatForMessage(tr.times[i - 1]) + " s");
      }
    }
  }
}

}  // namespace twin
