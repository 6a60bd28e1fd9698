// What every pipeline command (fit, segment, build) loads from a cell YAML: the robot models and
// the scans, with errors that name the cell file and the line of the entry that led there.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "twin/core/cell_config.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin::app {

// One model per cell robot, in cell order; validated against the cell (clamp links, joint guess).
std::vector<RobotModel> loadCellRobots(const CellConfig& cell, const std::vector<std::string>& package_path);

// All scans of the cell merged into one cloud (grids kept, cropped to the cell's crop box). An
// unreadable scan is an InputError of the scan file; a cell without scans or with no point at all
// is an InputError of the cell at `scans:`.
PointCloud loadCellScans(const CellConfig& cell, bool quiet);

}  // namespace twin::app
