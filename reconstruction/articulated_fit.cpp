#include "reconstruction/articulated_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "reconstruction/internal/chain_model.h"
#include "reconstruction/link_surface_samples.h"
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

// One pass of the chain: Kawasaki's sequential stages (base, then joint by joint on the links it
// carries), then all parameters together.
RefinementResult refineCandidate(const RobotModel& robot, const ChainRefinement& refinement,
                                 const fit::ChainGroups& groups, const CoarseCandidate& start,
                                 const ArticulatedFitParams& prm) {
  const int n = 6 + robot.dof();
  RefinementParams sequential = prm.refinement;
  sequential.max_distance_schedule_m = prm.sequential_schedule_m;
  sequential.max_iterations_per_level = std::min(sequential.max_iterations_per_level, 8);
  Eigen::Isometry3d T = start.T_world_base;
  Eigen::VectorXd q = start.q;
  int iterations = 0;
  for (std::size_t g = 0; g < groups.groups.size(); ++g) {
    bool has_mesh = false;
    std::vector<std::uint8_t> active(robot.links.size(), 0);
    for (int l : groups.groups[g]) {
      active[std::size_t(l)] = 1;
      has_mesh = has_mesh || !linkSurfaceMesh(robot.links[std::size_t(l)]).triangles.empty();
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
  RefinementResult all = refinement.refine(T, q, Eigen::MatrixXd::Identity(n, n),
                                           std::vector<std::uint8_t>(robot.links.size(), 1), prm.refinement);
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
  LinkSurfaceSampleParams coarse_sp;
  coarse_sp.spacing_m = prm.coarse_sample_spacing_m;
  coarse_sp.max_samples_per_link = prm.coarse_samples_per_link;
  coarse_sp.seed = prm.seed;
  const LinkSurfaceSamples coarse_samples = sampleLinkSurfaces(robot, coarse_sp);
  const CoarseSearchResult coarse =
      coarseChainSearch(robot, coarse_samples, field, stations, T_world_base_rough, q_guess, prm.coarse);
  out.flat_joints = coarse.flat_joints;
  out.coarse_evaluations = coarse.evaluations;
  out.coarse_seconds = seconds(start);

  // 3-4. Sequential and joint refinement of the best coarse candidates; the lowest robust cost wins.
  FitScan fs;
  fs.stations = stations;
  for (std::size_t i : voxelSubsample(near, prm.fine_voxel_m)) {
    fs.points.push_back(near[i].cast<double>());
    fs.station.push_back(near_station[i]);
  }
  out.scan_points_used = fs.points.size();
  LinkSurfaceSampleParams fine_sp;
  fine_sp.spacing_m = prm.fine_sample_spacing_m;
  fine_sp.max_samples_per_link = prm.fine_samples_per_link;
  fine_sp.seed = prm.seed + 1;
  const LinkSurfaceSamples fine_samples = sampleLinkSurfaces(robot, fine_sp);
  const ChainRefinement refinement(robot, fine_samples, fs);
  const fit::ChainGroups groups = fit::chainGroups(robot);
  std::optional<RefinementResult> best;
  std::size_t best_candidate = 0;
  const std::size_t tries = std::min<std::size_t>(coarse.candidates.size(), std::size_t(std::max(1, prm.refined_candidates)));
  for (std::size_t c = 0; c < tries; ++c) {
    RefinementResult r = refineCandidate(robot, refinement, groups, coarse.candidates[c], prm);
    out.iterations += r.iterations;
    if (!best || r.cost < best->cost) {
      best = std::move(r);
      best_candidate = c;
    }
  }
  if (!best) {
    out.status = ArticulatedFitResult::Status::kNotConverged;
    out.message = "the coarse search found no candidate pose";
    out.seconds = seconds(start);
    return out;
  }

  // 5. Result, statistics and observability.
  out.T_world_base = best->T_world_base;
  out.q = best->q;
  out.cost = best->cost;
  out.joint_observability = best->joint_observability;
  out.joint_std_rad = best->joint_std_rad;
  std::size_t inliers = 0;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    out.links[l].residual_rms_m = best->links[l].rms_m;
    out.links[l].inliers = best->links[l].inliers;
    inliers += best->links[l].inliers;
  }
  out.joint_margins = coarse.candidates[best_candidate].joint_margins;
  for (int j = 0; j < robot.dof(); ++j) {
    const bool ambiguous = std::size_t(j) < out.joint_margins.size() && out.joint_margins[std::size_t(j)] < prm.min_joint_margin;
    if (!(out.joint_observability[j] >= prm.min_joint_observability) || ambiguous) out.unobservable_joints.push_back(j);
  }
  if (!best->converged) {
    out.status = ArticulatedFitResult::Status::kNotConverged;
    out.message = "the refinement did not settle within " +
                  std::to_string(prm.refinement.max_iterations_per_level) + " iterations per level";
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
