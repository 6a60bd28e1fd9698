// A virtual cell put together at its scan pose: robots posed by forward kinematics, clamps on their
// links, harnesses laid on links or draped between clamps (Bullet ropes), environment objects, all
// as scan surfaces with the truth they stand for. `twin synth` scans it and writes the truth.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/synth_config.h"
#include "sim/virtual_scanner.h"
#include "twin/core/cell_config.h"
#include "twin/core/clamp_model.h"
#include "twin/core/robot_model.h"

namespace twin::sim {

// Instance numbers of link points in the truth: robot_index * kLinkInstanceStride + link index.
constexpr std::int32_t kLinkInstanceStride = 1000;

struct HarnessBranchTruth {
  std::vector<Eigen::Vector3d> centerline;  // world frame
  std::vector<double> radius;
};

struct HarnessTruth {
  int id = 0;
  std::string name;
  HarnessSpec::Kind kind = HarnessSpec::Kind::kStatic;
  bool branched = false;
  std::string robot;
  std::vector<std::string> parent_links;
  std::vector<std::string> clamps;
  double length_m = 0.0;  // sum over the tree's edges
  std::vector<HarnessBranchTruth> branches;  // edges of the tree
  std::vector<Eigen::Vector3d> ends, junctions;
  Mesh mesh;  // world frame
  // Dynamic harnesses: how the rope settled.
  bool settled = true;
  double settle_time_s = 0.0;
  double stretch = 0.0;
  double max_node_speed_m_per_s = 0.0;  // over the last settle window
};

struct ClampTruth {
  std::string name;
  std::string robot;
  std::string link;
  Eigen::Isometry3d T_world_clamp = Eigen::Isometry3d::Identity();
  Mesh mesh;  // world
};

struct RobotTruth {
  std::string name;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
  std::vector<Eigen::Isometry3d> T_world_links;
};

struct CellScene {
  std::vector<RobotTruth> robots;
  std::vector<ClampTruth> clamps;
  std::vector<HarnessTruth> harnesses;
  std::vector<ScanSurface> surfaces;  // what the scanner sees
};

// `robots[i]` is the model of cell.robots[i]; `clamp_models[i]` the model of cell.clamps[i].
// Throws InputError (cell file, YAML line) for a harness shorter than the distance between its
// clamps or so long that it would lie on the floor below them, a static harness on an unknown link,
// and joint values outside the limits.
CellScene buildCellScene(const CellConfig& cell, const SynthConfig& synth,
                         const std::vector<RobotModel>& robots,
                         const std::vector<ClampModel>& clamp_models, std::uint64_t seed);

}  // namespace twin::sim
