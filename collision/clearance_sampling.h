// Clearance of every checked pair of a CollisionScene along a motion, at a step chosen so that no
// contact is missed: with v_o the largest speed of any point of object o (links: joint speed bounds
// times the reach from each joint, CollisionScene::pointSpeedBound; ropes: the fastest node), the
// step is h = tolerance / max over pairs (v_a + v_b), so between two samples no pair moves closer by
// more than `tolerance`. A contact deeper than the tolerance, or a dip below the margin by more than
// it, therefore shows at a sample.
//
// Far pairs are not measured at every sample: after a measurement with lower bound L at time t0 the
// pair cannot be closer than L - (v_a + v_b)(t - t0), and it is measured again only when that bound
// drops below margin + exact_band, or every refresh_s for the timeline. Skipped samples hold the
// lower bound (exact flag 0). The exhaustive reference measures every pair at every sample of a
// step `exhaustive_step_fraction` times smaller, with DistanceMethod::kExact (no distance field).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "collision/collision_scene.h"

namespace twin {

// Bounds on how fast things move over the checked span.
struct SceneMotion {
  std::vector<Eigen::VectorXd> joint_speed_max;  // per robot, per actuated joint (rad/s, m/s)
  double rope_node_speed_max = 0.0;              // m/s
};

struct ClearanceSamplingParams {
  double tolerance_m = 0.005;
  double safety_margin_m = 0.05;
  double exact_band_m = 0.02;  // pairs below margin + band are measured exactly
  double refresh_s = 0.1;      // far pairs are re-measured at least this often
  double max_step_s = 0.05;
  std::size_t max_samples = 5'000'000;
  bool exhaustive = false;
  double exhaustive_step_fraction = 0.25;
};

using SceneStateAt = std::function<SceneState(double t)>;

struct ClearanceTimeline {
  double step_s = 0.0;
  double tolerance_m = 0.0;
  double max_relative_speed_mps = 0.0;  // max over pairs of v_a + v_b
  bool exhaustive = false;
  std::vector<double> times_s;
  std::vector<std::vector<double>> clearance;   // [pair][sample], m
  std::vector<std::vector<std::uint8_t>> exact;  // [pair][sample]: 1 measured, 0 lower bound
  std::vector<PairClearance> at_min;            // per pair: the measurement at its smallest sample
  std::vector<double> time_of_min_s;            // per pair
  std::size_t measurements = 0;                 // pair distance queries made
  std::size_t skipped = 0;                      // pair samples filled from the bound
};

// The step for `tolerance` (see above), at most max_step_s; t1 - t0 when nothing moves.
double clearanceSamplingStep(const CollisionScene& scene, const SceneMotion& motion, double tolerance,
                             double max_step_s, double* max_relative_speed = nullptr);

// Samples [t0, t1] at the step (the last sample exactly at t1). The scene is left posed at t1.
// Throws std::invalid_argument when more than max_samples samples would be needed.
ClearanceTimeline sampleClearance(CollisionScene& scene, const SceneStateAt& state_at, double t0, double t1,
                                  const SceneMotion& motion, const ClearanceSamplingParams& params);

}  // namespace twin
