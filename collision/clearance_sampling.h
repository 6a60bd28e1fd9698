// Clearance of every checked pair of a CollisionScene along a motion, sampled so that no contact is
// missed. Speed bounds: v_o(t) bounds the speed of every point of object o (links: the joint speed
// bounds of the span holding t times the reach from each joint, CollisionScene::pointSpeedBound;
// ropes: the fastest node of that rope in the span), piecewise constant over the motion's spans
// (per program step, per rope state interval), so a pair (a, b) cannot close faster than
// v_a(t) + v_b(t) (for two parts of one robot, their speeds in the frame of the link both hang
// from: only the joints between them count) and its clearance at t >= t0 is at least L - integral_{t0}^{t} (v_a + v_b), with
// L a lower bound measured at t0.
//
// Conservative advancement (the fast path): after a measurement with lower bound L, a pair with
// L - margin >= tolerance is not measured again until that integral reaches L - margin (it cannot
// reach the margin before; skipped samples hold the bound, which stays >= margin) or refresh_s has
// passed (for the timeline). A pair closer than that is "active": it is measured at every sample,
// and samples are spaced so that no active pair moves closer by more than `tolerance` between two
// of them. So a dip below the margin is never missed, and inside one (an event) consecutive samples
// differ by at most the tolerance. Samples fall where some pair needs one (adaptive: large steps
// while everything is far, waits cost nothing); max_step_s caps the gap for the timeline.
//
// The exhaustive reference measures every pair at every sample of a step `exhaustive_step_fraction`
// times the tolerance step, with DistanceMethod::kExact (no distance field).
//
// Parallel: the motion is cut into blocks of block_s (at t0 + k block_s, whatever the thread
// count), each sampled on its own copy of the scene as if it were the whole motion (the adaptive
// path measures every pair at a block's start), and the blocks are joined in time order.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "collision/collision_scene.h"

namespace twin {

// Speed bounds over one span of time [t0_s, t1_s].
struct MotionSpan {
  double t0_s = 0.0, t1_s = 0.0;
  std::vector<Eigen::VectorXd> joint_speed_max;  // per robot, per actuated joint (rad/s, m/s)
  std::vector<double> rope_node_speed_max;       // per rope (m/s); empty: SceneMotion's bound
  // Optional, per robot: the signed velocity the joints move along within the span (qdot(t) =
  // lambda(t) joint_velocity, 0 <= lambda <= 1, |joint_velocity| <= joint_speed_max), for the
  // tighter bound of SpanStart::joint_velocity. Empty or of the wrong size: not used.
  std::vector<Eigen::VectorXd> joint_velocity;
};

// Bounds on how fast things move over the checked span.
struct SceneMotion {
  std::vector<Eigen::VectorXd> joint_speed_max;  // per robot: over the whole motion
  double rope_node_speed_max = 0.0;              // m/s, every rope, the whole motion
  // Optional tighter bounds per span: sorted, non-overlapping. Time not covered by a span uses the
  // whole-motion bounds above.
  std::vector<MotionSpan> spans;
};

struct ClearanceSamplingParams {
  double tolerance_m = 0.005;
  double safety_margin_m = 0.05;
  // Per pair of the scene (CollisionScene::pairs order), the margin that pair is held to (as
  // InterferenceParams::pair_margin_m); empty: safety_margin_m for every pair.
  std::vector<double> pair_margin_m;
  double exact_band_m = 0.02;  // pairs below their margin + band are measured exactly
  double refresh_s = 0.1;      // far pairs are re-measured at least this often
  double max_step_s = 0.05;
  std::size_t max_samples = 5'000'000;
  bool exhaustive = false;
  double exhaustive_step_fraction = 0.25;
  // The motion is sampled in blocks of this much time, in parallel, each from a measurement of
  // every pair at its start (adaptive) or on the fixed steps that fall in it (exhaustive). The cut
  // is fixed by the motion, so the samples are the same with any thread count. <= 0: one block.
  double block_s = 0.5;
};

using SceneStateAt = std::function<SceneState(double t)>;

struct ClearanceTimeline {
  double step_s = 0.0;  // the finest step: tolerance / max_relative_speed_mps (times the fraction)
  double tolerance_m = 0.0;
  double max_relative_speed_mps = 0.0;  // max over pairs and spans of v_a + v_b
  bool exhaustive = false;
  bool adaptive = false;  // fast path: samples spaced by conservative advancement
  std::vector<double> times_s;
  std::vector<std::vector<double>> clearance;   // [pair][sample], m
  std::vector<std::vector<std::uint8_t>> exact;  // [pair][sample]: 1 measured, 0 lower bound
  std::vector<PairClearance> at_min;            // per pair: the measurement at its smallest sample
  std::vector<double> time_of_min_s;            // per pair
  std::size_t measurements = 0;                 // pair distance queries made
  std::size_t skipped = 0;                      // pair samples filled from the bound
  double measure_seconds = 0.0;                 // time in the distance queries, summed over workers (diagnostic)
  double state_seconds = 0.0;                   // time in state_at + setState, summed over workers (diagnostic)
};

// The finest step for `tolerance` (see above), at most max_step_s; max_step_s when nothing moves.
double clearanceSamplingStep(const CollisionScene& scene, const SceneMotion& motion, double tolerance,
                             double max_step_s, double* max_relative_speed = nullptr);

// Samples [t0, t1] (the first sample at t0, the last exactly at t1). The scene is left posed at t1.
// Throws std::invalid_argument when more than max_samples samples would be needed. state_at is
// called from several threads at once.
ClearanceTimeline sampleClearance(CollisionScene& scene, const SceneStateAt& state_at, double t0, double t1,
                                  const SceneMotion& motion, const ClearanceSamplingParams& params);

}  // namespace twin
