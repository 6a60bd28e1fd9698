#include "twin/app/internal/fit_stage.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "reconstruction/link_point_removal.h"
#include "twin/app/internal/json_geometry.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin::app {
namespace {

using json = nlohmann::ordered_json;

double positive(const StageParams& s, std::string_view key, double fallback) {
  const double v = s.getDouble(key, fallback);
  if (!(v > 0.0)) throw s.error(key, "a positive number", std::to_string(v));
  return v;
}

int positiveInt(const StageParams& s, std::string_view key, int fallback) {
  const std::int64_t v = s.getInt(key, fallback);
  if (v < 1 || v > 1000) throw s.error(key, "an integer in 1..1000", std::to_string(v));
  return int(v);
}

}  // namespace

FitStageParams readFitStageParams(const CellConfig& cell) {
  const StageParams s = cell.stage("fit");
  s.checkKnownKeys({"base_search_xy_m", "base_search_z_m", "base_search_yaw_deg", "joint_step_deg", "beam_width",
                    "base_candidates", "minima_per_joint", "refined_candidates", "max_iterations_per_level", "fine_voxel_m",
                    "polish_voxel_m",
                    "kernel_scale_min_m", "min_joint_observability", "link_distance_m"});
  FitStageParams p;
  ArticulatedFitParams& f = p.fit;
  f.coarse.base_xy_range_m = s.getDouble("base_search_xy_m", f.coarse.base_xy_range_m);
  f.coarse.base_z_range_m = s.getDouble("base_search_z_m", f.coarse.base_z_range_m);
  f.coarse.base_yaw_range_deg = s.getDouble("base_search_yaw_deg", f.coarse.base_yaw_range_deg);
  for (const char* k : {"base_search_xy_m", "base_search_z_m", "base_search_yaw_deg"})
    if (s.getDouble(k, 0.0) < 0.0) throw s.error(k, "a number >= 0", std::to_string(s.getDouble(k, 0.0)));
  f.coarse.joint_step_deg = positive(s, "joint_step_deg", f.coarse.joint_step_deg);
  f.coarse.beam_width = positiveInt(s, "beam_width", f.coarse.beam_width);
  f.coarse.base_candidates = positiveInt(s, "base_candidates", f.coarse.base_candidates);
  f.coarse.minima_per_joint = positiveInt(s, "minima_per_joint", f.coarse.minima_per_joint);
  f.refined_candidates = positiveInt(s, "refined_candidates", f.refined_candidates);
  f.refinement.max_iterations_per_level = positiveInt(s, "max_iterations_per_level", f.refinement.max_iterations_per_level);
  f.fine_voxel_m = positive(s, "fine_voxel_m", f.fine_voxel_m);
  f.polish_voxel_m = s.getDouble("polish_voxel_m", f.polish_voxel_m);
  if (!(f.polish_voxel_m >= 0.0))
    throw s.error("polish_voxel_m", "a number >= 0 (0: no polish)", std::to_string(f.polish_voxel_m));
  f.refinement.kernel_scale_min_m = positive(s, "kernel_scale_min_m", f.refinement.kernel_scale_min_m);
  f.min_joint_observability = s.getDouble("min_joint_observability", f.min_joint_observability);
  if (f.min_joint_observability < 0.0 || f.min_joint_observability >= 1.0)
    throw s.error("min_joint_observability", "a number in [0, 1)", std::to_string(f.min_joint_observability));
  p.link_distance_m = positive(s, "link_distance_m", p.link_distance_m);
  f.seed = cell.seed + 1;
  return p;
}

bool FitStageResult::allConverged() const {
  for (const auto& r : robots)
    if (!r.converged()) return false;
  return true;
}

FitStageResult runFitStage(const CellConfig& cell, const std::vector<RobotModel>& robots, const PointCloud& scan,
                           const FitStageParams& params, bool quiet) {
  FitStageResult out;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotConfig& rc = cell.robots[i];
    const std::optional<Eigen::VectorXd> guess = jointGuess(cell, i, robots[i]);
    ArticulatedFitResult r = fitArticulatedRobot(scan, robots[i], rc.base, guess, params.fit);
    if (r.status == ArticulatedFitResult::Status::kNoScanNearRobot)
      throw InputError(cell.file.string(), lineRef(rc.line), "robots." + rc.name + ".base",
                       "a rough base pose with the robot's scan points around it", r.message);
    if (!r.converged())
      std::fprintf(stderr, "twin fit: robot %s did NOT converge: %s\n", rc.name.c_str(), r.message.c_str());
    if (!quiet) {
      std::size_t inliers = 0;
      for (const FittedLink& l : r.links) inliers += l.inliers;
      std::fprintf(stderr, "twin fit: robot %s: %s, %zu scan points near, %zu used, %zu polished, %zu on the links, %d iterations, %.2f s\n",
                   rc.name.c_str(), r.converged() ? "converged" : "not converged", r.scan_points_near,
                   r.scan_points_used, r.scan_points_polished, inliers, r.iterations, r.seconds);
    }
    out.robots.push_back(std::move(r));
  }
  return out;
}

