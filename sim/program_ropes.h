// Ropes along a robot program: the dynamic harnesses of a twin (RopeSpec) as Bullet ropes
// (sim/rope_simulation.h) pinned at clamps on the robot's links, the links following a joint
// trajectory q(t) through forward kinematics, the scanned environment as static boxes.
//
// Worlds. Ropes do not collide with each other (LIBRARY_NOTES: that needs clusters), so each rope
// runs in a world of its own, the ropes in parallel, and the step rule below sees the links near
// that rope alone; the result lists them in spec order.
//
// Sequence. The world is built at the scan pose q_scan with the ropes on their scanned
// centerlines and settled there (the scanned routing around the links is kept); the robot then
// moves from q_scan to q(t0) (smoothstep in joint space, transition_s) and settles again; then the
// program runs and the ropes are reported at the report times (program time; the transition is
// not reported).
//
// Poses. Every internal step ends on the exact forward-kinematics pose of q at its end time, and
// RopeWorld moves the colliders linearly/by slerp within the step, so no step sees a jump
// larger than one step of motion. Step rule: with v the largest link surface speed of the
// program (RobotColliders::maxSurfaceSpeed) and r the thinnest rope's radius,
//     h = min(max_time_step_s, motion_per_step_over_radius * r / v),
// so a link surface moves at most half a rope radius per step; together with the node spacing
//     l = min(max_segment_length_m, segment_over_radius * r)   (1.5 r < 2 r)
// a link of any thickness, even one thinner than l, lies within contact distance r of some node
// before it can pass between two nodes or jump over one (Bullet's soft contact is per node and
// not continuous; LIBRARY_NOTES). The transition uses h. Along the program the rule is applied
// per report interval and locally: the interval is cut into n equal steps <= max_time_step_s such
// that no link whose swept box comes near a rope moves any of its piece-bound corners by more
// than motion_per_step_over_radius x r between step ends (forward kinematics at every step end);
// links far from every rope do not shorten the steps (result: min/max_step_used_s).
//
// Failure. After every step each rope is checked: non-finite nodes, a link longer than
// (1 + explode_link_strain) rest length, or a node faster than explode_speed_m_per_s is an
// InputError naming the rope and the step (and its time), never a silently wrong answer.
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
#include "twin/core/trajectory.h"

namespace twin::sim {

struct ProgramRopesParams {
  double report_rate_hz = 50.0;        // used when report_times_s is empty
  std::vector<double> report_times_s;  // program time (s, >= 0, any order; sorted, duplicates merged)
  double max_time_step_s = 0.002;      // fixed upper bound of the internal step
  double motion_per_step_over_radius = 0.5;
  double min_time_step_s = 1e-5;       // a faster program is refused rather than run for ever
  int solver_iterations = 40;          // Bullet position iterations per step
  double sdf_voxel_m = 0.004;          // Bullet's sparse signed-distance voxel (contact accuracy vs cost)
  bool contact_filter = true;          // RopeWorldParams::contact_filter
  double max_segment_length_m = 0.02;
  double segment_over_radius = 1.5;
  double contact_free_end_m = 0.03;    // nodes this close (arc length) to a clamp ignore contact
  double contact_tolerance_m = 0.002;  // a node is in contact when its surface is this close
  // Bend radius limit: bend_radius_limit_m when > 0, else bend_radius_limit_diameters x the
  // harness diameter (the common dress-pack rule: 10 x diameter).
  double bend_radius_limit_m = 0.0;
  double bend_radius_limit_diameters = 10.0;
  double explode_link_strain = 0.5;
  double explode_speed_m_per_s = 100.0;
  double transition_s = 2.0;           // scan pose -> program start
  bool settle_at_scan = true;
  SettleParams settle{5.0, 0.005, 0.1, 6.0};
  RobotCollidersParams colliders;      // used when no RobotColliders are passed in
};

struct RopeContactRecord {
  double time_s = 0.0;
  int node = -1;          // the closest node of this contact
  int nodes = 0;          // nodes within contact tolerance of this collider at this time
  double clearance_m = 0.0;
  std::string with;       // link name or "environment"
};

struct RopeTrack {
  int harness_id = -1;
  std::string name;
  std::vector<std::string> clamps;  // clamp a, clamp b
  int nodes = 0;
  double rest_link_length_m = 0.0;
  double radius_m = 0.0;            // used for contact (the profile's maximum)
  std::vector<double> node_radius_m;  // the profile at the nodes
  double bend_radius_limit_m = 0.0;
  std::vector<std::vector<Eigen::Vector3d>> positions;  // per report time, world frame
  std::vector<std::vector<double>> strain;              // per report time, per link
  std::vector<double> min_bend_radius_at;               // per report time
  double max_strain = 0.0;
  double max_strain_time_s = 0.0;
  int max_strain_link = -1;
  double min_bend_radius_m = 0.0;  // infinity for a straight rope
  double min_bend_radius_time_s = 0.0;
  int min_bend_radius_node = -1;
  bool bend_radius_ok = true;
  double max_end_error_m = 0.0;  // pinned nodes vs clamp targets over the report times
  std::vector<RopeContactRecord> contacts;
};

struct ProgramRopesResult {
  std::vector<double> times_s;  // report times, sorted
  double duration_s = 0.0;      // of the trajectory
  double report_rate_hz = 0.0;  // 0 when explicit times were given
  double time_step_s = 0.0;     // internal step upper bound from the rule above
  double max_link_speed_m_per_s = 0.0;
  long steps = 0;               // internal steps along the program (the most of any rope's world)
  // Step lengths used along the program: the rule applied per report interval to the links near
  // the ropes (at most time_step_s' bound when a fast link is near, up to max_time_step_s).
  double min_step_used_s = 0.0, max_step_used_s = 0.0;
  double bend_radius_limit_m = 0.0;  // the largest limit of the ropes
  SettleResult scan_settle, start_settle;  // over the ropes' worlds: converged when all did
  double seconds = 0.0;          // wall time, diagnostic only
  double program_seconds = 0.0;  // wall time of the program part
  std::vector<RopeTrack> ropes;
};

// q_scan: the pose the centerlines were scanned at (size 0: the trajectory's first sample).
// `colliders` may be null (computed from the robot with params.colliders). Throws InputError for
// bad parameters, report times, trajectories that do not match the robot, bad rope specs, and
// exploding ropes (naming rope and step).
ProgramRopesResult simulateProgramRopes(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                                        const Eigen::VectorXd& q_scan, const Trajectory& trajectory,
                                        const std::vector<RopeSpec>& ropes,
                                        const std::vector<EnvironmentBox>& environment,
                                        const ProgramRopesParams& params = {},
                                        const RobotColliders* colliders = nullptr);

// Where the ropes can be, for environmentBoxes' regions: per rope, the bounding box of its two
// clamp points at the scan pose and along the trajectory (sampled at sample_dt_s), grown by half
// the rope's length plus its largest radius (a rope pinned at both ends stays within L/2 of one
// of them) plus `margin_m`.
std::vector<Eigen::AlignedBox3d> ropeReachRegions(const RobotModel& robot, const Eigen::Isometry3d& T_world_base,
                                                  const Eigen::VectorXd& q_scan, const Trajectory& trajectory,
                                                  const std::vector<RopeSpec>& ropes, double sample_dt_s = 0.05,
                                                  double margin_m = 0.05);

// The step rule above (s); v <= 0 gives max_step.
double ropeTimeStep(double max_link_speed_m_per_s, double rope_radius_m, double max_step_s,
                    double motion_per_step_over_radius = 0.5);

}  // namespace twin::sim
