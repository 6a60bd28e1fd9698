// A robot's links as kinematic colliders of a RopeWorld. Each link's collision mesh (the visual
// one when a link has no collision geometry) is split into convex pieces once
// (sim/convex_pieces.h; Bullet's soft contact only sees convex shapes), and the pieces are reused
// for every world and rope. Poses come from forward kinematics (twin/core/kinematics.h).
// A link without geometry still gets a collider, so that clamps on it can follow it: a 0.1 mm
// tetrahedron at its origin, too small to matter for contact.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/convex_pieces.h"
#include "sim/rope_simulation.h"
#include "twin/core/robot_model.h"
#include "twin/core/trajectory.h"

namespace twin::sim {

struct RobotCollidersParams {
  ConvexPiecesParams pieces;
  bool visual_when_no_collision = true;
};

struct LinkPieces {
  int link = -1;
  std::string name;
  std::vector<Mesh> hulls;  // link frame
  bool has_geometry = false;
  Eigen::AlignedBox3d bounds;  // of the hulls, link frame (empty without geometry)
};

class RobotColliders {
 public:
  RobotColliders() = default;
  RobotColliders(const RobotModel& robot, const RobotCollidersParams& params = {});

  const std::vector<LinkPieces>& links() const { return links_; }  // indexed like robot.links

  // Adds every link as a kinematic collider named after it, at T_world_links (forwardKinematics
  // of the robot); returns the collider index per link.
  std::vector<int> addTo(RopeWorld& world, const std::vector<Eigen::Isometry3d>& T_world_links) const;
  // The poses the links reach at the end of the next RopeWorld::step().
  static void setPoses(RopeWorld& world, const std::vector<int>& colliders,
                       const std::vector<Eigen::Isometry3d>& T_world_links);

  // Upper bound of the speed of any point of any link's pieces along the trajectory, from the
  // corners of the links' bounding boxes (the speed of a rigid body's point is convex in the point,
  // so a box corner is at least as fast as anything inside the box), by finite differences over
  // the trajectory resampled at sample_dt_s (m/s).
  double maxSurfaceSpeed(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                         const Trajectory& trajectory, double sample_dt_s = 0.005) const;

 private:
  std::vector<LinkPieces> links_;
};

}  // namespace twin::sim