std::string fitJson(const CellConfig& cell, const std::vector<RobotModel>& robots, const FitStageResult& result) {
  json list = json::array();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotModel& m = robots[i];
    const ArticulatedFitResult& r = result.robots[i];
    json joints = json::object(), stds = json::object(), observability = json::object(), margins = json::object();
    for (int k = 0; k < m.dof(); ++k) {
      const Joint& j = m.joints[std::size_t(m.actuated_joints[std::size_t(k)])];
      const double v = r.q[k];
      if (j.type == JointType::kPrismatic)
        joints[j.name] = {{"m", v}, {"mm", v * 1e3}};
      else
        joints[j.name] = {{"rad", v}, {"deg", v * 180.0 / M_PI}};
      const double sd = r.joint_std_rad.size() ? r.joint_std_rad[k] : INFINITY;
      stds[j.name] = std::isfinite(sd) ? json(roundSignificant(j.type == JointType::kPrismatic ? sd * 1e3 : sd * 180.0 / M_PI, 4))
                                       : json(nullptr);
      observability[j.name] = roundSignificant(r.joint_observability.size() ? r.joint_observability[k] : 0.0, 4);
      margins[j.name] = roundSignificant(std::size_t(k) < r.joint_margins.size() ? r.joint_margins[std::size_t(k)] : 0.0, 4);
    }
    json unobservable = json::array();
    for (int k : r.unobservable_joints) unobservable.push_back(m.joints[std::size_t(m.actuated_joints[std::size_t(k)])].name);
    json flat = json::array();
    for (int k : r.flat_joints) flat.push_back(m.joints[std::size_t(m.actuated_joints[std::size_t(k)])].name);
    json links = json::object();
    for (const FittedLink& l : r.links)
      if (l.inliers > 0) links[l.name] = {{"residual_rms_m", roundSignificant(l.residual_rms_m, 4)}, {"inliers", l.inliers}};
    json entry = {{"name", cell.robots[i].name},
                  {"urdf", cell.robots[i].urdf.string()},
                  {"T_world_base", matrixJson(r.T_world_base)},
                  {"base", poseJson(r.T_world_base)},
                  {"joints", joints},
                  {"unobservable_joints", unobservable},
                  {"base_yaw_observable", r.base_yaw_observable},
                  {"links", links},
                  {"iterations", r.iterations},
                  {"converged", r.converged()},
                  {"time_s", roundSignificant(r.seconds, 4)}};
    if (!r.converged()) entry["failure"] = r.message;
    entry["diagnostics"] = {{"joint_std", stds},  // deg (mm for prismatic joints), from the final normal matrix
                            {"joint_observability", observability},
                            {"coarse_flat_joints", flat},
                            {"coarse_margins", margins},
                            {"coarse_evaluations", r.coarse_evaluations},
                            {"coarse_time_s", roundSignificant(r.coarse_seconds, 4)},
                            {"scan_points_near", r.scan_points_near},
                            {"scan_points_used", r.scan_points_used},
                            {"scan_points_polished", r.scan_points_polished},
                            {"robust_cost", roundSignificant(r.cost, 6)}};
    list.push_back(entry);
  }
  return json({{"robots", list}}).dump(1) + "\n";
}

PointCloud harnessCandidates(const PointCloud& scan, const std::vector<RobotModel>& robots,
                             const FitStageResult& result, double link_distance_m, std::size_t* link_points) {
  PosedLinkSurfaces all;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const PosedLinkSurfaces one =
        poseLinkSurfaces(robots[i], forwardKinematics(robots[i], result.robots[i].T_world_base, result.robots[i].q));
    const auto offset = int(all.vertices.size());
    all.vertices.insert(all.vertices.end(), one.vertices.begin(), one.vertices.end());
    for (std::size_t t = 0; t < one.triangles.size(); ++t) {
      all.triangles.push_back(one.triangles[t] + Eigen::Vector3i::Constant(offset));
      all.triangle_link.push_back(one.triangle_link[t]);
    }
  }
  LinkPointRemovalParams p;
  p.link_distance_m = link_distance_m;
  p.max_distance_m = link_distance_m;
  const LinkPointRemovalResult removal = removeLinkPoints(scan, all, p);
  if (link_points) *link_points = removal.link_points;
  return candidatePoints(scan, removal);
}

}  // namespace twin::app
