#include "sim/rope_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sim/internal/rope_scene.h"
#include "twin/core/error.h"
#include "twin/core/parallel_each.h"

namespace twin::sim {
namespace {

internal::RopeSceneSettings sceneSettings(const RopeCalibrationParams& p) {
  internal::RopeSceneSettings s;
  s.world.time_step_s = p.time_step_s;
  s.world.solver_iterations = p.solver_iterations;
  s.max_segment_length_m = p.max_segment_length_m;
  s.segment_over_radius = p.segment_over_radius;
  s.contact_free_end_m = p.contact_free_end_m;
  return s;
}

// Golden-section minimisation on [lo, hi] with exactly `evaluations` evaluations (>= 2); f takes
// a batch of arguments and returns their values (the first two probes are one batch: they are
// independent). Returns the best argument seen and its value.
template <class F>
std::pair<double, double> goldenSection(double lo, double hi, int evaluations, F&& f) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  const std::vector<double> first = f(std::vector<double>{x1, x2});
  double f1 = first[0], f2 = first[1];
  double best_x = f1 <= f2 ? x1 : x2, best_f = std::min(f1, f2);
  for (int k = 2; k < evaluations; ++k) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(std::vector<double>{x1})[0];
      if (f1 < best_f) best_f = f1, best_x = x1;
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(std::vector<double>{x2})[0];
      if (f2 < best_f) best_f = f2, best_x = x2;
    }
  }
  return {best_x, best_f};
}

}  // namespace

