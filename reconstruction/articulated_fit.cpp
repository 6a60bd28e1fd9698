#include "reconstruction/articulated_fit.h"

#include <algorithm>
#include <chrono>
#include <Eigen/QR>
#include <cmath>
#include <utility>

#include "reconstruction/internal/chain_model.h"
#include "reconstruction/link_surface_samples.h"
#include "reconstruction/point_kd_tree.h"
#include "twin/core/kinematics.h"
#include "reconstruction/scan_distance_field.h"
#include "reconstruction/voxel_subsample.h"
#include "twin/core/error.h"

namespace twin {
namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double meshRadius(const Mesh& mesh) {
  double r = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices) r = std::max(r, v.norm());
  return r;
}

// Mean over the base samples that face a station of min(d, tau)^2, d to the nearest scan point.
double baseSurfaceScore(const LinkSurfaceSamples& samples, const std::vector<int>& base_links,
                        const std::vector<Eigen::Isometry3d>& T, const PointKdTree& scan,
                        const std::vector<Eigen::Vector3d>& stations, double tau) {
  double cost = 0.0;
  std::size_t n = 0;
  for (int l : base_links) {
    const LinkSamples& ls = samples.links[std::size_t(l)];
    for (std::size_t i = 0; i < ls.size(); ++i) {
      const Eigen::Vector3d x = T[std::size_t(l)] * ls.points[i];
      const Eigen::Vector3d nw = T[std::size_t(l)].linear() * ls.normals[i];
      bool faces = stations.empty();
      for (const Eigen::Vector3d& s : stations) faces = faces || nw.dot(s - x) > 0.0;
      if (!faces) continue;
      const double d = std::min(scan.nearest(x, tau).distance, tau);
      cost += d * d;
      ++n;
    }
  }
  return n ? cost / double(n) : 0.0;
}

// Turning the base by d about the first joint's axis (world, through its origin) and that joint
// back by d leaves the arm where it is. The yaw of the base from the rough pose, and its change per
// turn (the sign of the axis against the rough pose's up).
struct BaseTurn {
  Eigen::Vector3d axis, origin;
  double yaw_from_rough = 0.0, yaw_per_turn = 1.0;
  BaseTurn(const RobotModel& robot, const Eigen::Isometry3d& T, const Eigen::VectorXd& q, const Eigen::Isometry3d& T_rough) {
    const Joint& j1 = robot.joints[std::size_t(robot.actuated_joints[0])];
    const Eigen::Isometry3d T1 = forwardKinematics(robot, T, q)[std::size_t(j1.child_link)];
    axis = (T1.linear() * j1.axis).normalized();
    origin = T1.translation();
    const Eigen::Matrix3d R = T_rough.linear().transpose() * T.linear();
    yaw_from_rough = std::atan2(R(1, 0), R(0, 0));
    yaw_per_turn = axis.dot(T_rough.linear().col(2)) >= 0.0 ? 1.0 : -1.0;
  }
  Eigen::Isometry3d turned(const Eigen::Isometry3d& T, double d) const {
    Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
    R.linear() = Eigen::AngleAxisd(d, axis).toRotationMatrix();
    R.translation() = origin - R.linear() * origin;
    return R * T;
  }
};

