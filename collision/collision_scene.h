// What can collide in a robot cell, posed at one instant: robot link collision meshes (BVHs, posed
// by forward kinematics), static harness pieces and clamps fixed to links, dynamic harnesses as
// chains of capsules through rope nodes given by the caller (radius per node), other robots, and
// the scanned environment (a distance field, environment_distance_field.h). An allowed-pairs table
// leaves out the pairs that touch by design: adjacent links, a harness piece and the links it is
// fixed or clamped to, clamp and harness, the first/last rope segments and their clamp links, and
// the objects fixed to the world against the environment.
//
// Distances: mesh-mesh through FCL (OBBRSS BVHs, triangle-exact); capsule-mesh, capsule-capsule
// and everything against the environment through our own exact point/segment/triangle distances
// (mesh_point_distance.h, segment_distance.h), with the distance field (fast) or the k-d tree alone
// (exact) to find the environment candidates. Overlapping meshes give clearance 0 (FCL reports no
// depth, LIBRARY_NOTES); a capsule dipping into a mesh's surface gives minus the dip (at most its
// radius); an environment point inside a closed link mesh gives a negative clearance (inside by
// ray crossings or the winding number, mesh_point_distance.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "collision/environment_distance_field.h"
#include "twin/core/mesh.h"
#include "twin/core/robot_model.h"

namespace twin {

enum class ObjectKind { kLink, kHarness, kClamp, kRope, kEnvironment };
const char* toString(ObjectKind kind);  // "link", "harness", "clamp", "rope", "environment"

struct ObjectRef {
  ObjectKind kind = ObjectKind::kLink;
  std::string name;
};

struct SceneRobot {
  std::string name;
  RobotModel model;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  // Prepended to its link names in reports; "" for the robot that runs the program, "<name>/" for
  // the others of the cell. Links named harness_* (robot_twin.urdf) are harness objects.
  std::string name_prefix;
};

// A rigid piece fixed to a link: a static harness, a clamp.
struct AttachedMesh {
  ObjectKind kind = ObjectKind::kHarness;
  std::string name;
  int robot = 0;
  std::string link;
  Eigen::Isometry3d T_link_mesh = Eigen::Isometry3d::Identity();
  Mesh mesh;
  std::vector<std::string> allowed_with;  // object names it touches by design (beside its link)
};

// A dynamic harness: capsules between consecutive nodes, each with the larger radius of its two
// nodes (conservative).
struct RopeSpec {
  std::string name;
  std::vector<double> radius_m;  // per node, >= 2 nodes
  // Objects the first / last `end_segments` capsules may touch (clamp links, clamps).
  std::vector<std::string> first_allowed, last_allowed;
  int end_segments = 1;
};

struct SceneDescription {
  std::vector<SceneRobot> robots;
  std::vector<AttachedMesh> attached;
  std::vector<RopeSpec> ropes;
  std::vector<std::pair<std::string, std::string>> allowed;  // more allowed pairs, by object name
  // Objects whose contact with the environment is by design: fixed to the world where they were
  // scanned (a robot's base on its plinth and the floor, robots that do not move in the program).
  std::vector<std::string> environment_allowed;
};

// The moving parts at one instant.
struct SceneState {
  std::vector<Eigen::VectorXd> q;                        // per robot, its actuated joints
  std::vector<std::vector<Eigen::Vector3d>> rope_nodes;  // per rope, world frame
};

struct SceneObject {
  ObjectKind kind = ObjectKind::kLink;
  std::string name;
  int robot = -1;     // links and attached pieces
  int link = -1;      // the link (index in the robot) it moves with
  int attached = -1;  // index into SceneDescription::attached
  int rope = -1;      // index into SceneDescription::ropes
};

constexpr int kEnvironmentObject = -1;

struct ObjectPair {
  int a = 0;
  int b = kEnvironmentObject;  // an object index or kEnvironmentObject
};

struct PairClearance {
  double clearance = 0.0;  // m; <= 0 in contact
  Eigen::Vector3d witness_a = Eigen::Vector3d::Zero();  // world, on a
  Eigen::Vector3d witness_b = Eigen::Vector3d::Zero();  // world, on b
  // false: the pair is farther than asked to measure exactly; `clearance` is then an estimate
  // (distance field, bounding spheres) and `lower_bound` a guaranteed lower bound.
  bool exact = true;
  double lower_bound = 0.0;
};

enum class DistanceMethod {
  kFast,   // environment through the distance field, exact candidates near the threshold
  kExact,  // environment through the k-d tree only (the --exhaustive reference)
};

// How far above the truth an estimated mesh-pair clearance may be (CollisionScene::clearance):
// estimate / (1 + this) is its lower bound.
constexpr double kEstimateRelativeError = 0.05;

struct SceneParams {
  double surface_sample_m = 0.015;  // spacing of the surface samples looked up in the distance field
  // Pitch of the grid that groups the samples into clusters, each ruled out at once when the field
  // puts its centre far enough (a large link far from the scan costs a few lookups, not thousands).
  double sample_cluster_m = 0.06;
};

// Where the robots stand when a span of motion starts (for CollisionScene::pointSpeedBound).
struct SpanStart {
  std::vector<std::vector<Eigen::Isometry3d>> T_world_link;  // per robot: forwardKinematics at the start
  double duration_s = 0.0;
  // Optional, per robot: the joints move along this signed velocity, qdot(t) = lambda(t) v with
  // 0 <= lambda <= 1 (a straight line in joint space). Then the point velocities at the start are
  // exact (the bounding sphere's centre velocity plus |omega| times its radius) and they change
  // along the line by at most 3 |v|_1 |dq|_1 (R + 1), |dq|_1 <= |v|_1 duration, R the chain's
  // reach (the second derivative of a point along q0 + s dq is at most 3 |dq|_1^2 (R + 1)).
  std::vector<Eigen::VectorXd> joint_velocity;
};

class CollisionScene {
 public:
  // `environment` may be null (no environment pairs); it must outlive the scene.
  CollisionScene(SceneDescription description, const EnvironmentDistanceField* environment,
                 const SceneParams& params = {});
  ~CollisionScene();
  CollisionScene(CollisionScene&&) noexcept;
  CollisionScene& operator=(CollisionScene&&) noexcept;
  // A copy poses independently of the original (one per worker of a parallel sampling); the FCL
  // hierarchies, which no query changes, are shared.
  CollisionScene(const CollisionScene& other);

