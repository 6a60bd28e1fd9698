// Segmentation of the scan into static and dynamic wire harnesses (harness-reconstruction-from-tls,
// Sec. 4, Figs. 5-7), given where the robots stand (the articulated fit's states).
//
//  1. Sec. 4.1: the nearest posed link surface of every point (exact within a few cm, from a
//     coarse distance field beyond) and its signed distance. Points on a link surface are link
//     points (the test looks at the neighbourhood's median height so that a harness lying on its
//     link keeps its lower part; segmentation_params.h). Points on a clamp body are clamp points.
//  2. Connected components of the remaining points near the robot on a neighbour graph: the scan
//     grid where the cloud has one (8-neighbours and the next-but-one cell, joined when closer than
//     a few point spacings), a radius graph otherwise; edges never cross a clamp's mounting
//     surfaces (Sec. 4.3, Fig. 7b). Pieces that touch no link are joined to pieces within the
//     bridge radius (one harness seen by several stations, or cut by an occluder).
//  3. A component that reaches farther than max_link_distance from every link is environment
//     (the floor, a fence, a table the robot stands on), as is one that touches no link and no
//     clamp or is flat (a floor patch beside the base); one smaller than the noise size is noise,
//     and points that lie on no surface with their grid neighbours (mixed pixels) are noise,
//     near the robot and, last, everywhere in the environment.
//  4. Sec. 4.3: harnesses that reach a clamp are tracked out of the clamps (clamp_rope_tracking.h),
//     which also tells touching or crossing harnesses apart; one held by clamps on two links, or
//     deflected from its link by more than its own diameter, is dynamic and bounded by the clamps
//     it reaches. Elsewhere a segment deflected by more than the threshold is dynamic with unknown
//     ends.
//  5. Sec. 4.2: a segment that lies along its links is static; its points take their nearest link,
//     sliced by the joint cutting planes placed where each joint axis meets the harness, and the
//     segment splits into one static segment per link (pieces of one link within the bridge radius
//     of each other, or facing each other across an occlusion gap, are one segment).
//
// Labels are PointLabel values; instance is robot_index * kSegmentationLinkStride + link index for
// link points, the segment id for harness points, the clamp index for clamp points, -1 otherwise.
// Deterministic: the same result with any thread count.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "reconstruction/clamp_cutting_planes.h"
#include "reconstruction/harness_clamps.h"
#include "reconstruction/joint_cutting_planes.h"
#include "reconstruction/segmentation_params.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin {

// Link instances of several robots, as in the virtual scanner's truth (docs/files.md).
constexpr std::int32_t kSegmentationLinkStride = 1000;

// A robot where the fit found it. The model is not owned and must outlive the call.
struct PosedRobot {
  std::string name;
  const RobotModel* model = nullptr;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;  // actuated joints, RobotModel::jointNames order
};

struct HarnessSegment {
  enum class Kind { kStatic, kDynamic };
  std::int32_t id = 0;  // the points' instance
  Kind kind = Kind::kStatic;
  int robot = -1;       // static: the robot and link it is fixed to
  int link = -1;
  // dynamic: the clamps (indices into the clamp list) at whose mounting surfaces it ends, in
  // clamp order; more than two for a branched harness.
  std::vector<int> clamps;
  bool unknown_ends = false;  // dynamic with fewer than two clamps found
  // Of `clamps`, those the scan did not show holding it: a dynamic segment seen out of one clamp
  // whose other end is hidden, taken to run to the free clamp its open end points to
  // (SegmentationParams::infer_hidden_ends). Empty when every clamp was seen.
  std::vector<int> inferred_clamps;
  std::int32_t component = -1;  // static pieces of one harness on several links share it
  std::size_t points = 0;
  double deflection_m = 0.0;  // the deflection quantile of its component (m)
  Eigen::AlignedBox3d bounds;
};

struct SegmentationDiagnostics {
  // Derived thresholds actually used (m, points).
  std::vector<double> noise_sigma_m;    // per scan (one entry for a cloud without grids)
  std::vector<double> point_spacing_rad;  // per scan: angular step (grid) ...
  double point_spacing_m = 0.0;           // typical spacing on the robot (m)
  double link_distance_m = 0.0;           // largest link point distance used
  double bridge_radius_m = 0.0;
  double static_gap_max_m = 0.0;
  std::int64_t noise_min_points = 0;
  double touch_distance_m = 0.0;
  double deflection_threshold_m = 0.0;
  double clamp_tolerance_m = 0.0;
  double clamp_reach_m = 0.0;
  // Counts.
  std::size_t points = 0;
  std::size_t candidate_points = 0;  // not link points
  std::size_t near_points = 0;       // candidates within max_link_distance of a link
  std::size_t components = 0;
  std::size_t bridged_components = 0;
  std::size_t label_counts[6] = {0, 0, 0, 0, 0, 0};  // by PointLabel 0..5
  std::size_t joint_planes_placed = 0;
  std::size_t points_moved_by_joint_planes = 0;
  // Wall time of each step (s; diagnostics only, never part of a result file's bytes).
  double nearest_link_s = 0.0;
  double link_points_s = 0.0;
  double clamp_points_s = 0.0;
  double components_s = 0.0;
  double classification_s = 0.0;
  double environment_noise_s = 0.0;  // mixed pixels among the environment points
  double total_s = 0.0;
};

struct SegmentationResult {
  std::vector<std::int32_t> label;     // per input point, PointLabel
  std::vector<std::int32_t> instance;  // per input point
  std::vector<HarnessSegment> segments;  // ordered by id
  std::vector<JointCuttingPlane> joint_planes;  // every moving joint of every robot
  std::vector<ClampCuttingPlanes> clamp_planes;  // one per clamp, clamp order
  // Per point: distance to the nearest posed link surface (+inf beyond max_link_distance) and
  // that link (robot * kSegmentationLinkStride + link, -1 beyond).
  std::vector<float> link_distance_m;
  std::vector<std::int32_t> nearest_link;
  SegmentationDiagnostics diagnostics;
};

// Segments `cloud` (every point of the scans; grids used when present) for `robots` at their
// states, with `clamps` (HarnessClamp::robot indexes `robots`). The link surfaces are the visual
// meshes (a scanner sees those), or the collision meshes of a robot without any visual.
// Throws InternalError for a robot without model, q of the wrong size, or a clamp on an unknown
// robot or link.
SegmentationResult segmentHarnesses(const PointCloud& cloud, const std::vector<PosedRobot>& robots,
                                    const std::vector<HarnessClamp>& clamps,
                                    const SegmentationParams& params = {});

// `cloud` with label and instance set from `result` (colours, intensity, grids kept).
PointCloud labelledCloud(const PointCloud& cloud, const SegmentationResult& result);

const char* toString(HarnessSegment::Kind kind);  // "static", "dynamic"

}  // namespace twin
