// The cell YAML (DESIGN.md "Files"): what a run is given. Schema (paths relative to the YAML's
// folder; every key not listed here is an error naming its line):
//
//   cell: demo                        # required name
//   description: two robots, one seam # optional
//   seed: 42                          # optional, non-negative integer, default 0 (RANSAC etc.)
//   safety_margin_m: 0.05             # optional, >= 0, default 0.05
//   scans: [scans/station_1.ptx]      # optional list of scan files
//   crop: {min: [-3, -3, -0.1], max: [3, 3, 3]}   # optional axis-aligned box (m, world frame)
//   robots:                           # required, at least one
//     - name: r1
//       urdf: ../../assets/robots/kuka_kr16_2/kuka_kr16_2.urdf
//       base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}   # optional rough pose in the world
//       joint_guess_deg: {joint_a1: 0, joint_a2: -90}  # optional (prismatic joints in mm)
//   clamps:                           # optional: harness clamps the CAD lacks
//     - name: c1
//       robot: r1
//       link: link_3
//       model: ring_clamp_50          # a name (assets/clamps/<model>.yaml) or a path (.yaml)
//       pose: {xyz: [0.1, 0, 0.05], rpy_deg: [0, 90, 0]}  # in the link frame
//   programs:                         # optional
//     - name: p1
//       file: programs/p1.yaml        # .yaml/.yml (program.h) or .csv (trajectory_csv.h)
//       robot: r1                     # optional when the cell has exactly one robot
//   stages:                           # optional parameters per stage name
//     fit: {max_iterations: 50}
//     segmentation: {link_distance: 0.03}
//   environment: ...                  # extension sections (cellExtensionSections()): kept as
//                                     # ConfigNode data for the stages that read them (synth)
//
// Poses: xyz in metres, rpy_deg in degrees in URDF's fixed-axis order; inside, Eigen::Isometry3d.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twin/core/config_node.h"
#include "twin/core/joint_values.h"
#include "twin/core/robot_model.h"

namespace twin {

// The parameters of one stage, `stages: <name>: {key: value}`: scalars or lists of scalars, each
// with its line. Stages read them with defaults and call checkKnownKeys so that a misspelt
// parameter is an error naming the line, not a silently ignored setting.
class StageParams {
 public:
  StageParams() = default;
  // `node`: the stage's map (null for "no parameters"). Throws unless it is a map of scalars or
  // lists of scalars.
  StageParams(std::string stage, const ConfigNode& node);

  const std::string& stage() const { return stage_; }
  bool empty() const { return node_.entries.empty(); }
  long keyLine() const { return node_.key_line; }  // line of `<stage>:` in the file
  bool has(std::string_view key) const;
  // Line of the key's value (0 when absent).
  long line(std::string_view key) const;
  // Raw access for values that are lists or need their own checks; nullptr when absent.
  const ConfigNode* find(std::string_view key) const;
  // The whole map, e.g. to copy the parameters into another cell file.
  const ConfigNode& node() const { return node_; }

  double getDouble(std::string_view key, double fallback) const;
  std::int64_t getInt(std::string_view key, std::int64_t fallback) const;
  bool getBool(std::string_view key, bool fallback) const;
  std::string getString(std::string_view key, const std::string& fallback) const;
  std::vector<double> getDoubles(std::string_view key, const std::vector<double>& fallback) const;

  // Throws InputError at the first key not in `known`, listing the known ones.
  void checkKnownKeys(std::initializer_list<std::string_view> known) const;
  // An InputError at the key's line (for range checks of the stage): "stages.fit.max_iterations".
  InputError error(std::string_view key, const std::string& expected,
                   const std::string& found) const;

 private:
  std::string stage_;
  ConfigNode node_;  // a map (empty when the stage has no parameters)
};

struct ScanInput {
  std::filesystem::path file;  // resolved
  long line = 0;
};

struct CropBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // m, world frame
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  long line = 0;
};

struct RobotConfig {
  std::string name;
  std::filesystem::path urdf;  // resolved
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // T_world_base, rough
  std::vector<JointDisplayValue> joint_guess_deg;  // empty: no guess
  bool has_joint_guess = false;
  long line = 0;       // the robot's entry
  long urdf_line = 0;  // for "cannot load" messages
};

struct ClampConfig {
  std::string name;
  std::string robot;
  std::string link;
  std::string model;                  // as written
  std::filesystem::path model_file;   // resolved when `model` is a path; empty for a name
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_link_clamp
  long line = 0;
  long link_line = 0;
  long model_line = 0;
};

struct ProgramConfig {
  enum class Format { kYaml, kCsv };
  std::string name;
  std::filesystem::path file;  // resolved
  Format format = Format::kYaml;
  std::string robot;           // always set after parsing (defaulted for a one-robot cell)
  long line = 0;
  long file_line = 0;
};

struct CellConfig {
  std::filesystem::path file;    // the YAML itself
  std::filesystem::path folder;  // paths are resolved against this
  std::string name;
  std::string description;
  std::uint64_t seed = 0;
  double safety_margin_m = 0.05;
  std::vector<ScanInput> scans;
  std::optional<CropBox> crop;
  std::vector<RobotConfig> robots;
  std::vector<ClampConfig> clamps;
  std::vector<ProgramConfig> programs;
  std::map<std::string, StageParams> stages;
  long stages_line = 0;
  // Extension sections by name (see cellExtensionSections()), kept for the stages that read them.
  std::map<std::string, ConfigNode> extensions;

  int robotIndex(const std::string& name) const;  // -1 if absent
  // The stage's parameters, empty if the YAML gives none.
  StageParams stage(const std::string& name) const;
  const ConfigNode* extension(const std::string& name) const;  // nullptr if absent
  // Throws InputError at the first stage under `stages:` whose name is not in `known`.
  void checkKnownStages(std::initializer_list<std::string_view> known) const;
};

// Top-level sections the cell keeps as data for later stages (the virtual scanner's environment
// objects, harnesses, scanner stations, noise and truth state). Any other unknown top-level key is
// an error.
const std::vector<std::string>& cellExtensionSections();

// Throws InputError(file, "line N", field, ...) for malformed YAML, unknown keys, duplicate keys,
// missing required fields, wrong types, NaN or infinite numbers, empty names, duplicate robot,
// clamp or program names, a clamp or program on an unknown robot, a program without `robot:` in a
// cell with several robots, an unknown program file extension, and a crop box with min >= max.
CellConfig parseCellConfig(const std::string& yaml_text, const std::filesystem::path& file);
CellConfig loadCellConfig(const std::filesystem::path& file);

// Checks the cell against the loaded robots (`robots[i]` is the model of `cell.robots[i]`): a
// clamp's link must exist on its robot, the joint guess must name actuated joints within their
// limits. InputError names the cell file and the YAML line.
void validateCellAgainstRobots(const CellConfig& cell, const std::vector<RobotModel>& robots);

// The joint guess of `cell.robots[index]` as a q vector (joints it does not name: 0 clamped into
// the limits), or nullopt when the cell gives none. Validates like validateCellAgainstRobots.
std::optional<Eigen::VectorXd> jointGuess(const CellConfig& cell, std::size_t index,
                                          const RobotModel& robot);

}  // namespace twin
