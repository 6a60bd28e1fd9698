// The fine stage of the articulated fit: Gauss-Newton (Levenberg-damped) over the base twist and
// the joint angles together, with analytic Jacobians of the posed chain (internal/chain_model.h),
// re-associating correspondences every iteration (ICP) under a shrinking distance trim.
//
// Two point-to-plane terms, both with the model's surface normal n:
//  - scan-to-model: each scan point p and its closest point c on the posed link triangles,
//    r = n . (p - c). Kept only when the triangle faces the station that measured p (a scanner sees
//    only the front of a link, so a match on a back face is a wrong match), and, with
//    FitScan::estimate_normals, only when the point's normal agrees with the face's (|n_p . n| >=
//    min_normal_agreement): the floor or table around a link's foot lies within the trim of its
//    side faces, and on the Panda's those points turned the base 0.03 deg;
//  - model-to-scan: each link sample x that faces some station and its nearest scan point p,
//    r = n . (x - p), weighted lower: it keeps a link from sliding off its data where few scan points
//    choose it, while the unseen back never enters.
// Both under a Geman-McClure kernel, w = (k^2 / (k^2 + r^2))^2 (iteratively reweighted), so harness,
// clamp and environment points lying near a link have almost no pull. The same routine runs the
// sequential stages of Kawasaki's method (only the base, or only one joint free, only its links
// active) and the final joint refinement (all free, all links).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "reconstruction/link_surface_samples.h"
#include "reconstruction/point_kd_tree.h"
#include "twin/core/robot_model.h"

namespace twin {

struct RefinementParams {
  // Correspondence trim per level (m): coarse to fine. Every level ends at a stationary point of
  // its robust cost (below) or after its iteration cap; only the last level's end decides
  // "converged", so the caps of the wide levels are a time budget, not a criterion.
  std::vector<double> max_distance_schedule_m = {0.05, 0.025, 0.012, 0.008};
  double kernel_scale_min_m = 0.002;  // Geman-McClure scale floor (about the range noise)
  double kernel_scale_fraction = 0.33;  // scale = max(floor, fraction * trim)
  int max_iterations_per_level = 10;  // the wide levels
  int max_iterations_final = 60;      // the last level (a non-stationary end there = not converged)
  // Stationary point: the mean robust cost per correspondence fell by less than this fraction
  // since the previous iteration AND the step moves the matched surfaces by less than
  // surface_motion_tolerance_m (RMS along their normals, for the parameter that moves them most).
  // Re-association keeps steps of 3-7 um going at the last trim (correspondences switching
  // between neighbours) and the cost flickering by ~1e-4, so both sit above those floors and far
  // below scan noise (30 um of surface motion is 0.02 deg on a 0.1 m lever).
  double relative_cost_tolerance = 2e-4;
  double surface_motion_tolerance_m = 3e-5;
  double model_to_scan_weight = 0.5;
  double damping = 1e-4;  // Marquardt: H + damping * diag(H)
  // Diagonal floors (added to H), so that an unobservable direction stays put instead of wandering
  // on noise: a joint's H_jj is raised to observability_floor times the motion it gives its
  // matched points (sum w |dx/dq_j|^2; the ratio is the reported observability), the base's six to
  // damping_floor times their mean.
  double damping_floor = 1e-3;
  double observability_floor = 0.01;
  double sparse_above_m = 0.015;  // trims wider than this use only FitScan::sparse points
  // |n_scan . n_model| below this: not a match (0: off). 0.5 (60 deg) keeps a point on an edge,
  // whose normal mixes two faces (45 deg to each), and on a surface at 2 mm noise (a few deg).
  double min_normal_agreement = 0.5;
  // Each iteration reads only the scan points within 2 x trim + this of an active link's box
  // (chain_refinement.cpp, ScanCull: room to move before a rebuild; the others cannot fall within
  // the trim). Infinity: every point, every iteration.
  double scan_cull_slack_m = 0.01;
  // Testing aid: after every cull, each point left out is searched too, and one within the trim
  // throws InternalError.
  bool verify_scan_cull = false;
};

// The scan as the refinement sees it: thinned points near the robot, which station measured each.
struct FitScan {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::int32_t> station;     // index into stations, -1 when unknown
  std::vector<Eigen::Vector3d> stations;  // scanner positions (world)
  // Points of a coarser thinning (1 = kept), used while the trim is wide: early iterations only
  // need the shape, and they are most of the iterations. Empty: every point at every level.
  std::vector<std::uint8_t> sparse;
  // The normal-agreement test (min_normal_agreement) on: each point's surface normal (PCA of its
  // neighbours, internal/scan_normals.h; zero where none, which passes) is estimated the first time
  // the point is matched, and only then. Most points of a cell (floor, fences, harnesses) never are.
  bool estimate_normals = false;
};

struct LinkResidual {
  double rms_m = 0.0;       // scan-to-model residual RMS of the link's inliers at the last level
  std::size_t inliers = 0;  // scan points matched to the link at the last level
};

struct RefinementResult {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
  int iterations = 0;
  bool converged = false;  // the last level ended at a stationary point (RefinementParams)
  double cost = 0.0;       // robust cost at the last iteration, per weighted correspondence
  // The scan-to-model robust cost per scan point at the last iteration, a point that no link
  // explains (no surface within the trim, or only a back face) at the kernel's limit k^2. Unlike
  // `cost`, a mean over the correspondences found, it compares poses of one scan: a pose that
  // leaves a link's points unexplained does not drop them from the mean, it pays for them.
  double scan_cost = 0.0;
  std::vector<LinkResidual> links;  // per robot link
  // Observability of each joint (q order): the part of the points' motion that the point-to-plane
  // residuals see, sum w (n . dx/dq)^2 / sum w |dx/dq|^2. Near zero: the links it moves look the same
  // at every angle (a round flange on the last joint), so its angle is not measured.
  Eigen::VectorXd joint_observability;
  Eigen::VectorXd joint_std_rad;  // sqrt(sigma^2 (H^-1)_jj), the free-parameter covariance
  int scan_cull_builds = 0;       // times the scan cull was built (RefinementParams::scan_cull_slack_m)
};

class ChainRefinement {
 public:
  // Link surfaces (visual mesh, else collision) are indexed once, in the link frames.
  ChainRefinement(const RobotModel& robot, const LinkSurfaceSamples& samples, const FitScan& scan);
  ~ChainRefinement();

  // basis: (6 + dof) x m, the directions the step may take in [base twist, q] (a column per free
  // coordinate: freeBasis for plain flags, or e.g. a yaw about the base's own axis); active: one
  // flag per link (links whose terms count).
  RefinementResult refine(const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q,
                          const Eigen::MatrixXd& basis, const std::vector<std::uint8_t>& active,
                          const RefinementParams& params) const;
  // Unit columns of the flagged coordinates.
  static Eigen::MatrixXd freeBasis(const std::vector<std::uint8_t>& free);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twin
