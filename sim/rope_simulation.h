// Rope physics for dynamic harnesses: the slack parts of a dress pack between two clamps (paper
// "harness reconstruction from TLS", section 4.3; its conclusion models them as deformable linear
// objects with fixed constraints at the clamps). Bullet soft bodies in double precision behind this
// header (LIBRARY_NOTES, "Bullet soft-body ropes").
//
// Two users:
//  - the virtual scanner's cell generator needs the equilibrium shape of a harness of given length
//    and radius, pinned at two clamps with the clamps' tangents, hanging under gravity and draped
//    over the robot links and fixtures at the scan pose: drapeRope() or RopeWorld::settle();
//  - the simulation of programs moves the links (kinematic colliders) step by step and the ropes,
//    whose ends are anchored at clamps on the links, follow: setColliderPose() + step().
//
// Model. A rope of length L is max(8, ceil(L / segment_length_m)) links of equal rest length l
// between nodes, inextensible through Bullet's position solver (many iterations, stretch well under 1 %),
// with bending stiffness EI from an implicit discrete-rod force (sim/internal/rope_bending.h).
// A clamp pins the end node and, with a tangent, the next node at l along the tangent, so the rope
// leaves the clamp in the clamp's direction. Ends on a collider follow its pose exactly (the pinned
// nodes are moved kinematically each step, not through Bullet's soft anchors, which lag (kAHR) and
// give NaN on pinned nodes). Colliders are closed meshes split into convex pieces
// (sim/convex_pieces.h) because Bullet's soft contact only sees convex shapes properly; contact is
// at the rope radius (Bullet's soft margin = radius - collider margin, the convex pieces keep a
// 1 mm margin), so the rope surface touches the collider. Sparse signed-distance voxels of 4 mm
// (Bullet's default is 0.25 m); a node that a plane bound proves too far from a piece skips
// Bullet's field (sim/internal/rope_contact_filter.h: same contacts, a fraction of the cost).
// Contacts are node-based: a sharp edge can sit between two nodes up to r - sqrt(r^2 - l^2/4)
// inside the rope surface (3.8 mm for r = 15 mm, l = 20 mm).
// Not modelled: rope-rope and self contact (Bullet needs clusters for them), twist, a free rope end.
//
// Deterministic: single-threaded Bullet, fixed internal step, no clocks in the physics; the same
// calls give identical node positions. A RopeWorld is not thread-safe: one world per thread.
// The initial centerline (catenary or given) should not pass through colliders: nodes that start
// inside a convex piece are pushed out to its nearest face, which may be the wrong side.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sim/convex_pieces.h"
#include "twin/core/mesh.h"

namespace twin::sim {

struct RopeParams {
  double length_m = 1.0;
  double radius_m = 0.015;
  double mass_per_m = 0.8;        // kg/m
  double segment_length_m = 0.02;  // longest link; the rope gets max(8, ceil(L / this)) links
  // EI in N m^2; 0 = perfectly flexible (a catenary). Dress packs of 15-50 mm are of order
  // 0.1-2 N m^2; the default gives a bending length sqrt(EI / (mu g)) of 0.2 m.
  double bending_stiffness_Nm2 = 0.3;
  double friction = 0.4;       // Coulomb coefficient against colliders (Bullet kDF)
  double damping_per_s = 1.0;  // velocity decay rate of free motion (air drag, internal friction)
  // Nodes within this arc length of either end ignore contact (a clamp may hold the rope closer to
  // its link than the rope radius).
  double contact_free_end_m = 0.0;
  std::string name;    // in messages ("rope N" if empty)
  std::string source;  // the file it came from (cell YAML), in InputError
};

struct RopeEnd {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // clamp point, world frame when the rope is added
  // Unit direction in which the rope leaves the clamp (into the rope); zero = a hinge that holds
  // only the point.
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
  int collider = -1;  // the end moves with this collider; -1 = fixed in the world
};

struct Collider {
  Mesh mesh;  // in the body frame, closed, outward CCW
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  bool kinematic = false;  // true: moved with setColliderPose; false: static
  std::string name;
};

struct RopeWorldParams {
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // Z-up world (Bullet's soft default is -Y)
  double time_step_s = 0.001;  // internal step; step(dt) splits dt into equal steps not longer
  int solver_iterations = 80;  // Bullet position iterations per step (its default 1 stretches ropes)
  double sdf_voxel_m = 0.004;  // sparse SDF voxel (Bullet's default 0.25 m)
  double collider_margin_m = 0.001;  // convex-piece margin (Bullet's default 4 cm)
  // Skip Bullet's signed-distance field for nodes provably out of a piece's reach (identical
  // results; false = Bullet's own handler for every node, the peer of rope_program_bench).
  bool contact_filter = true;
  ConvexPiecesParams pieces;
};

// A rope node touching a collider (RopeWorld::ropeContacts).
struct NodeContact {
  int node = -1;
  int collider = -1;
  double clearance_m = 0.0;  // rope surface to the collider's nearest convex piece; < 0 = penetration
};

struct SettleParams {
  double max_time_s = 20.0;  // simulated
  // Converged when no node moved faster than this, averaged over one window (a per-step speed
  // would see the contact jitter of g * dt).
  double speed_tolerance_m_per_s = 0.002;
  double window_s = 0.1;
  double damping_per_s = 6.0;  // heavier damping while settling: only the equilibrium counts
};

struct RopeStatus {
  int nodes = 0;
  double rest_length_m = 0.0;
  double length_m = 0.0;        // of the node polyline
  double stretch = 0.0;         // length / rest length - 1
  double max_link_strain = 0.0;  // largest |link / rest - 1|
  // Rope surface to the nearest convex piece (the hull, without its margin); negative = penetration.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  int clearance_node = -1;
  int clearance_collider = -1;
  double max_end_error_m = 0.0;  // pinned nodes from their clamp targets
  bool finite = true;
};

struct SettleResult {
  bool converged = false;
  double time_s = 0.0;  // simulated
  long steps = 0;
  double max_node_speed_m_per_s = 0.0;  // over the last window
  double max_stretch = 0.0;         // largest |stretch| over the ropes
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double seconds = 0.0;  // wall time (diagnostic only)
  std::vector<RopeStatus> ropes;
};

class RopeWorld {
 public:
  explicit RopeWorld(const RopeWorldParams& params = {});
  ~RopeWorld();
  RopeWorld(RopeWorld&&) noexcept;
  RopeWorld& operator=(RopeWorld&&) noexcept;
  RopeWorld(const RopeWorld&) = delete;
  RopeWorld& operator=(const RopeWorld&) = delete;

