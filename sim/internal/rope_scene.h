// The rope world of a robot cell at the scan pose, shared by the program simulation and the
// sim-to-scan calibration: the robot's links as kinematic colliders, the environment boxes as one
// static collider, and each RopeSpec as a rope pinned at its clamps with the clamps' tangents.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/environment_boxes.h"
#include "sim/robot_colliders.h"
#include "sim/rope_simulation.h"
#include "sim/rope_spec.h"
#include "twin/core/robot_model.h"

namespace twin::sim::internal {

struct RopeSceneSettings {
  RopeWorldParams world;
  double max_segment_length_m = 0.02;
  double segment_over_radius = 1.5;  // node spacing <= this x radius (see program_ropes.h)
  double contact_free_end_m = 0.03;
};

// A RopeSpec turned into RopeWorld terms.
struct PreparedRope {
  RopeParams params;
  RopeEnd a, b;
  std::vector<Eigen::Vector3d> initial;  // clamp a, centerline, clamp b
  double max_radius_m = 0.0;
  // Radius profile: arc-length fraction (0..1) -> radius.
  std::vector<double> profile_s, profile_r;
};

struct RopeScene {
  RopeWorld world;
  std::vector<int> link_colliders;  // per robot link
  int environment_collider = -1;
  std::vector<int> ropes;           // per spec
  std::vector<PreparedRope> prepared;
  std::vector<std::vector<double>> node_radius;  // per rope, per node
};

// Throws InputError (spec.source, "harness N") for an unknown clamp link, an empty centerline or
// radius, non-finite values, and what RopeWorld::addRope refuses.
PreparedRope prepareRope(const RopeSpec& spec, const std::vector<Eigen::Isometry3d>& T_world_links,
                         const std::vector<int>& link_colliders, const RopeSceneSettings& settings);

// `q` is the robot's pose the centerlines were scanned at. `obstacles`: further static colliders
// (world frame, closed meshes; each is decomposed into convex pieces).
RopeScene buildRopeScene(const RobotModel& robot, const RobotColliders& colliders,
                         const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q,
                         const std::vector<RopeSpec>& specs, const std::vector<EnvironmentBox>& environment,
                         const RopeSceneSettings& settings, const std::vector<Mesh>& obstacles = {});

std::string ropeLabel(const RopeSpec& spec);  // "rope 'name' (harness 3)"

}  // namespace twin::sim::internal