// A base that is round about the first joint's axis leaves base yaw and the first joint angle
// traded against each other: every (yaw + d, q1 - d) poses the arm alike. The coarse field is too
// blunt for the small features that break the tie (a cable outlet, a foot), so sweep d on the fine
// scan, scoring the base links alone, and keep the best before the last refinement. Only turns
// that keep the base within range_deg of the rough yaw: a square foot looks alike a quarter turn
// away, and the rough pose is what tells those apart.
bool resolveBaseYaw(const RobotModel& robot, const LinkSurfaceSamples& samples, const fit::ChainGroups& groups,
                    const PointKdTree& scan, const std::vector<Eigen::Vector3d>& stations, Eigen::Isometry3d& T,
                    Eigen::VectorXd& q, const Eigen::Isometry3d& T_rough, double range_deg, bool& ambiguous) {
  ambiguous = false;
  if (robot.dof() == 0 || groups.groups[1].empty()) return false;
  const Joint& j1 = robot.joints[std::size_t(robot.actuated_joints[0])];
  if (j1.type == JointType::kPrismatic || groups.link_group[std::size_t(j1.parent_link)] != 0) return false;
  const BaseTurn turn(robot, T, q, T_rough);
  double best_d = 0.0, best = 1e300;
  const double step = 0.5 * M_PI / 180.0;
  const double range = range_deg * M_PI / 180.0;
  const int n = int(std::ceil(range / step));
  std::vector<std::pair<double, double>> profile;
  for (int k = -n; k <= n; ++k) {
    const double d = k * step;
    if (k != 0 && std::abs(turn.yaw_from_rough + turn.yaw_per_turn * d) > range) continue;
    Eigen::VectorXd qk = q;
    qk[0] -= d;
    const double s = baseSurfaceScore(samples, groups.groups[0], forwardKinematics(robot, turn.turned(T, d), qk), scan,
                                      stations, 0.01);
    profile.emplace_back(d, s);
    if (s < best - 1e-12) {
      best = s;
      best_d = d;
    }
  }
  // The yaw is seen when the best turn beats every turn 5 degrees or more away by a clear margin: a
  // dip, not a slope across a base the scan hardly shows. The margin is 5 % of the best score, or,
  // for a best turn at least 5 degrees inside the sweep, 8 times the profile's own noise (from the
  // differences of neighbouring turns): a base mostly hidden behind a fence scores its hidden
  // samples alike at every turn, which dilutes a clear dip below 5 % of the score.
  const double far = 5.0 * M_PI / 180.0;
  std::vector<double> steps;
  for (std::size_t k = 1; k < profile.size(); ++k) steps.push_back(std::abs(profile[k].second - profile[k - 1].second));
  double noise = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
    noise = 1.4826 * steps[steps.size() / 2] / std::sqrt(2.0);  // one score's sigma from a difference's MAD
  }
  const bool inside = profile.size() > 1 && best_d - profile.front().first >= far && profile.back().first - best_d >= far;
  const double margin = inside ? std::min(0.05 * best, 8.0 * noise) : 0.05 * best;
  ambiguous = false;
  for (const auto& [d, s] : profile)
    if (std::abs(d - best_d) >= far && s < best + margin) ambiguous = true;
  if (ambiguous || best_d == 0.0) return false;
  T = turn.turned(T, best_d);
  q[0] -= best_d;
  fit::clampToLimits(robot, q);
  return true;
}

// The direction in [base twist, q] that turns the base about the first joint's axis and the first
// joint back by as much: the arm does not move. When the scan cannot see it, the final refinement
// steps in the orthogonal complement only, so it neither wanders along it nor calls that motion
// "not converged".
Eigen::MatrixXd withoutBaseTrade(const RobotModel& robot, const Eigen::Isometry3d& T, const Eigen::VectorXd& q) {
  const int n = 6 + robot.dof();
  const Joint& j1 = robot.joints[std::size_t(robot.actuated_joints[0])];
  const Eigen::Isometry3d T1 = forwardKinematics(robot, T, q)[std::size_t(j1.child_link)];
  const Eigen::Vector3d a = (T1.linear() * j1.axis).normalized(), o = T1.translation();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  v.head<3>() = o.cross(a);  // x' = x + d a x (x - o): rho = o x a, phi = a
  v.segment<3>(3) = a;
  v[6] = -1.0;
  // Orthonormal complement of v: the last n - 1 columns of a full QR of v.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(v);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  return Q.rightCols(n - 1);
}

