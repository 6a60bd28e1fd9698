// Sim-to-scan validation and calibration of dynamic harnesses. Each rope is settled at the scan
// pose (robot links and environment boxes as colliders, clamps pinned with their tangents,
// starting on the scanned centerline) and its nodes are compared with the scanned centerline:
// the distance of each node to the centerline polyline over the harness radius, mean and max.
//
// Only the nodes nearest a seen part of the centerline count (RopeSpec::interpolated): across a
// span the scan did not see, the reconstruction bridges straight, and a rope sagging below the
// bridge is not wrong.
//
// Calibration (a deterministic coordinate search, no randomness): the bending stiffness EI is
// the free material parameter, found on an even grid of log10(EI) over [min_stiffness,
// max_stiffness] refined by golden section around the best; then the rest length by
// golden-section search from -length_uncertainty to +length_uncertainty of the scanned length
// plus the bridged spans' length (they are chords of what hangs unseen); the objective is the
// mean distance over radius. The starting material is evaluated too and kept when nothing beats
// it. Each rope is calibrated alone, with the other harnesses fixed where the scan saw them
// (`resting_on`).
//
// What the sim-to-scan figure measures (demo cell and the small demo cell of the build test,
// 2026-12-12, against the synth's truth/harness.json). The synth drapes each dynamic harness with
// this same rope model (drapeRope, sim/cell_scene.cpp: trunk first, branches hung from it as
// hinges), so with the right inputs the twin's rope reproduces the scan: the elbow loop (c1-c2)
// settles 0.32-0.34 radii from the reconstructed centerline (0.27-0.32 from the truth) before
// calibration, 0.20-0.22 after. The 8-radii figures of earlier builds had two causes: (1) the
// twin simulated a branched harness's first branch only, between its first and last clamps,
// with the length of all branches (fixed: the trunk of sim/rope_trunk.h, length from the scanned
// trunk through the clamps); (2) the trunk was the longest clamp-to-clamp path, which on the
// forearm tree (trunk c3-J-c4, 16 mm; branch J-c5, 12 mm) runs c4-J-c5, out along the branch:
// that rope settled 8.9 radii from its scan (fixed: the thick path). 2026-12-22, `twin demo`: the
// forearm tree's rope c3-J-c4 settles 1.25 radii from the scan (max 3.4), the elbow loop 0.03.
// The forearm trunk as scanned is 1.543 m against the truth's 1.600: its junction is within 2 cm
// of the truth's, but the branch c3-J is 0.656 m against 0.730, 14.6 cm of it interpolated (where
// the tree rests on the static pack) and bridged nearly straight. Neither the length nor scoring
// only the seen nodes helped alone (1.25 -> 1.11 radii; at the truth's length the rope hung 3
// radii low everywhere): the synth lays the tree over the elbow loop, and alone the rope sagged
// through where the loop is. With the other harnesses as fixed tubes and the grid search on EI
// (the objective has a minimum on either side of the loop), 2026-12-22 `twin demo`: forearm 0.79
// radii (max 2.3), elbow loop 0.12 (0.03 alone: the tree it carries now holds it down a little);
// after the fit's candidate ranking changed (f6f0555, joints moved by under 0.01 deg), forearm 0.98
// (max 2.2): the forearm rope never comes to rest against the loop's tube (4-15 cm/s at the 6 s
// settle cap), so its figure moves with small changes of the scan pose.

#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "sim/environment_boxes.h"
#include "sim/robot_colliders.h"
#include "sim/rope_simulation.h"
#include "sim/rope_spec.h"
#include "twin/core/robot_model.h"

namespace twin::sim {

struct RopeCalibrationParams {
  double min_stiffness_Nm2 = 0.005;
  double max_stiffness_Nm2 = 5.0;
  // log10(EI): an even grid of stiffness_evaluations points over the range (three decades, a
  // factor of 4 apart), then stiffness_refinements golden-section steps within a grid step of
  // the best. Rest length: 4 golden-section steps narrow +-2 % to +-0.6 %. 14 settles per harness
  // with the initial one, more with interpolated spans (below).
  int stiffness_evaluations = 6;
  int stiffness_refinements = 3;  // 0: the grid alone
  double length_uncertainty = 0.02;  // fraction of the scanned length either way
  int length_evaluations = 4;        // 0: keep the scanned length
  // The rest length may exceed the scanned one by this times the length of the centerline's
  // bridged spans (RopeSpec::interpolated): the harness hangs unseen below a straight guess, up
  // to a loop twice as long as its chord.
  double hidden_length_factor = 1.0;
  double time_step_s = 0.002;
  int solver_iterations = 40;
  double max_segment_length_m = 0.02;
  double segment_over_radius = 1.5;
  double contact_free_end_m = 0.03;
  SettleParams settle{6.0, 0.004, 0.1, 6.0};
};

struct SimToScan {
  double mean_over_radius = 0.0;
  double max_over_radius = 0.0;
  int max_node = -1;
  int compared_nodes = 0;  // the nodes nearest a seen part of the centerline (all, when none is)
  bool converged = false;  // the settle
  std::vector<Eigen::Vector3d> settled;  // nodes
};

struct RopeCalibrationResult {
  int harness_id = -1;
  SimToScan initial;     // with the spec's material and length
  SimToScan calibrated;  // with the values below
  double bending_stiffness_Nm2 = 0.0;
  double rest_length_m = 0.0;
  int evaluations = 0;
};

// One settle and comparison. Throws InputError for bad specs (see simulateProgramRopes).
// `resting_on`: the other harnesses as the scan shows them (closed meshes in the world frame, e.g.
// tubeObstacle of their centerlines): a dress pack is laid over the ones before it, and a rope
// that rested on another in the scan sags through where that one is without it.
SimToScan compareWithScan(const RobotModel& robot, const RobotColliders& colliders,
                          const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q_scan,
                          const RopeSpec& spec, const std::vector<EnvironmentBox>& environment,
                          const RopeCalibrationParams& params = {}, const std::vector<Mesh>& resting_on = {});

RopeCalibrationResult calibrateRope(const RobotModel& robot, const RobotColliders& colliders,
                                    const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q_scan,
                                    const RopeSpec& spec, const std::vector<EnvironmentBox>& environment,
                                    const RopeCalibrationParams& params = {}, const std::vector<Mesh>& resting_on = {});

// Distance from p to a polyline (exact, brute force over its segments); `segment`, when given,
// receives the index of the nearest segment (its first point).
double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& polyline,
                          std::size_t* segment = nullptr);

}  // namespace twin::sim
