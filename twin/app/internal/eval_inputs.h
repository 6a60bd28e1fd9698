// What `twin eval` reads (docs/files.md): robot states from fit.json and truth/state.json, harnesses
// from twin.json and truth/harness.json. Each reader checks the keys eval relies on and throws
// InputError naming the file and the JSON path (robots[0].joints.joint_a3).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reconstruction/accuracy_metrics.h"

namespace twin::app {

struct JointRecord {
  std::string name;
  double value = 0.0;    // rad for angular joints ("rad"), m for prismatic ones ("m")
  bool angular = true;
  std::string where;     // robots[0].joints.joint_a3
};

struct RobotRecord {
  std::string name;
  std::string where;  // robots[0]
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::vector<JointRecord> joints;               // in file order
  std::vector<std::string> unobservable_joints;
  std::optional<double> time_s;                  // fit.json only
};

enum class StateFile { kTruth, kFit };

// state.json (truth) or fit.json: {"robots": [{"name", "T_world_base", "joints",
// "unobservable_joints", ("time_s" in fit.json)}, ...]}. Robot names must be unique; every joint is
// {"rad": x, ...} or {"m": x, ...}.
std::vector<RobotRecord> readRobotStates(const std::filesystem::path& file, StateFile kind);

struct HarnessRecord {
  std::int64_t id = 0;
  std::string name;  // truth only ("" in twin.json)
  std::string kind;  // "static" or "dynamic"
  bool branched = false;
  std::vector<CenterlineBranch> branches;
  std::size_t ends = 0;
  std::size_t junctions = 0;
  std::optional<std::filesystem::path> mesh;  // resolved against the JSON file's folder
  std::string where;                          // harnesses[2]
};

struct HarnessFile {
  std::optional<std::vector<HarnessRecord>> harnesses;  // absent: the stage did not run
  std::vector<std::pair<std::string, double>> timing_s; // twin.json only, in file order
};

enum class HarnessSource { kTruth, kTwin };

// truth/harness.json or OUT/twin.json. Ids must be unique; every branch has as many radii (> 0) as
// centerline samples (at least one); kind is "static" or "dynamic".
HarnessFile readHarnessFile(const std::filesystem::path& file, HarnessSource source);

}  // namespace twin::app
