#include "reconstruction/internal/chain_model.h"

#include <cmath>
#include <limits>

#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin::fit {

ChainGroups chainGroups(const RobotModel& robot) {
  ChainGroups out;
  out.groups.assign(std::size_t(robot.dof()) + 1, {});
  out.link_group.assign(robot.links.size(), 0);
  // Joints are topological (parents first), so a link's parent group is known when it is reached.
  out.groups[0].push_back(robot.root_link);
  out.link_group[std::size_t(robot.root_link)] = 0;
  for (const Joint& j : robot.joints) {
    int group = out.link_group[std::size_t(j.parent_link)];
    if (j.moves()) {
      const int source = j.mimic ? robot.joints[std::size_t(j.mimic->joint)].q_index : j.q_index;
      group = 1 + source;
    }
    out.link_group[std::size_t(j.child_link)] = group;
    out.groups[std::size_t(group)].push_back(j.child_link);
  }
  return out;
}

PosedChain poseChain(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                     const Eigen::VectorXd& q) {
  PosedChain c;
  c.T_world_links = forwardKinematics(robot, T_world_base, q);
  c.motions.assign(robot.links.size(), {});
  for (const Joint& j : robot.joints) {
    std::vector<JointMotion> m = c.motions[std::size_t(j.parent_link)];
    if (j.moves()) {
      // The joint frame is the child frame (robot_model.h), so its axis and origin in the world are
      // those of the child link's pose.
      const Eigen::Isometry3d& T = c.T_world_links[std::size_t(j.child_link)];
      JointMotion jm;
      jm.q_index = j.mimic ? robot.joints[std::size_t(j.mimic->joint)].q_index : j.q_index;
      jm.multiplier = j.mimic ? j.mimic->multiplier : 1.0;
      jm.revolute = j.type != JointType::kPrismatic;
      jm.axis_world = T.linear() * j.axis;
      jm.origin_world = T.translation();
      m.push_back(jm);
    }
    c.motions[std::size_t(j.child_link)] = std::move(m);
  }
  return c;
}

void addNormalRow(const PosedChain& chain, int link, const Eigen::Vector3d& x, const Eigen::Vector3d& n,
                  Eigen::Ref<Eigen::RowVectorXd> row) {
  row.head<3>() += n.transpose();
  row.segment<3>(3) += x.cross(n).transpose();  // n . (phi x x) = phi . (x x n)
  for (const JointMotion& m : chain.motions[std::size_t(link)]) {
    const double d = m.revolute ? m.axis_world.dot((x - m.origin_world).cross(n)) : m.axis_world.dot(n);
    row[6 + m.q_index] += m.multiplier * d;
  }
}

void addMotionNorms(const PosedChain& chain, int link, const Eigen::Vector3d& x, double weight,
                    Eigen::Ref<Eigen::VectorXd> norms) {
  for (const JointMotion& m : chain.motions[std::size_t(link)]) {
    const Eigen::Vector3d v =
        m.multiplier * (m.revolute ? Eigen::Vector3d(m.axis_world.cross(x - m.origin_world)) : m.axis_world);
    norms[m.q_index] += weight * v.squaredNorm();
  }
}

Eigen::Isometry3d applyBaseTwist(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& delta) {
  const Eigen::Vector3d rho = delta.head<3>(), phi = delta.tail<3>();
  const double angle = phi.norm();
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  if (angle > 0.0) D.linear() = Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
  D.translation() = rho;
  Eigen::Isometry3d out = D * T;
  // Re-orthonormalize so that thousands of updates do not drift off SO(3).
  const Eigen::Quaterniond r(out.linear());
  out.linear() = r.normalized().toRotationMatrix();
  return out;
}

void clampToLimits(const RobotModel& robot, Eigen::VectorXd& q) {
  if (q.size() != robot.dof()) throw InternalError("clampToLimits: q.size() != dof");
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joints[std::size_t(robot.actuated_joints[std::size_t(i)])];
    if (j.type == JointType::kContinuous) {
      q[i] = std::remainder(q[i], 2.0 * M_PI);
      continue;
    }
    q[i] = std::min(std::max(q[i], j.limits.lower), j.limits.upper);
  }
}

void nearestTurns(const RobotModel& robot, const Eigen::VectorXd& reference, Eigen::VectorXd& q) {
  if (q.size() != robot.dof() || reference.size() != robot.dof()) throw InternalError("nearestTurns: sizes != dof");
  const double turn = 2.0 * M_PI;
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joints[std::size_t(robot.actuated_joints[std::size_t(i)])];
    if (j.type == JointType::kPrismatic) continue;
    double lo = j.limits.lower, hi = j.limits.upper;
    if (j.type == JointType::kContinuous || !std::isfinite(lo) || !std::isfinite(hi)) {
      lo = -std::numeric_limits<double>::infinity();
      hi = std::numeric_limits<double>::infinity();
    }
    const double nearest = reference[i] + std::remainder(q[i] - reference[i], turn);
    // q itself (inside the limits) or a nearer one of its turns that is inside them too.
    double best = q[i];
    for (const double c : {nearest, nearest - turn, nearest + turn})
      if (c >= lo && c <= hi && std::abs(c - reference[i]) < std::abs(best - reference[i])) best = c;
    q[i] = best;
  }
}

}  // namespace twin::fit
