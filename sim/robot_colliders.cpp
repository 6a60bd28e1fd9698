#include "sim/robot_colliders.h"

#include <algorithm>

#include "twin/core/kinematics.h"

namespace twin::sim {
namespace {

Mesh tinyTetrahedron() {
  Mesh m;
  const double e = 1e-4;
  m.vertices = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(e, 0, 0), Eigen::Vector3d(0, e, 0), Eigen::Vector3d(0, 0, e)};
  m.triangles = {Eigen::Vector3i(0, 2, 1), Eigen::Vector3i(0, 1, 3), Eigen::Vector3i(0, 3, 2), Eigen::Vector3i(1, 2, 3)};
  return m;
}

}  // namespace

RobotColliders::RobotColliders(const RobotModel& robot, const RobotCollidersParams& params) {
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    const Link& link = robot.links[i];
    LinkPieces lp;
    lp.link = static_cast<int>(i);
    lp.name = link.name;
    const Mesh* mesh = &link.collision.mesh;
    if (mesh->empty() && params.visual_when_no_collision) mesh = &link.visual.mesh;
    if (!mesh->empty()) {
      for (ConvexPiece& piece : convexPieces(*mesh, params.pieces).pieces) {
        if (piece.hull.vertices.size() >= 4) lp.hulls.push_back(std::move(piece.hull));
      }
    }
    lp.has_geometry = !lp.hulls.empty();
    if (!lp.has_geometry) lp.hulls.push_back(tinyTetrahedron());
    else
      for (const Mesh& h : lp.hulls)
        for (const Eigen::Vector3d& v : h.vertices) lp.bounds.extend(v);
    links_.push_back(std::move(lp));
  }
}

std::vector<int> RobotColliders::addTo(RopeWorld& world, const std::vector<Eigen::Isometry3d>& T_world_links) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    Collider c;
    c.name = links_[i].name;
    c.kinematic = true;
    c.T_world_body = T_world_links.at(i);
    out.push_back(world.addCollider(c, links_[i].hulls));
  }
  return out;
}

void RobotColliders::setPoses(RopeWorld& world, const std::vector<int>& colliders,
                              const std::vector<Eigen::Isometry3d>& T_world_links) {
  for (std::size_t i = 0; i < colliders.size(); ++i) {
    if (colliders[i] >= 0) world.setColliderPose(colliders[i], T_world_links.at(i));
  }
}

double RobotColliders::maxSurfaceSpeed(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                                       const Trajectory& trajectory, double sample_dt_s) const {
  if (trajectory.size() < 2) return 0.0;
  const Trajectory fine = trajectory.resample(sample_dt_s);
  std::vector<std::vector<Eigen::Vector3d>> prev;
  double best = 0.0;
  for (std::size_t k = 0; k < fine.size(); ++k) {
    const std::vector<Eigen::Isometry3d> T = forwardKinematics(robot, T_world_base, fine.positions[k]);
    std::vector<std::vector<Eigen::Vector3d>> now(links_.size());
    for (std::size_t i = 0; i < links_.size(); ++i) {
      if (!links_[i].has_geometry) continue;
      for (int c = 0; c < 8; ++c) {
        now[i].push_back(T[i] * links_[i].bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      }
    }
    if (k > 0) {
      const double dt = fine.times[k] - fine.times[k - 1];
      for (std::size_t i = 0; i < now.size(); ++i)
        for (std::size_t c = 0; c < now[i].size(); ++c) best = std::max(best, (now[i][c] - prev[i][c]).norm() / dt);
    }
    prev = std::move(now);
  }
  return best;
}

}  // namespace twin::sim
