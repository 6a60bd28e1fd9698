// What `twin synth` writes besides the scans: truth/state.json, truth/harness.json, truth meshes and
// the cell.yaml for `twin build` (docs/files.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/cell_scene.h"
#include "sim/synth_config.h"
#include "twin/core/cell_config.h"
#include "twin/core/robot_model.h"

namespace twin::app {

std::string truthStateJson(const CellConfig& cell, const std::vector<RobotModel>& robots,
                           const sim::CellScene& scene, std::uint64_t seed);
// Also writes truth/meshes/<harness>.stl (`folder` is the output folder being built).
std::string truthHarnessJson(const sim::CellScene& scene, const std::filesystem::path& folder);
// The cell a user would hand to `twin build`: scans, robots with their rough poses, clamps,
// programs and stages of the input cell; paths relative to `final_folder`.
std::string synthCellYaml(const CellConfig& cell, const std::vector<std::string>& scan_files,
                          const std::filesystem::path& final_folder);

}  // namespace twin::app
