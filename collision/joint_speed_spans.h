// Joint speed bounds of a robot motion span by span, for the sampler's MotionSpan
// (clearance_sampling.h): a step that follows the actual motion instead of one global bound.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "twin/core/time_parameterization.h"
#include "twin/core/trajectory.h"

namespace twin {

struct JointSpeedSpan {
  double t0_s = 0.0, t1_s = 0.0;
  Eigen::VectorXd speed;  // per actuated joint: bounds |qdot| on [t0_s, t1_s]
  // Signed, |velocity| = speed: the joints move along it, qdot(t) = lambda(t) velocity with
  // 0 <= lambda(t) <= 1 (a synchro-PTP move is a straight line in joint space).
  Eigen::VectorXd velocity;
};

// A synchro-PTP program: each phase (accelerate, cruise, decelerate) cut into pieces of at most
// max_piece_s. A joint's speed is |delta| times the progress rate (time_parameterization.h), which
// is linear within a piece, so its largest value is at a piece end: the bounds are exact there.
// Waits are spans of zero speed. Sorted, contiguous from 0 to timed.duration().
std::vector<JointSpeedSpan> programJointSpeedSpans(const TimedProgram& timed, double max_piece_s = 0.05);

// A trajectory, linear between its samples: one span per sample gap, |dq| / dt.
std::vector<JointSpeedSpan> trajectoryJointSpeedSpans(const Trajectory& trajectory);

// The span holding t, or null.
const JointSpeedSpan* jointSpeedSpanAt(const std::vector<JointSpeedSpan>& spans, double t);

}  // namespace twin
