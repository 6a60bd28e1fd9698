// The robot as the rest of HarnessTwin sees it: a kinematic tree of links and joints from a URDF,
// with link geometry already in the link frame (origin and scale applied). Loading is in
// robot_loader.h, kinematics in kinematics.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
const char* toString(JointType type);

struct JointLimits {
  double lower = 0.0;     // rad or m; -inf for continuous
  double upper = 0.0;     // rad or m; +inf for continuous
  double velocity = 0.0;  // rad/s or m/s (URDF <limit velocity>)
  double effort = 0.0;
  // URDF has no acceleration limit; programs scale this (rad/s^2), which the loader sets from an
  // optional <twin:acceleration value="..."/> child of the <joint> or defaults to 2 * velocity
  // per second (0 for a continuous joint without <limit velocity>).
  double acceleration = 0.0;
};

// q_this = multiplier * q_source + offset; the source is a joint index, always an actuated joint
// (the loader flattens mimic-of-mimic chains into one multiplier and offset).
struct Mimic {
  int joint = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  // Child link frame = T_parent_joint * motion(q); T_parent_joint is the URDF <origin>.
  Eigen::Isometry3d T_parent_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint (= child) frame
  JointLimits limits;
  std::optional<Mimic> mimic;
  int q_index = -1;  // position in the joint vector; -1 for fixed and mimic joints

  bool moves() const { return type != JointType::kFixed; }
  bool actuated() const { return moves() && !mimic; }
};

struct LinkGeometry {
  Mesh mesh;                         // in the link frame, metres
  std::vector<std::string> sources;  // resolved file paths, or "box", "cylinder", "sphere"
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root
  std::vector<int> child_joints;
  LinkGeometry visual;
  LinkGeometry collision;
};

struct RobotModel {
  std::string name;
  std::string source_file;
  std::vector<Link> links;
  std::vector<Joint> joints;  // parents before children (topological)
  int root_link = -1;
  std::vector<int> actuated_joints;  // joint indices in joint-vector (q) order
  // Things the loader accepted but a user should know (a limit side defaulted to 0, a continuous
  // joint without a velocity limit, ...). Each names the URDF element.
  std::vector<std::string> load_warnings;

  int dof() const { return int(actuated_joints.size()); }
  int linkIndex(const std::string& name) const;   // -1 if absent
  int jointIndex(const std::string& name) const;  // -1 if absent
  std::vector<std::string> jointNames() const;    // actuated, in q order
  // Joint positions of every moving joint (mimics resolved) from the actuated vector q; 0 for fixed
  // joints. Throws InternalError if q.size() != dof().
  double jointPosition(int joint, const Eigen::VectorXd& q) const;
  // Every moving joint, mimics included, within [lower - tolerance, upper + tolerance]; false if
  // q.size() != dof() or q holds a non-finite value.
  bool withinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  // The links a joint moves (its child and everything below it).
  std::vector<int> linksBelow(int joint) const;
};

}  // namespace twin
