// The coarse stage of the articulated fit: Kawasaki's sequential order (harness-reconstruction-
// from-tls, Sec. 3: the base link first, then link by link toward the flange, each turning about the
// axis of the joint it hangs on), made global. The base pose is searched over a box around the rough
// pose, each joint over its whole range (it is one dimension, so a 1.5 degree sweep is cheap), and a
// small beam of the best partial chains is kept so that a link that looks alike at two angles does
// not commit the rest of the chain to the wrong one.
//
// Score of a link group at a pose: mean over its samples that face some scanner station of
// rho(d) = min(d, tau)^2 / tau^2, d from the scan's distance field (truncated quadratic: a sample
// with no scan near it costs the same however far the scan is, so occluded surface cannot drag the
// search). Lower is better, 0 is a perfect match. With a StationOcclusion, a sample that the
// stations facing it saw past (another link, a harness in front) costs occluded_cost instead.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

#include "reconstruction/link_surface_samples.h"
#include "reconstruction/scan_distance_field.h"
#include "reconstruction/station_occlusion.h"
#include "twin/core/robot_model.h"

namespace twin {

struct CoarseSearchParams {
  // Base search box around the rough pose, in the rough base frame (xy plane, z, yaw about z).
  double base_xy_range_m = 0.35;
  double base_z_range_m = 0.30;
  double base_yaw_range_deg = 35.0;
  double base_xy_step_m = 0.04;  // first grid; refined by hill climbing down to a quarter of it
  double base_yaw_step_deg = 4.0;
  // Distinct base poses climbed and handed to the joint search. A base the scan hardly sees (behind
  // a fence, on a pedestal) scores poorly on its own and its true pose may rank only 7th; the
  // chain it carries then decides (demo_occluded: 3 put the fit 0.7 m off, 8 finds the truth).
  int base_candidates = 8;
  double joint_step_deg = 2.0;  // sweep step of every revolute joint (prismatic: joint_step_m)
  // 2 degrees move a point half a metre from the axis by 1.7 cm: a slide sweeps at the same spatial
  // step, well inside tau, so each basin still holds several samples. 5 mm made a 3.2 m track 70 %
  // of the fit's time (2.5 M link-group scores against 0.85 M) for the same carriage position.
  double joint_step_m = 0.02;
  // Each joint angle is ranked with the best placement of the next joint's links over a sweep at
  // this step (0: no lookahead, the paper's strictly sequential order).
  double lookahead_step_deg = 6.0;
  // ... with every this-many-th sample of those links (the lookahead is most of the search's
  // evaluations). 3 put the Panda's wrist in a wrong basin: keep 1 unless a cell is measured.
  int lookahead_sample_stride = 1;
  double guess_window_deg = 15.0;  // with a joint guess: search guess +- this only
  double guess_window_m = 0.05;
  int minima_per_joint = 3;          // local minima of a joint's score curve kept per beam state
  double minima_separation_deg = 8.0;
  int beam_width = 6;                // partial chains kept after each joint
  double truncation_m = 0.05;        // tau
  // A score curve whose range is below this is flat (a link symmetric about its axis): the beam
  // then keeps evenly spaced angles instead of noise minima, and the joint is reported ambiguous.
  double flat_score_range = 0.01;
  // A second minimum is another basin, and its score the joint's margin, only when the curve climbs
  // between the two by this fraction of the best minimum's depth below the curve's median (the
  // ripple on the floor of one broad basin is not an alternative answer).
  double basin_barrier_fraction = 0.1;
  // Cost of a station-facing sample that every station facing it saw past (station_occlusion.h):
  // less than a missing one (1), which would make a hidden link's true pose the worst, and more
  // than 0, which would make hiding a link behind scanned surface the best.
  double occluded_cost = 0.3;
};

struct CoarseCandidate {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
  double score = 0.0;               // sum of the group scores (base + every joint's group)
  std::vector<double> group_scores;  // [base, joint 0, joint 1, ...]
  // Per joint: how much worse the second-best distinct angle (at least minima_separation away)
  // scored than the chosen one. Near 0: the links look alike at two angles (a flange with a bolt
  // circle, a wrist flip), so the scan cannot tell which.
  std::vector<double> joint_margins;
};

struct CoarseSearchResult {
  std::vector<CoarseCandidate> candidates;  // best first
  std::vector<int> flat_joints;             // q indices whose score curve was flat
  std::size_t evaluations = 0;              // link-group poses scored
};

// `stations`: scanner positions (world); empty = every sample counts as visible. `q_guess`: a
// start within the limits (validated by the caller) or nullopt for a search over whole ranges.
// Throws InternalError on inconsistent sizes or non-positive steps.
CoarseSearchResult coarseChainSearch(const RobotModel& robot, const LinkSurfaceSamples& samples,
                                     const ScanDistanceField& field,
                                     const std::vector<Eigen::Vector3d>& stations,
                                     const Eigen::Isometry3d& T_world_base_rough,
                                     const std::optional<Eigen::VectorXd>& q_guess,
                                     const CoarseSearchParams& params = {},
                                     const StationOcclusion* occlusion = nullptr);

// Joint qi decided again at a given state, the joints above it already refined (the sequential
// refinement calls this before each joint's stage): the coarse search picked its angle with the
// parents at their coarse values, and a parent a few degrees off moves the link enough, on a
// small robot, for a wrong basin to score best. Sweeps the joint's range (or the guess window) at
// joint_step_deg, each angle ranked by its links plus the lookahead of the next joint, the current
// angle included; returns the best angle (the current one on ties). `margin` (optional) gets the
// CoarseCandidate::joint_margins figure of this sweep: 0 when the curve is flat.
double resweepJoint(const RobotModel& robot, const LinkSurfaceSamples& samples, const ScanDistanceField& field,
                    const std::vector<Eigen::Vector3d>& stations, const Eigen::Isometry3d& T_world_base,
                    const Eigen::VectorXd& q, int qi, const std::optional<Eigen::VectorXd>& q_guess,
                    const CoarseSearchParams& params = {}, const StationOcclusion* occlusion = nullptr,
                    double* margin = nullptr);

}  // namespace twin