// A spherical wrist (three revolute axes through one point, the middle one square to the other
// two) puts its flange in every pose twice: (q4, q5, q6) and (q4 +- pi, -q5, q6 +- pi). The two
// differ only in how the wrist housings are turned, which a blunt coarse score and a partly
// hidden wrist may not tell apart, and no single-joint sweep reaches one from the other. The flips
// of q within the limits that leave the link after the three joints exactly where it was.
std::vector<Eigen::VectorXd> wristFlips(const RobotModel& robot, const Eigen::Isometry3d& T, const Eigen::VectorXd& q) {
  std::vector<Eigen::VectorXd> out;
  const auto revolute = [&](int j) {
    const JointType t = robot.joints[std::size_t(robot.actuated_joints[std::size_t(j)])].type;
    return t == JointType::kRevolute || t == JointType::kContinuous;
  };
  const auto within = [&](int j, double v) {
    const JointLimits& lim = robot.joints[std::size_t(robot.actuated_joints[std::size_t(j)])].limits;
    return !(v < lim.lower) && !(v > lim.upper);  // a continuous joint's limits are infinite
  };
  const std::vector<Eigen::Isometry3d> links = forwardKinematics(robot, T, q);
  for (int j = 0; j + 2 < robot.dof(); ++j) {
    if (!revolute(j) || !revolute(j + 1) || !revolute(j + 2)) continue;
    const std::size_t after = std::size_t(robot.joints[std::size_t(robot.actuated_joints[std::size_t(j + 2)])].child_link);
    // The first of the four turn signs that keeps both turned joints within their limits.
    for (const auto& [a, c] : {std::pair{M_PI, M_PI}, {M_PI, -M_PI}, {-M_PI, M_PI}, {-M_PI, -M_PI}}) {
      Eigen::VectorXd q2 = q;
      q2[j] += a;
      q2[j + 1] = -q2[j + 1];
      q2[j + 2] += c;
      if (!within(j, q2[j]) || !within(j + 1, q2[j + 1]) || !within(j + 2, q2[j + 2])) continue;
      const Eigen::Isometry3d moved = forwardKinematics(robot, T, q2)[after];
      if ((moved.translation() - links[after].translation()).norm() < 1e-9 &&
          (moved.linear() - links[after].linear()).norm() < 1e-9) {
        out.push_back(q2);
      }
      break;  // the other signs give the same wrist, turned by a full turn
    }
  }
  return out;
}

