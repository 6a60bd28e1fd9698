#include "twin/core/kinematics.h"

#include <string>

#include "twin/core/error.h"

namespace twin {
namespace {

void checkJointVector(const RobotModel& robot, const Eigen::VectorXd& q, const char* caller) {
  if (q.size() != robot.dof()) {
    throw InternalError(std::string(caller) + ": q has " + std::to_string(q.size()) +
                        " entries, robot '" + robot.name + "' has " +
                        std::to_string(robot.dof()) + " dof");
  }
}

// q of a moving joint without the per-call checks of RobotModel::jointPosition (hot path).
inline double positionOf(const RobotModel& robot, const Joint& j, const Eigen::VectorXd& q) {
  if (j.mimic) return j.mimic->multiplier * q[robot.joints[j.mimic->joint].q_index] + j.mimic->offset;
  return q[j.q_index];
}

}  // namespace

std::vector<Eigen::Isometry3d> forwardKinematics(const RobotModel& robot,
                                                 const Eigen::Isometry3d& T_world_base,
                                                 const Eigen::VectorXd& q) {
  checkJointVector(robot, q, "forwardKinematics");
  if (robot.root_link < 0 || robot.root_link >= int(robot.links.size())) {
    throw InternalError("forwardKinematics: robot '" + robot.name + "' has no root link");
  }
  std::vector<Eigen::Isometry3d> T(robot.links.size(), Eigen::Isometry3d::Identity());
  T[robot.root_link] = T_world_base;
  // Joints are stored parents before children, so T[parent_link] is final when it is read.
  for (const Joint& j : robot.joints) {
    Eigen::Isometry3d T_child = T[j.parent_link] * j.T_parent_joint;
    switch (j.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        T_child.linear() =
            T_child.linear() * Eigen::AngleAxisd(positionOf(robot, j, q), j.axis).toRotationMatrix();
        break;
      case JointType::kPrismatic:
        T_child.translation() += T_child.linear() * (positionOf(robot, j, q) * j.axis);
        break;
      case JointType::kFixed:
        break;
    }
    T[j.child_link] = T_child;
  }
  return T;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> pointJacobian(
    const RobotModel& robot, const std::vector<Eigen::Isometry3d>& T_world_links,
    const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_link) {
  checkJointVector(robot, q, "pointJacobian");
  if (link < 0 || link >= int(robot.links.size()) || T_world_links.size() != robot.links.size()) {
    throw InternalError("pointJacobian: link " + std::to_string(link) + " or " +
                        std::to_string(T_world_links.size()) + " link poses do not fit robot '" +
                        robot.name + "'");
  }
  Eigen::Matrix<double, 3, Eigen::Dynamic> J =
      Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 6 + robot.dof());
  const Eigen::Vector3d p = T_world_links[link] * p_link;
  // Left world-frame twist: d p / d rho = I, d p / d phi = -[p]x (phi x p = -p x phi).
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) << 0.0, p.z(), -p.y(),  //
      -p.z(), 0.0, p.x(),                     //
      p.y(), -p.x(), 0.0;
  // Walk from the link to the root; each moving joint on the way contributes a column.
  for (int l = link; robot.links[l].parent_joint >= 0;) {
    const Joint& j = robot.joints[robot.links[l].parent_joint];
    if (j.moves()) {
      // The joint frame is the child frame: its rotation carries the axis for both joint kinds
      // (the motion about/along the axis leaves the axis itself unchanged).
      const Eigen::Isometry3d& T_joint = T_world_links[j.child_link];
      const Eigen::Vector3d axis_world = T_joint.linear() * j.axis;
      Eigen::Vector3d column = j.type == JointType::kPrismatic
                                   ? axis_world
                                   : Eigen::Vector3d(axis_world.cross(p - T_joint.translation()));
      int q_index = j.q_index;
      if (j.mimic) {
        column *= j.mimic->multiplier;
        q_index = robot.joints[j.mimic->joint].q_index;
      }
      J.col(6 + q_index) += column;
    }
    l = j.parent_link;
  }
  return J;
}

}  // namespace twin
