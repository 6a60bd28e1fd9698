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
  int stiffness_evaluations = 10;
  double length_uncertainty = 0.02;  // fraction of the scanned length either way
  int length_evaluations = 6;        // 0: keep the scanned length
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
