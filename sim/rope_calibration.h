// Sim-to-scan validation and calibration of dynamic harnesses. Each rope is settled at the scan
// pose (robot links and environment boxes as colliders, clamps pinned with their tangents,
// starting on the scanned centerline) and its nodes are compared with the scanned centerline:
// the distance of each node to the centerline polyline over the harness radius, mean and max.
//
// Calibration (a deterministic coordinate search, no randomness): the bending stiffness EI is
// the free material parameter, found by golden-section search on log10(EI) over
// [min_stiffness, max_stiffness] (stiffness_evaluations settles); then the rest length by
// golden-section search within length_uncertainty of the scanned length (length_evaluations
// settles); the objective is the mean distance over radius. The starting material is evaluated
// too and kept when nothing beats it. Each rope is calibrated alone (ropes do not touch in the
// model).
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
// the tree rests on the static pack) and bridged nearly straight. Widening length_uncertainty to
// 6 % changes nothing: the score is taken against those bridges too and prefers the short rope.

#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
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
  // Golden-section steps: 6 on log10(EI) narrow three decades to a factor of 2.6 (the objective
  // is flat there: a factor of 2 in EI moves a dress pack by a fraction of its radius), 4 on the
  // rest length narrow +-2 % to +-0.6 %. 11 settles per harness with the initial one (was 17).
  int stiffness_evaluations = 6;
  double length_uncertainty = 0.02;  // fraction of the scanned length either way
  int length_evaluations = 4;        // 0: keep the scanned length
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
SimToScan compareWithScan(const RobotModel& robot, const RobotColliders& colliders,
                          const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q_scan,
                          const RopeSpec& spec, const std::vector<EnvironmentBox>& environment,
                          const RopeCalibrationParams& params = {});

RopeCalibrationResult calibrateRope(const RobotModel& robot, const RobotColliders& colliders,
                                    const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q_scan,
                                    const RopeSpec& spec, const std::vector<EnvironmentBox>& environment,
                                    const RopeCalibrationParams& params = {});

// Distance from p to a polyline (exact, brute force over its segments).
double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& polyline);

}  // namespace twin::sim