double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& poly, std::size_t* segment) {
  if (segment) *segment = 0;
  if (poly.size() == 1) return (p - poly[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    const Eigen::Vector3d d = poly[i + 1] - poly[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - poly[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (p - (poly[i] + t * d)).norm();
    if (dist < best) {
      best = dist;
      if (segment) *segment = i;
    }
  }
  return best;
}

namespace {

double guessedLength(const RopeSpec& spec) {
  double length = 0.0;
  if (spec.interpolated.size() != spec.centerline.size()) return 0.0;
  for (std::size_t i = 0; i + 1 < spec.centerline.size(); ++i) {
    if (spec.interpolated[i] && spec.interpolated[i + 1]) length += (spec.centerline[i + 1] - spec.centerline[i]).norm();
  }
  return length;
}

}  // namespace

SimToScan compareWithScan(const RobotModel& robot, const RobotColliders& colliders,
                          const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q_scan,
                          const RopeSpec& spec, const std::vector<EnvironmentBox>& environment,
                          const RopeCalibrationParams& params, const std::vector<Mesh>& resting_on) {
  internal::RopeScene scene = internal::buildRopeScene(robot, colliders, T_world_base, q_scan, {spec}, environment,
                                                       sceneSettings(params), resting_on);
  const SettleResult settle = scene.world.settle(params.settle);
  SimToScan out;
  out.converged = settle.converged;
  out.settled = scene.world.ropeNodes(scene.ropes[0]);
  const std::vector<double>& radius = scene.node_radius[0];
  const bool flagged = spec.interpolated.size() == spec.centerline.size() && spec.centerline.size() > 1;
  std::vector<double> d(out.settled.size());
  std::vector<char> guessed(out.settled.size(), 0);
  for (std::size_t i = 0; i < out.settled.size(); ++i) {
    if (!out.settled[i].allFinite()) {
      out.mean_over_radius = out.max_over_radius = std::numeric_limits<double>::infinity();
      out.max_node = static_cast<int>(i);
      return out;
    }
    std::size_t segment = 0;
    d[i] = distanceToPolyline(out.settled[i], spec.centerline, &segment) / radius[i];
    // A node nearest to a bridged span is not compared: where the scan saw no harness the
    // centerline is a straight guess, and a rope sagging below it is not wrong.
    guessed[i] = flagged && spec.interpolated[segment] && spec.interpolated[segment + 1];
  }
  const bool any_seen = std::find(guessed.begin(), guessed.end(), 0) != guessed.end();  // else all count
  double sum = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (any_seen && guessed[i]) continue;
    sum += d[i];
    ++out.compared_nodes;
    if (d[i] > out.max_over_radius || out.max_node < 0) {
      out.max_over_radius = d[i];
      out.max_node = static_cast<int>(i);
    }
  }
  out.mean_over_radius = sum / static_cast<double>(out.compared_nodes);
  return out;
}

RopeCalibrationResult calibrateRope(const RobotModel& robot, const RobotColliders& colliders,
                                    const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q_scan,
                                    const RopeSpec& spec, const std::vector<EnvironmentBox>& environment,
                                    const RopeCalibrationParams& params, const std::vector<Mesh>& resting_on) {
  if (!(params.min_stiffness_Nm2 > 0.0 && params.max_stiffness_Nm2 > params.min_stiffness_Nm2) ||
      params.stiffness_evaluations < 2 || params.length_evaluations < 0 || !(params.length_uncertainty >= 0.0)) {
    throw InputError("", "rope calibration parameters", "stiffness range / evaluations / length_uncertainty",
                     "0 < min < max, >= 2 evaluations, uncertainty >= 0", "a value out of range");
  }
  RopeCalibrationResult out;
  out.harness_id = spec.harness_id;
  // The rest length the scene would use for length_m = 0 (the polyline through the clamps).
  RopeSpec base = spec;
  {
    internal::RopeScene probe = internal::buildRopeScene(robot, colliders, T_world_base, q_scan, {spec}, {},
                                                         sceneSettings(params));
    base.length_m = probe.prepared[0].params.length_m;
  }
  // Settles are independent (each builds its own world) and run in parallel, a batch at a time;
  // the results are taken in the batch's order, so the search is the sequential one whatever the
  // thread count.
  struct Probe {
    double ei = 0.0, len = 0.0;
    std::optional<SimToScan> result;  // empty: the settle refused the spec (e.g. too short to leave the clamps)
  };
  auto settleOne = [&](Probe& probe) {
    RopeSpec s = base;
    s.material.bending_stiffness_Nm2 = probe.ei;
    s.length_m = probe.len;
    probe.result = compareWithScan(robot, colliders, T_world_base, q_scan, s, environment, params, resting_on);
  };
  // A probe the settle refuses has no result; only the spec's own material (first_is_callers) is
  // the caller's error.
  auto settleAll = [&](std::vector<Probe>& probes, bool first_is_callers) {
    parallelEach(probes.size(), [&](std::size_t i) {
      try {
        settleOne(probes[i]);
      } catch (const InputError&) {
        if (first_is_callers && i == 0) throw;
      }
    });
  };
  const double l0 = base.length_m;
  const double x_lo = std::log10(params.min_stiffness_Nm2), x_hi = std::log10(params.max_stiffness_Nm2);
  const int n = params.stiffness_evaluations;
  const double step = (x_hi - x_lo) / (n - 1);
  // The spec's own material and log10(EI) on an even grid, in one batch.
  std::vector<Probe> grid(std::size_t(n) + 1);
  grid[0] = {base.material.bending_stiffness_Nm2, l0, std::nullopt};
  for (int i = 0; i < n; ++i) grid[std::size_t(i) + 1] = {std::pow(10.0, x_lo + step * i), l0, std::nullopt};
  settleAll(grid, true);
  out.initial = *grid[0].result;
  out.evaluations = 1;
  SimToScan best = out.initial;
  double best_ei = base.material.bending_stiffness_Nm2, best_len = base.length_m;
  auto consider = [&](const Probe& probe) {
    ++out.evaluations;
    if (!probe.result) return std::numeric_limits<double>::infinity();
    if (probe.result->mean_over_radius < best.mean_over_radius) {
      best = *probe.result;
      best_ei = probe.ei;
      best_len = probe.len;
    }
    return probe.result->mean_over_radius;
  };
  auto evaluate = [&](std::vector<Probe> probes) {
    settleAll(probes, false);
    std::vector<double> f;
    for (const Probe& probe : probes) f.push_back(consider(probe));
    return f;
  };
  // log10(EI) on an even grid first, then golden section within a grid step of the best: the
  // objective has several minima where a rope resting on another harness or a link can settle
  // on either side of it, and a golden section over the whole range follows whichever side its
  // first two probes fall on.
  {
    double best_x = std::log10(best_ei), best_f = best.mean_over_radius;
    for (int i = 0; i < n; ++i) {
      const double f = consider(grid[std::size_t(i) + 1]);
      if (f < best_f) best_f = f, best_x = x_lo + step * i;
    }
    if (params.stiffness_refinements >= 2) {
      goldenSection(std::max(x_lo, best_x - step), std::min(x_hi, best_x + step), params.stiffness_refinements,
                    [&](const std::vector<double>& xs) {
                      std::vector<Probe> probes;
                      for (double x : xs) probes.push_back({std::pow(10.0, x), l0, std::nullopt});
                      return evaluate(std::move(probes));
                    });
    }
  }
  if (params.length_evaluations >= 2 && params.length_uncertainty > 0.0) {
    const double ei = best_ei;
    // A bridged span is the chord of what hangs there unseen: the rope may be longer by up to
    // hidden_length_factor times it. The wider interval gets the golden steps that keep the
    // final bracket as narrow as without the span (each step narrows it by 0.618).
    const double lo = l0 * (1.0 - params.length_uncertainty);
    const double hi_seen = l0 * (1.0 + params.length_uncertainty);
    const double hi = hi_seen + params.hidden_length_factor * guessedLength(base);
    const int extra = hi > hi_seen ? static_cast<int>(std::ceil(std::log((hi - lo) / (hi_seen - lo)) / std::log(1.618034))) : 0;
    goldenSection(lo, hi, params.length_evaluations + extra, [&](const std::vector<double>& lens) {
      std::vector<Probe> probes;
      for (double len : lens) probes.push_back({ei, len, std::nullopt});
      return evaluate(std::move(probes));
    });
  }
  out.calibrated = best;
  out.bending_stiffness_Nm2 = best_ei;
  out.rest_length_m = best_len;
  return out;
}

}  // namespace twin::sim
