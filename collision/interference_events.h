// Interference events from a clearance timeline: every maximal run of samples of one pair below its
// margin (the safety margin, or the pair's own) is an event; it is a collision when its minimum is <= 0, else a near miss. Start and
// end are where the clearance crosses the margin, linearly interpolated between the samples around
// the crossing. The time of the minimum is refined between the neighbouring samples by golden-
// section search on the exact clearance (the sampled minimum is at most a tolerance too high).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "collision/clearance_sampling.h"
#include "collision/collision_scene.h"

namespace twin {

enum class InterferenceKind { kCollision, kNearMiss };
const char* toString(InterferenceKind kind);  // "collision", "near_miss"

struct InterferenceEvent {
  InterferenceKind kind = InterferenceKind::kNearMiss;
  int pair = -1;  // index into CollisionScene::pairs()
  ObjectRef a, b;
  double start_s = 0.0;
  double end_s = 0.0;
  double min_clearance_m = 0.0;
  double time_of_min_s = 0.0;
  Eigen::Vector3d witness_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d witness_b = Eigen::Vector3d::Zero();
};

struct InterferenceParams {
  double safety_margin_m = 0.05;
  // Per pair of the scene (CollisionScene::pairs order), the margin that pair is held to; empty:
  // safety_margin_m for every pair.
  std::vector<double> pair_margin_m;
  // Golden-section steps (each one exact measurement). The bracket spans two sample gaps, over
  // which the pair closes at most twice the tolerance; each step keeps 0.618 of it, so after 12
  // the minimum's time is within 0.3 % of the bracket and its clearance within ~0.03 mm (5 mm
  // tolerance) of the true minimum of a smooth dip.
  int refine_iterations = 12;
};

// Exact clearance of pair `pair` at time t (poses the scene).
using ExactClearanceAt = std::function<PairClearance(int pair, double t)>;

// Events in order of start time, then pair.
std::vector<InterferenceEvent> findInterferenceEvents(const ClearanceTimeline& timeline, const CollisionScene& scene,
                                                      const ExactClearanceAt& exact_at,
                                                      const InterferenceParams& params);

}  // namespace twin
