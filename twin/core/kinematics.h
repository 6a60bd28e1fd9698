// Forward kinematics and Jacobians of a RobotModel. The base pose is T_world_base, the pose of the
// root link in the world (scan) frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "twin/core/robot_model.h"

namespace twin {

// T_world_link of every link, indexed like RobotModel::links.
std::vector<Eigen::Isometry3d> forwardKinematics(const RobotModel& robot,
                                                 const Eigen::Isometry3d& T_world_base,
                                                 const Eigen::VectorXd& q);

// Jacobian of the world point p_world = T_world_link * p_link with respect to
// [delta_base (6), q (dof)], 3 x (6 + dof). The base perturbation is a world-frame twist applied on
// the left, T_world_base' = Exp([rho; phi]) * T_world_base, so columns 0-2 (rho) are the identity
// and columns 3-5 (phi) are -[p_world]x. Joint columns are zero for joints that do not move `link`;
// mimic joints add multiplier * their column to their source's column.
// `T_world_links` must be forwardKinematics(robot, T_world_base, q).
Eigen::Matrix<double, 3, Eigen::Dynamic> pointJacobian(
    const RobotModel& robot, const std::vector<Eigen::Isometry3d>& T_world_links,
    const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_link);

}  // namespace twin
