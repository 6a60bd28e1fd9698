// Segmentation steps 3-5 (harness_segmentation.h): what each component is, static and dynamic
// segments, the joint-plane refinement of static ones. Internal to reconstruction/.
#pragma once

#include <cstdint>
#include <vector>

#include "reconstruction/harness_segmentation.h"
#include "reconstruction/internal/segmentation_steps.h"

namespace twin::segmentation {

// Thresholds after deriving the defaults (segmentation_params.h).
struct DerivedThresholds {
  double bridge_radius = 0.03;
  double static_gap_max = 0.30;  // static pieces facing each other across an occlusion gap
  std::int64_t noise_min_points = 5;
  double touch_distance = 0.02;
  double deflection_threshold = 0.15;
  double clamp_tolerance = 0.006;
  double clamp_reach = 0.05;
  double far_distance = 0.57;  // a point this far from every link belongs to the environment
  double sigma = 0.002;        // the largest per-station noise sigma
  double spacing = 0.005;      // point spacing near the robot
};

// Sec. 4.3 with clamp_rope_tracking.h: the harness points of components that reach a clamp, split
// into the harnesses tracked out of the clamps (with the clamps each one reaches) and the pieces
// left over (a static pack a rope crosses, or a harness no track reached). Indices into the cloud.
struct RopeSplit {
  std::vector<std::vector<std::size_t>> ropes;
  std::vector<std::vector<int>> rope_clamps;  // clamp indices, ascending
  std::vector<double> rope_radius;            // the bore radius it was tracked with (largest)
  std::vector<std::vector<std::size_t>> leftovers;
};
// `distance`: per cloud point, the distance to the nearest link (NearestLinks::distance).
RopeSplit splitByRopes(const PointCloud& cloud, const std::vector<std::size_t>& points,
                       const std::vector<float>& distance, const std::vector<ClampCuttingPlanes>& planes,
                       const std::vector<HarnessClamp>& clamps, const DerivedThresholds& th,
                       double diameter_min);
// A harness is a tube: the points within a ball of a few diameters spread along it, and across
// it they curve around its axis, so even a visible half has depth. A patch of floor or wall is flat:
// its least principal variance is the range noise alone. Median over up to 64 sample balls of radius
// `ball` of (least variance - sigma^2) / (middle variance), sigma the noise of the ball centre's
// station: about 0 on a flat patch whatever its size or the noise (a small patch's middle variance
// is small too, so the bare ratio of a 30-point patch of floor reads like a tube's), 0.06 and more
// on the tubes of the scenario cells, seen whole or in part (a 24-point piece of an occluded pack).
// Flat below kFlatRatio.
constexpr double kFlatRatio = 0.03;
double flatness(const PointCloud& cloud, const std::vector<std::size_t>& pts, double ball, const ScanGeometry& geometry);

// SegmentationParams::infer_hidden_ends on result.segments (labels, instances and clamp planes
// filled): each dynamic segment with one clamp gets the free clamp (held by no dynamic segment)
// nearest its open end (its point farthest from its clamp), when that end lies nearer the free
// clamp than its own clamp does; pairs are taken nearest first, each clamp once.
void inferHiddenEnds(const PointCloud& cloud, SegmentationResult& result);

// Sec. 4.3: a harness of radius r whose deflection stays within this lies along its link.
double alongLimit(double radius, const DerivedThresholds& th, double diameter_min);

struct ComponentFacts {
  std::size_t size = 0;
  bool far = false;            // a point beyond far_distance
  bool touches_link = false;   // a point within touch_distance of a link surface
  bool touches_clamp = false;  // a point at a clamp's mounting surface
  bool floating() const { return !far && !touches_link && !touches_clamp; }
};

std::vector<ComponentFacts> componentFacts(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                           std::size_t count, const NearestLinks& nearest,
                                           const std::vector<ClampCuttingPlanes>& clamps,
                                           const DerivedThresholds& th);

// Labels every component's points (environment, noise, static or dynamic harness), fills
// result.segments, places the joint planes and refines static links with them.
void classifySegments(const PointCloud& cloud, const std::vector<std::int32_t>& component, std::size_t count,
                      const NearestLinks& nearest, const ScanGeometry& geometry, const TriangleDistanceTree& tree,
                      const std::vector<HarnessClamp>& clamps, SegmentationResult& result,
                      const DerivedThresholds& th, const SegmentationParams& params);

}  // namespace twin::segmentation
