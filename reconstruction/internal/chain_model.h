// What both stages of the articulated fit (coarse search, refinement) need to know about the chain:
// which links move rigidly together (a link and everything hung on it by fixed joints), which group
// each actuated joint moves first (the links "hanging on" it in Kawasaki's sequential fit), and the
// world-frame motion of a point on a link for a change of [base twist (6), q (dof)].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "twin/core/robot_model.h"

namespace twin::fit {

// groups[0]: the root group (base); groups[1 + j]: the links whose nearest moving joint above them is
// actuated joint j (q order) or a mimic of it. link_group[l]: the group of link l.
struct ChainGroups {
  std::vector<std::vector<int>> groups;
  std::vector<int> link_group;
};
ChainGroups chainGroups(const RobotModel& robot);

// The moving joints above each link, posed in the world, so that the derivative of a point on the
// link costs a few cross products (no tree walk per point).
struct JointMotion {
  int q_index = -1;          // column 6 + q_index
  double multiplier = 1.0;   // mimic multiplier (1 for an actuated joint)
  bool revolute = true;
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d origin_world = Eigen::Vector3d::Zero();
};
struct PosedChain {
  std::vector<Eigen::Isometry3d> T_world_links;
  std::vector<std::vector<JointMotion>> motions;  // per link
};
PosedChain poseChain(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                     const Eigen::VectorXd& q);

// Row of d(n . x)/d[base twist, q] for a world point x on `link` with a fixed world normal n. The
// base twist is applied on the left (kinematics.h): dx = rho + phi x x.
void addNormalRow(const PosedChain& chain, int link, const Eigen::Vector3d& x, const Eigen::Vector3d& n,
                  Eigen::Ref<Eigen::RowVectorXd> row);

// |dx/dq_j|^2 for every joint column (the full motion of x, whatever the normal): the denominator of
// the observability ratio.
void addMotionNorms(const PosedChain& chain, int link, const Eigen::Vector3d& x, double weight,
                    Eigen::Ref<Eigen::VectorXd> norms);

// T' = Exp(delta) * T for a world twist [rho; phi] (first order: x' = x + rho + phi x x).
Eigen::Isometry3d applyBaseTwist(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& delta);

// q clamped into every actuated joint's limits (continuous joints wrapped to (-pi, pi]).
void clampToLimits(const RobotModel& robot, Eigen::VectorXd& q);

// A revolute joint whose range spans more than a turn (a wrist roll of +-350 deg) poses its links
// alike at q and q +- 2 pi, so the scan cannot tell them apart; the dress pack can, wound a turn
// round the forearm. Each such angle is moved by whole turns, within its limits, to the one
// nearest reference[i] (the joint guess, or 0: robots are dressed at home, and a taught program
// that starts a turn away from the scan state would wind its harness on the way there).
void nearestTurns(const RobotModel& robot, const Eigen::VectorXd& reference, Eigen::VectorXd& q);

}  // namespace twin::fit
