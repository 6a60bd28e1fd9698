// Harness segmentation as a pipeline stage (harness-reconstruction-from-tls, Sec. 4;
// reconstruction/harness_segmentation.h): the robot states from fit.json, the clamps of the cell
// and of the URDFs, the stage's parameters from `stages: segmentation:`, and the two files it
// writes (docs/files.md): segmentation.ply and segments.json. `twin segment` runs it; `twin build`
// calls the same functions.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "reconstruction/harness_segmentation.h"
#include "twin/core/cell_config.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin::app {

// The states of fit.json (readRobotStates) matched to the cell's robots by name. Every cell robot
// needs an entry with every actuated joint of its model; InputError naming fit.json and the JSON
// path otherwise. `robots[i]` is the model of cell.robots[i] and must outlive the result.
std::vector<PosedRobot> posedRobotsFromFit(const std::filesystem::path& fit_json, const CellConfig& cell,
                                           const std::vector<RobotModel>& robots);

// The cell's `clamps:` (models looked up beside the cell, then in the default clamp folders) and
// the clamp links of every URDF (harness_clamps.h naming rule) not declared in the cell by name.
std::vector<HarnessClamp> cellClamps(const CellConfig& cell, const std::vector<RobotModel>& robots);

// `stages: segmentation:` of the cell (InputError at the key's line for a bad one).
SegmentationParams readSegmentationParams(const CellConfig& cell);

// segmentation.ply: the scan points (positions, scan/row/col and grids) with label and instance.
PointCloud segmentationCloud(const PointCloud& scan, const SegmentationResult& result);

// segments.json: every segment (id, kind, points, parent robot and link of a static one; the
// clamps, their links and unknown_ends of a dynamic one), the clamps, the joint planes and the
// derived thresholds. No timings: the same input gives the same bytes.
std::string segmentsJson(const CellConfig& cell, const std::vector<RobotModel>& robots,
                         const std::vector<HarnessClamp>& clamps, const SegmentationResult& result);

}  // namespace twin::app