  const SceneDescription& description() const;
  const std::vector<SceneObject>& objects() const;
  const std::vector<ObjectPair>& pairs() const;           // checked
  const std::vector<ObjectPair>& allowedPairs() const;    // left out by the table
  bool allowed(int a, int b) const;
  ObjectRef ref(int object) const;  // kEnvironmentObject -> {environment, "environment"}
  int findObject(const std::string& name) const;  // -1 if absent
  const EnvironmentDistanceField* environment() const;

  // Builds, in parallel, what the environment clearance of each rigid object needs on first
  // contact (its interior grid: which scan points are inside it, environment_penetration.cpp), so
  // that the sampling does not wait for it; otherwise built when first asked. Shared by copies.
  void prepareEnvironmentQueries() const;

  // Poses every object. Throws std::invalid_argument on a state of the wrong shape.
  void setState(const SceneState& state);
  const SceneState& state() const;

  // Clearance of pairs()[pair] in the current state. Exact when it is below `exact_below`; above,
  // it may be a lower bound (PairClearance::exact false). With `estimate`, a mesh pair above it
  // still gets a distance good to kEstimateRelativeError (FCL's traversal pruned to that relative
  // error) instead of its bounding spheres' gap: what a clearance timeline plots.
  PairClearance clearance(int pair, DistanceMethod method, double exact_below, bool estimate = false) const;

  // Upper bound on the speed of any point of `object` when every actuated joint of robot r moves
  // at most joint_speed[r][i] (rad/s or m/s) and every rope node at most rope_node_speed (m/s):
  // the sum over the joints above it of |qdot_j| times the object's reach from joint j's axis.
  // With relative_to_link >= 0 (a link of the object's robot on its chain to the root), the speed
  // in that link's frame: only the joints between the two count.
  // Without `start`, the reach is the chain's length from joint j (any configuration). With it,
  // the bound holds over a span of start->duration_s from the configuration start->q: the reach
  // is the object's bounding sphere's distance from the axis at the start, grown by how far the
  // joints between them can carry it within the span (never more than the chain's length).
  double pointSpeedBound(int object, const std::vector<Eigen::VectorXd>& joint_speed, double rope_node_speed,
                         int relative_to_link = -1, const SpanStart* start = nullptr) const;
  // The nearest link both objects hang from (the robot's link index), when both move with links of
  // one robot; -1 otherwise (ropes, the environment, two robots). Their distance depends only on
  // the joints below it, so the pair closes no faster than the sum of their speeds in its frame.
  int commonLink(int a, int b) const;

  // The object's collision mesh in the world frame at the current state (empty for ropes).
  Mesh posedMesh(int object) const;
  // Rope nodes and capsule radii at the current state.
  const std::vector<Eigen::Vector3d>& ropeNodes(int rope) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twin