// One pass of the chain: Kawasaki's sequential stages (base, then joint by joint on the links it
// carries), then all parameters together.
RefinementResult refineCandidate(const RobotModel& robot, const ChainRefinement& refinement,
                                 const fit::ChainGroups& groups, const Eigen::Isometry3d& T_world_base_rough,
                                 const CoarseCandidate& start,
                                 const LinkSurfaceSamples& samples, const PointKdTree& scan_tree,
                                 const std::vector<Eigen::Vector3d>& stations, const ArticulatedFitParams& prm,
                                 const LinkSurfaceSamples& coarse_samples, const ScanDistanceField& field,
                                 const std::optional<Eigen::VectorXd>& q_guess, const StationOcclusion* occlusion,
                                 bool& base_yaw_ambiguous, std::vector<double>& margins) {
  const int n = 6 + robot.dof();
  RefinementParams sequential = prm.refinement;
  sequential.max_distance_schedule_m = prm.sequential_schedule_m;
  // The sequential stages only bring each part near its data for the joint refinement: a few
  // steps per level, stationary or not.
  sequential.max_iterations_per_level = std::min(sequential.max_iterations_per_level, 8);
  sequential.max_iterations_final = sequential.max_iterations_per_level;
  Eigen::Isometry3d T = start.T_world_base;
  Eigen::VectorXd q = start.q;
  int iterations = 0;
  for (std::size_t g = 0; g < groups.groups.size(); ++g) {
    bool has_mesh = false;
    std::vector<std::uint8_t> active(robot.links.size(), 0);
    for (int l : groups.groups[g]) {
      active[std::size_t(l)] = 1;
      has_mesh = has_mesh || !linkSurfaceMesh(robot, std::size_t(l)).triangles.empty();
    }
    if (!has_mesh) continue;
    Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(n, g == 0 ? 4 : 1);
    if (g == 0) {
      // The base stage moves the base as the coarse search did: translation and a turn about its
      // own axis. Tilt is left to the joint refinement, where the whole arm holds it; a small or
      // round base alone would tilt on noise.
      basis.block<3, 3>(0, 0).setIdentity();
      basis.block<3, 1>(3, 3) = T.linear().col(2);
    } else {
      basis(5 + Eigen::Index(g), 0) = 1.0;
    }
    const RefinementResult r = refinement.refine(T, q, basis, active, sequential);
    T = r.T_world_base;
    q = r.q;
    iterations += r.iterations;
  }
  if (resolveBaseYaw(robot, samples, groups, scan_tree, stations, T, q, T_world_base_rough, prm.coarse.base_yaw_range_deg,
                     base_yaw_ambiguous)) {
    const RefinementResult r = refinement.refine(T, q, Eigen::MatrixXd::Identity(n, n),
                                                 std::vector<std::uint8_t>(robot.links.size(), 1), sequential);
    T = r.T_world_base;
    q = r.q;
    iterations += r.iterations;
  }
  Eigen::MatrixXd final_basis = Eigen::MatrixXd::Identity(n, n);
  if (base_yaw_ambiguous) {
    // Traded: the scan does not tell the yaw, so the rough pose's stands, with the first joint
    // turned to match, rather than whichever turn the sequential stages drifted to.
    const BaseTurn turn(robot, T, q, T_world_base_rough);
    const double d = -turn.yaw_from_rough * turn.yaw_per_turn;
    T = turn.turned(T, d);
    q[0] -= d;
    fit::clampToLimits(robot, q);
    final_basis = withoutBaseTrade(robot, T, q);
  }
  RefinementResult all = refinement.refine(T, q, final_basis,
                                           std::vector<std::uint8_t>(robot.links.size(), 1), prm.refinement);
  // The coarse search chose each joint with the joints above it at their coarse values; on a small
  // robot a parent a few degrees off (the refinement fixes it) moves a wrist link enough for a
  // wrong basin to score best, and the refinement cannot leave that basin. So, Kawasaki's order
  // once more at the refined state: each joint swept again over its range with the others held,
  // and when one lands in another basin, the whole chain is refined again from there; the lower
  // robust cost at the final trim wins.
  // The whole chain refined again from other joint values q2; kept when its robust cost is lower.
  const auto refineFrom = [&](const Eigen::VectorXd& q2) {
    if (base_yaw_ambiguous) final_basis = withoutBaseTrade(robot, all.T_world_base, q2);
    RefinementResult again = refinement.refine(all.T_world_base, q2, final_basis,
                                               std::vector<std::uint8_t>(robot.links.size(), 1), prm.refinement);
    iterations += again.iterations;
    if (!(again.converged && again.scan_cost < all.scan_cost)) return false;
    const int kept = all.iterations;
    all = std::move(again);
    all.iterations += kept;
    return true;
  };
  for (int pass = 0; pass < prm.resweep_passes && robot.dof() > 0; ++pass) {
    bool accepted = false;
    for (int j = 0; j < robot.dof(); ++j) {
      if (j == 0 && base_yaw_ambiguous) continue;  // traded against the base yaw: nothing to decide
      // The margins of the last sweep replace the coarse ones: they were measured with every other
      // joint at its refined value.
      const double v = resweepJoint(robot, coarse_samples, field, stations, all.T_world_base, all.q, j, q_guess,
                                    prm.coarse, occlusion, &margins[std::size_t(j)]);
      const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(j)])];
      double d = std::abs(v - all.q[j]);
      if (joint.type == JointType::kContinuous) d = std::abs(std::remainder(v - all.q[j], 2.0 * M_PI));
      const double basin = joint.type == JointType::kPrismatic ? 4.0 * prm.coarse.joint_step_m
                                                               : prm.coarse.minima_separation_deg * M_PI / 180.0;
      if (d < basin) continue;
      // The coarse score is blunt: the move stands only when the fine robust cost agrees.
      Eigen::VectorXd q2 = all.q;
      q2[j] = v;
      accepted = refineFrom(q2) || accepted;
    }
    if (!accepted) break;
  }
  for (const Eigen::VectorXd& q2 : wristFlips(robot, all.T_world_base, all.q)) refineFrom(q2);
  all.iterations += iterations;
  return all;
}

}  // namespace

