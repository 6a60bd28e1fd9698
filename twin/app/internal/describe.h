// What `twin info` says about each kind of input, as JSON documents (nlohmann, internal to the app).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "twin/core/robot_model.h"

namespace twin::app {

struct DescribeOptions {
  bool quiet = false;  // no progress bars
  std::vector<std::filesystem::path> package_roots;
};

// Streams the whole file: points, scans with grid sizes and poses, bounds, fields, counts.
nlohmann::ordered_json describeScan(const std::filesystem::path& file, const DescribeOptions& options);
// Links (meshes with triangle counts and bounds), joints with limits, tool frame at zero joints.
nlohmann::ordered_json describeRobot(const RobotModel& robot);
// A program (YAML or CSV) on `robot`: joints, steps, duration, samples at `dt`.
nlohmann::ordered_json describeProgram(const std::filesystem::path& file, const RobotModel& robot, double dt);
// A cell: everything above for its scans, robots and programs, plus clamps and stages.
nlohmann::ordered_json describeCell(const std::filesystem::path& file, const DescribeOptions& options, double dt);

// An indented "key: value" rendering for people.
std::string renderText(const nlohmann::ordered_json& doc);

}  // namespace twin::app
