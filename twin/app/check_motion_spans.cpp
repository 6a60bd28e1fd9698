#include "twin/app/internal/check_motion_spans.h"

#include <algorithm>
#include <cmath>

#include "collision/joint_speed_spans.h"

namespace twin::app {

std::vector<MotionSpan> checkMotionSpans(const CheckInputs& in, double max_piece_s) {
  const int moving = in.motion.robot;
  std::vector<JointSpeedSpan> robot;
  if (in.motion.timed) robot = programJointSpeedSpans(*in.motion.timed, max_piece_s);
  else if (in.motion.trajectory) robot = trajectoryJointSpeedSpans(*in.motion.trajectory);
  const std::vector<double>& rope_t = in.ropes.times_s;
  std::vector<double> edges = {0.0, in.motion.duration_s};
  for (const JointSpeedSpan& s : robot) edges.push_back(s.t0_s), edges.push_back(s.t1_s);
  for (double t : rope_t) edges.push_back(t);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<MotionSpan> out;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    MotionSpan span;
    span.t0_s = edges[k];
    span.t1_s = edges[k + 1];
    const double mid = 0.5 * (span.t0_s + span.t1_s);
    for (std::size_t r = 0; r < in.robots.size(); ++r) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(in.robots[r].model.dof());
      Eigen::VectorXd along = v;
      bool straight = true;  // the robot moves along `along` (at rest: zero)
      if (int(r) == moving) {
        // Outside the program's spans the motion holds its end points; without spans, the
        // whole-motion bound (no direction known).
        if (const JointSpeedSpan* s = jointSpeedSpanAt(robot, mid)) {
          v = s->speed;
          along = s->velocity;
        } else if (robot.empty()) {
          v = in.motion.joint_speed_max;
          straight = false;
        }
      }
      span.joint_speed_max.push_back(v);
      if (straight) span.joint_velocity.push_back(along);
    }
    // Rope states: linear between consecutive times, held outside (CheckRopes::at).
    const auto it = std::upper_bound(rope_t.begin(), rope_t.end(), mid);
    for (const CheckRope& rope : in.ropes.ropes) {
      double v = 0.0;
      if (it != rope_t.begin() && it != rope_t.end()) {
        const std::size_t i = std::size_t(it - rope_t.begin());
        const double dt = rope_t[i] - rope_t[i - 1];
        for (std::size_t n = 0; n < rope.positions[i].size(); ++n) {
          v = std::max(v, (rope.positions[i][n] - rope.positions[i - 1][n]).norm() / dt);
        }
      }
      span.rope_node_speed_max.push_back(v * (1.0 + 1e-9));
    }
    if (span.joint_velocity.size() != span.joint_speed_max.size()) span.joint_velocity.clear();
    out.push_back(std::move(span));
  }
  return out;
}

}  // namespace twin::app
