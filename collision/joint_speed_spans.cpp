#include "collision/joint_speed_spans.h"

#include <algorithm>
#include <cmath>

namespace twin {
namespace {

constexpr double kSlack = 1.0 + 1e-9;  // rounding of the bounds

// The progress rate of time_parameterization.cpp without its clamping at the ends, continuous:
// min(1/c, t/(c t_a), (T - t)/(c t_a)), concave and piecewise linear with kinks at t_a and c.
double progressRate(const PtpProfile& p, double t) {
  const double c = p.cruise_end_s, ta = p.accel_time_s, T = p.duration_s;
  if (!(c > 0.0 && ta > 0.0)) return 0.0;
  return std::max(0.0, std::min({1.0 / c, t / (c * ta), (T - t) / (c * ta)}));
}

}  // namespace

std::vector<JointSpeedSpan> programJointSpeedSpans(const TimedProgram& timed, double max_piece_s) {
  std::vector<JointSpeedSpan> out;
  const Eigen::Index dof = timed.start.size();
  for (const TimedStep& s : timed.steps) {
    const PtpProfile& p = s.profile;
    const double T = s.end_s - s.begin_s;
    if (!(T > 0.0)) continue;
    if (p.delta.size() != dof || !(p.duration_s > 0.0) || dof == 0 || p.delta.cwiseAbs().maxCoeff() == 0.0) {
      out.push_back({s.begin_s, s.end_s, Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof)});
      continue;
    }
    std::vector<double> cuts = {0.0};
    for (double e : {p.accel_time_s, p.cruise_end_s, p.duration_s}) {
      const double from = cuts.back();
      if (!(e > from)) continue;
      const int pieces = std::max(1, int(std::ceil((e - from) / max_piece_s)));
      for (int i = 1; i <= pieces; ++i) cuts.push_back(i == pieces ? e : from + (e - from) * double(i) / pieces);
    }
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double rate = std::max(progressRate(p, cuts[k]), progressRate(p, cuts[k + 1]));
      const Eigen::VectorXd velocity = p.delta * (rate * kSlack);
      out.push_back({s.begin_s + cuts[k], s.begin_s + cuts[k + 1], velocity.cwiseAbs(), velocity});
    }
    if (T > cuts.back()) out.push_back({s.begin_s + cuts.back(), s.end_s, Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof)});  // at rest
  }
  return out;
}

std::vector<JointSpeedSpan> trajectoryJointSpeedSpans(const Trajectory& tr) {
  std::vector<JointSpeedSpan> out;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    const double dt = tr.times[k] - tr.times[k - 1];
    if (!(dt > 0.0)) continue;
    const Eigen::VectorXd velocity = (tr.positions[k] - tr.positions[k - 1]) / dt * kSlack;
    out.push_back({tr.times[k - 1], tr.times[k], velocity.cwiseAbs(), velocity});
  }
  return out;
}

const JointSpeedSpan* jointSpeedSpanAt(const std::vector<JointSpeedSpan>& spans, double t) {
  const auto it = std::upper_bound(spans.begin(), spans.end(), t, [](double x, const JointSpeedSpan& s) { return x < s.t0_s; });
  if (it == spans.begin()) return nullptr;
  const JointSpeedSpan& s = *std::prev(it);
  return t <= s.t1_s ? &s : nullptr;
}

}  // namespace twin
