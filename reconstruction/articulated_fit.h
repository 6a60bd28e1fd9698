// The articulated fit of a URDF robot to a scan (harness-reconstruction-from-tls, Sec. 3, after
// Kawasaki et al. [17]): where the robot stands (base pose) and how it stands (joint angles).
//
//  1. crop: the scan points within reach of the rough base pose;
//  2. coarse search (chain_coarse_search.h): base pose in a box around the rough pose, then each
//     joint over its whole range, in the paper's order, with a beam of partial chains;
//  3. sequential refinement, as in the paper: the base (6 DoF) on the base link, then each joint
//     (1 DoF about its axis) on the links hanging on it, the links above held;
//  4. joint refinement of base and all joints together (chain_refinement.h), point-to-plane both
//     ways, Geman-McClure kernel, trimmed correspondences;
//  5. observability: a joint whose links look the same at every angle is reported, not guessed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "reconstruction/chain_coarse_search.h"
#include "reconstruction/chain_refinement.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin {

struct ArticulatedFitParams {
  CoarseSearchParams coarse;
  StationOcclusionParams occlusion;  // the coarse score's occlusion test (station_occlusion.h)
  RefinementParams refinement;  // the final joint refinement
  // Sequential stages (base, then one joint at a time) use this shorter trim schedule.
  std::vector<double> sequential_schedule_m = {0.04, 0.02, 0.01};
  double coarse_voxel_m = 0.01;          // scan thinning for the distance field
  double distance_field_voxel_m = 0.02;
  double coarse_sample_spacing_m = 0.02;  // link samples for the coarse score
  std::size_t coarse_samples_per_link = 250;
  double fine_voxel_m = 0.01;             // scan thinning for the refinement
  // The last trim once more on the scan thinned to this, near the fitted links (0: no polish).
  double polish_voxel_m = 0.005;
  double fine_sample_spacing_m = 0.01;    // link samples for the model-to-scan term
  std::size_t fine_samples_per_link = 4000;
  double crop_margin_m = 0.15;            // beyond the robot's reach and the base search box
  // Joint re-sweeps at the refined state (articulated_fit.cpp): passes of "sweep every joint again,
  // refine again when one moved to another basin". 0: the coarse choice stands.
  int resweep_passes = 2;
  int refined_candidates = 2;             // coarse candidates carried through refinement ...
  double runner_up_score_ratio = 0.15;    // ... when within this fraction of the best coarse score
  // A joint with observability below this is reported unobservable (its angle not measured).
  double min_joint_observability = 0.002;
  // ... and so is a joint whose coarse score margin (chain_coarse_search.h) is below this: two
  // angles fit the scan alike, so the one reported would be a guess.
  double min_joint_margin = 0.004;
  // ... and so is a joint whose standard deviation from the final normal equations exceeds this
  // (deg): the scan holds it too loosely for the angle to mean anything.
  double max_joint_std_deg = 0.25;
  // Converged also needs this many scan points matched to the robot at the end.
  std::size_t min_inliers = 200;
  std::uint64_t seed = 1;
};

struct FittedLink {
  std::string name;
  double residual_rms_m = 0.0;
  std::size_t inliers = 0;
};

struct ArticulatedFitResult {
  enum class Status { kConverged, kNotConverged, kNoScanNearRobot };
  Status status = Status::kNotConverged;
  std::string message;  // why, when not converged
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
  std::vector<FittedLink> links;           // every link of the model, model order
  std::vector<int> unobservable_joints;    // q indices
  // False when the base links show the scan nothing that fixes their turn about the first joint's
  // axis (a round base, or one the scan hardly sees): base yaw and the first joint are then only
  // known together, and the first joint is listed unobservable.
  bool base_yaw_observable = true;
  Eigen::VectorXd joint_observability;     // q order (chain_refinement.h)
  Eigen::VectorXd joint_std_rad;
  std::vector<int> flat_joints;            // q indices whose coarse score curve was flat
  std::vector<double> joint_margins;       // q order: the last joint re-sweep of the winner (coarse for joints not re-swept)
  int iterations = 0;                      // refinement iterations, all stages
  std::size_t scan_points_near = 0;        // scan points within reach of the rough pose
  std::size_t scan_points_used = 0;        // after thinning
  std::size_t scan_points_polished = 0;    // near the fitted links at the polish's density (0: no polish)
  std::size_t coarse_evaluations = 0;
  double cost = 0.0;
  double seconds = 0.0;
  double coarse_seconds = 0.0;
  bool converged() const { return status == Status::kConverged; }
};

// An upper bound of the distance from the base origin of any point of the robot, over all joint
// values (link origins along the chain plus each link's mesh radius).
double robotReachBound(const RobotModel& robot);

// Fits one robot. `scan` in the world frame; its scans' T_world_scanner give the stations (for the
// visibility terms; a cloud without scan grids is treated as seen from everywhere). `q_guess`:
// within the limits, or nullopt to search whole ranges. Never throws for a bad fit: the status says.
ArticulatedFitResult fitArticulatedRobot(const PointCloud& scan, const RobotModel& robot,
                                         const Eigen::Isometry3d& T_world_base_rough,
                                         const std::optional<Eigen::VectorXd>& q_guess,
                                         const ArticulatedFitParams& params = {});

}  // namespace twin