  // Decomposes the mesh into convex pieces (unless they are given); returns the collider index.
  // Throws InputError for an empty mesh (and no pieces), non-finite vertices, bad triangle indices
  // or a non-finite pose.
  int addCollider(const Collider& collider);
  // The same with the convex pieces given (body frame, e.g. the hulls of convexPieces(mesh)
  // computed once per robot link and reused for every rope); collider.mesh is not used then.
  int addCollider(const Collider& collider, const std::vector<Mesh>& convex_pieces);

  // Adds a rope between two clamps; returns its index. The nodes start on `initial_centerline`
  // (resampled by arc length; it should have about the rope's length and run from a to b), or, if
  // empty, on the catenary of the rope's length between the clamps (after the tangent links).
  // Throws InputError for a non-positive or non-finite length, radius, mass or segment length,
  // non-finite points or tangents, an unknown collider, or a length not longer than the distance
  // between the clamp points (or too short to leave both clamps along their tangents).
  int addRope(const RopeParams& params, const RopeEnd& a, const RopeEnd& b,
              const std::vector<Eigen::Vector3d>& initial_centerline = {});

  // The pose a kinematic collider reaches at the end of the next step(); during that step it moves
  // there linearly (translation) and by slerp (rotation), and the rope ends on it follow.
  void setColliderPose(int collider, const Eigen::Isometry3d& T_world_body);
  Eigen::Isometry3d colliderPose(int collider) const;

  // Advances the simulation by dt seconds (> 0) in internal steps of at most time_step_s.
  void step(double dt);
  // Steps until the ropes are at rest (SettleParams) with the colliders held where they are
  // (a pending setColliderPose is reached in the first internal step).
  SettleResult settle(const SettleParams& params = {});

  std::vector<Eigen::Vector3d> ropeNodes(int rope) const;
  // Where the clamp of end 0 (a) or 1 (b) is now.
  Eigen::Vector3d clampPoint(int rope, int end) const;
  RopeStatus ropeStatus(int rope) const;
  // The free nodes (not pinned, not in the contact-free ends) whose surface is within tolerance_m
  // of a collider, each with its nearest collider, in node order (same GJK distance as ropeStatus).
  std::vector<NodeContact> ropeContacts(int rope, double tolerance_m) const;
  double ropeRestLinkLength(int rope) const;  // rest length of one link (all links are equal)
  const std::string& colliderName(int collider) const;
  double time() const;
  int colliderCount() const;
  int colliderPieceCount(int collider) const;
  int ropeCount() const;
  const RopeWorldParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DrapeResult {
  std::vector<Eigen::Vector3d> centerline;  // the settled nodes, from a to b
  SettleResult settle;
};

// The equilibrium shape of one rope among static colliders (the cell generator's question). The
// rope starts on `initial_centerline` (or the catenary), which must not pass through a collider.
DrapeResult drapeRope(const RopeParams& rope, const RopeEnd& a, const RopeEnd& b,
                      const std::vector<Collider>& colliders, const RopeWorldParams& world = {},
                      const SettleParams& settle = {},
                      const std::vector<Eigen::Vector3d>& initial_centerline = {});

}  // namespace twin::sim
