// The articulated fit as a pipeline stage: every robot of a cell fitted to the cell's scans, its
// parameters from `stages: fit:` of the cell YAML, and fit.json (docs/files.md). `twin fit` runs it
// alone; `twin segment` and `twin build` run it when the run folder has no fit.json yet.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "reconstruction/articulated_fit.h"
#include "twin/core/cell_config.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin::app {

struct FitStageParams {
  ArticulatedFitParams fit;
  double link_distance_m = 0.03;  // link-point removal (Sec. 3: 3 cm)
};

// Reads `stages: fit:` (unknown keys and out-of-range values are InputErrors at their line).
FitStageParams readFitStageParams(const CellConfig& cell);

struct FitStageResult {
  std::vector<ArticulatedFitResult> robots;  // cell order
  bool allConverged() const;
};

// Fits every robot from its rough pose (and joint guess). A robot with no scan near its rough pose
// is an InputError of the cell at the robot's line. Prints one line per robot unless quiet, and
// one line per robot that did not converge on stderr always.
FitStageResult runFitStage(const CellConfig& cell, const std::vector<RobotModel>& robots, const PointCloud& scan,
                           const FitStageParams& params, bool quiet);

// fit.json of docs/files.md (plus diagnostics: rpy, std, observability, coarse statistics).
std::string fitJson(const CellConfig& cell, const std::vector<RobotModel>& robots, const FitStageResult& result);

// The world-frame posed link surfaces of every fitted robot, for link-point removal.
PointCloud harnessCandidates(const PointCloud& scan, const std::vector<RobotModel>& robots,
                             const FitStageResult& result, double link_distance_m, std::size_t* link_points);

}  // namespace twin::app