double robotReachBound(const RobotModel& robot) {
  std::vector<double> reach(robot.links.size(), 0.0);
  double bound = 0.0;
  const auto linkRadius = [&](std::size_t l) {
    return std::max(meshRadius(robot.links[l].visual.mesh), meshRadius(robot.links[l].collision.mesh));
  };
  bound = linkRadius(std::size_t(robot.root_link));
  for (const Joint& j : robot.joints) {
    double r = reach[std::size_t(j.parent_link)] + j.T_parent_joint.translation().norm();
    if (j.type == JointType::kPrismatic)
      r += std::max(std::abs(j.limits.lower), std::abs(j.limits.upper));
    reach[std::size_t(j.child_link)] = r;
    bound = std::max(bound, r + linkRadius(std::size_t(j.child_link)));
  }
  return bound;
}

ArticulatedFitResult fitArticulatedRobot(const PointCloud& scan, const RobotModel& robot,
                                         const Eigen::Isometry3d& T_world_base_rough,
                                         const std::optional<Eigen::VectorXd>& q_guess,
                                         const ArticulatedFitParams& prm) {
  const auto start = std::chrono::steady_clock::now();
  if (q_guess && q_guess->size() != robot.dof()) throw InternalError("fitArticulatedRobot: guess size != dof");
  ArticulatedFitResult out;
  out.T_world_base = T_world_base_rough;
  out.q = q_guess ? *q_guess : Eigen::VectorXd::Zero(robot.dof());
  fit::clampToLimits(robot, out.q);

  // 1. Crop to a sphere that holds the robot wherever the base search may put it.
  const double search = std::hypot(prm.coarse.base_xy_range_m * std::sqrt(2.0), prm.coarse.base_z_range_m);
  const double radius = robotReachBound(robot) + search + prm.crop_margin_m;
  const Eigen::Vector3d centre = T_world_base_rough.translation();
  std::vector<Eigen::Vector3f> near;
  std::vector<std::int32_t> near_station;
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f& p = scan.positions[i];
    if (!p.allFinite() || (p.cast<double>() - centre).norm() > radius) continue;
    near.push_back(p);
    const std::int32_t s = scan.hasGridIndex() ? scan.scan_index[i] : -1;
    near_station.push_back(s >= 0 && std::size_t(s) < scan.scans.size() ? s : -1);
    box.extend(p.cast<double>());
  }
  out.scan_points_near = near.size();
  out.links.resize(robot.links.size());
  for (std::size_t l = 0; l < robot.links.size(); ++l) out.links[l].name = robot.links[l].name;
  if (near.size() < prm.min_inliers) {
    out.status = ArticulatedFitResult::Status::kNoScanNearRobot;
    out.message = std::to_string(near.size()) + " scan points within " + std::to_string(radius) +
                  " m of the rough base pose (at least " + std::to_string(prm.min_inliers) + " needed)";
    out.seconds = seconds(start);
    return out;
  }
  std::vector<Eigen::Vector3d> stations;
  for (const ScanGrid& g : scan.scans) stations.push_back(g.T_world_scanner.translation());

  // 2. Coarse search on the distance field of the thinned scan.
  const std::vector<std::size_t> coarse_idx = voxelSubsample(near, prm.coarse_voxel_m);
  std::vector<Eigen::Vector3f> coarse_pts;
  for (std::size_t i : coarse_idx) coarse_pts.push_back(near[i]);
  DistanceFieldParams dfp;
  dfp.voxel_m = prm.distance_field_voxel_m;
  dfp.truncation_m = prm.coarse.truncation_m * 2.0;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(dfp.truncation_m);
  const ScanDistanceField field(coarse_pts, Eigen::AlignedBox3d(box.min() - pad, box.max() + pad), dfp);
  std::vector<Eigen::Isometry3d> station_poses;
  for (const ScanGrid& g : scan.scans) station_poses.push_back(g.T_world_scanner);
  const StationOcclusion occlusion(near, near_station, station_poses, prm.occlusion);
  LinkSurfaceSampleParams coarse_sp;
  coarse_sp.spacing_m = prm.coarse_sample_spacing_m;
  coarse_sp.max_samples_per_link = prm.coarse_samples_per_link;
  coarse_sp.seed = prm.seed;
  const LinkSurfaceSamples coarse_samples = sampleLinkSurfaces(robot, coarse_sp);
  const CoarseSearchResult coarse =
      coarseChainSearch(robot, coarse_samples, field, stations, T_world_base_rough, q_guess, prm.coarse, &occlusion);
  out.flat_joints = coarse.flat_joints;
  out.coarse_evaluations = coarse.evaluations;
  out.coarse_seconds = seconds(start);

  // 3-4. Sequential and joint refinement of the best coarse candidates; the lowest robust cost wins.
  FitScan fs;
  fs.stations = stations;
  // The same thinning as the coarse stage's by default: not computed twice (0.3 s on the demo).
  for (std::size_t i : prm.fine_voxel_m == prm.coarse_voxel_m ? coarse_idx : voxelSubsample(near, prm.fine_voxel_m)) {
    fs.points.push_back(near[i].cast<double>());
    fs.station.push_back(near_station[i]);
  }
  out.scan_points_used = fs.points.size();
  fs.estimate_normals = prm.refinement.min_normal_agreement > 0.0;
  {
    std::vector<Eigen::Vector3f> fine_f;
    for (const Eigen::Vector3d& p : fs.points) fine_f.push_back(p.cast<float>());
    fs.sparse.assign(fs.points.size(), 0);
    for (std::size_t i : voxelSubsample(fine_f, 2.0 * prm.fine_voxel_m)) fs.sparse[i] = 1;
  }
  LinkSurfaceSampleParams fine_sp;
  fine_sp.spacing_m = prm.fine_sample_spacing_m;
  fine_sp.max_samples_per_link = prm.fine_samples_per_link;
  fine_sp.seed = prm.seed + 1;
  const LinkSurfaceSamples fine_samples = sampleLinkSurfaces(robot, fine_sp);
  const ChainRefinement refinement(robot, fine_samples, fs);
  const PointKdTree scan_tree(fs.points);
  const fit::ChainGroups groups = fit::chainGroups(robot);
  std::optional<RefinementResult> best;
  std::vector<double> best_margins;
  const std::size_t tries = std::min<std::size_t>(coarse.candidates.size(), std::size_t(std::max(1, prm.refined_candidates)));
  for (std::size_t c = 0; c < tries; ++c) {
    // A runner-up the coarse score already puts far behind is not worth a refinement.
    if (c > 0 && coarse.candidates[c].score > coarse.candidates[0].score * (1.0 + prm.runner_up_score_ratio)) break;
    bool yaw_ambiguous = false;
    std::vector<double> margins = coarse.candidates[c].joint_margins;
    margins.resize(std::size_t(robot.dof()), 1.0);
    RefinementResult r = refineCandidate(robot, refinement, groups, T_world_base_rough, coarse.candidates[c], fine_samples, scan_tree,
                                         stations, prm, coarse_samples, field, q_guess, &occlusion, yaw_ambiguous, margins);
    out.iterations += r.iterations;
    if (!best || r.scan_cost < best->scan_cost) {
      best = std::move(r);
      best_margins = margins;
      out.base_yaw_observable = !yaw_ambiguous;
    }
  }
  if (!best) {
    out.status = ArticulatedFitResult::Status::kNotConverged;
    out.message = "the coarse search found no candidate pose";
    out.seconds = seconds(start);
    return out;
  }

  // 4b. Polish at full density. The refinement thins the scan to fine_voxel_m so that its hundreds
  // of iterations stay cheap, which leaves a small link a few scan points (a wrist housing of 300
  // returns keeps 130) and the joints it holds a noisy angle. The last trim once more, from the
  // best pose, on the points thinned to polish_voxel_m that lie near the fitted links.
  if (prm.polish_voxel_m > 0.0 && prm.polish_voxel_m < prm.fine_voxel_m && best->converged) {
    RefinementParams polish = prm.refinement;
    polish.max_distance_schedule_m = {prm.refinement.max_distance_schedule_m.back()};
    const std::vector<Eigen::Isometry3d> T_links = forwardKinematics(robot, best->T_world_base, best->q);
    std::vector<std::pair<std::size_t, Eigen::AlignedBox3d>> boxes;  // link, mesh bounds in its frame
    for (std::size_t l = 0; l < robot.links.size(); ++l) {
      Eigen::AlignedBox3d b;
      for (const Eigen::Vector3d& v : linkSurfaceMesh(robot, l).vertices) b.extend(v);
      if (!b.isEmpty()) boxes.emplace_back(l, b);
    }
    const double reach = polish.max_distance_schedule_m.back();
    FitScan dense;
    dense.stations = stations;
    for (std::size_t i : voxelSubsample(near, prm.polish_voxel_m)) {
      const Eigen::Vector3d p = near[i].cast<double>();
      bool close = false;
      for (const auto& [l, b] : boxes) close = close || b.exteriorDistance(T_links[l].inverse() * p) <= reach;
      if (!close) continue;
      dense.points.push_back(p);
      dense.station.push_back(near_station[i]);
    }
    dense.estimate_normals = prm.refinement.min_normal_agreement > 0.0;
    const ChainRefinement polisher(robot, fine_samples, dense);
    const Eigen::MatrixXd basis = out.base_yaw_observable ? Eigen::MatrixXd::Identity(6 + robot.dof(), 6 + robot.dof())
                                                          : withoutBaseTrade(robot, best->T_world_base, best->q);
    RefinementResult polished = polisher.refine(best->T_world_base, best->q, basis,
                                                std::vector<std::uint8_t>(robot.links.size(), 1), polish);
    out.iterations += polished.iterations;
    // A polish that does not settle leaves the pose the thinned scan reached.
    if (polished.converged) {
      best = std::move(polished);
      out.scan_points_polished = dense.points.size();
    }
  }

  // 5. Result, statistics and observability.
  out.T_world_base = best->T_world_base;
  out.q = best->q;
  fit::nearestTurns(robot, q_guess ? *q_guess : Eigen::VectorXd::Zero(robot.dof()), out.q);
  out.cost = best->cost;
  out.joint_observability = best->joint_observability;
  out.joint_std_rad = best->joint_std_rad;
  std::size_t inliers = 0;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    out.links[l].residual_rms_m = best->links[l].rms_m;
    out.links[l].inliers = best->links[l].inliers;
    inliers += best->links[l].inliers;
  }
  out.joint_margins = best_margins;
  for (int j = 0; j < robot.dof(); ++j) {
    const bool ambiguous = std::size_t(j) < out.joint_margins.size() && out.joint_margins[std::size_t(j)] < prm.min_joint_margin;
    const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(j)])];
    const double std_limit = joint.type == JointType::kPrismatic ? prm.max_joint_std_deg * 1e-3 : prm.max_joint_std_deg * M_PI / 180.0;
    const bool loose = !(out.joint_std_rad[j] <= std_limit);  // prismatic: the limit reads as mm
    // A round base leaves its yaw and the first joint traded against each other: neither is known.
    const bool traded = j == 0 && !out.base_yaw_observable;
    if (!(out.joint_observability[j] >= prm.min_joint_observability) || ambiguous || loose || traded)
      out.unobservable_joints.push_back(j);
  }
  if (!best->converged) {
    out.status = ArticulatedFitResult::Status::kNotConverged;
    out.message = "the refinement did not reach a stationary point of its robust cost (relative decrease below " +
                  std::to_string(prm.refinement.relative_cost_tolerance) + " and surface motion below " +
                  std::to_string(prm.refinement.surface_motion_tolerance_m * 1e6) + " um) within " +
                  std::to_string(prm.refinement.max_iterations_final) + " iterations at the final trim";
  } else if (inliers < prm.min_inliers) {
    out.status = ArticulatedFitResult::Status::kNotConverged;
    out.message = "only " + std::to_string(inliers) + " scan points lie on the fitted links";
  } else {
    out.status = ArticulatedFitResult::Status::kConverged;
  }
  out.seconds = seconds(start);
  return out;
}

}  // namespace twin
