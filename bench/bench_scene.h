// The scene the benchmarks run on: the demo cell (scenarios/demo/cell.yaml) at its scan pose -
// robot links, clamps and environment - without its harnesses (draping ropes is not what a ray
// or distance benchmark measures).
#pragma once

#include <vector>

#include "sim/cell_scene.h"
#include "sim/synth_config.h"
#include "twin/core/cell_config.h"
#include "twin/core/clamp_model.h"
#include "twin/core/robot_loader.h"

namespace twin::bench {

inline std::vector<sim::ScanSurface> makeCellScene() {
  const CellConfig cell = loadCellConfig(TWIN_SOURCE_DIR "/scenarios/demo/cell.yaml");
  std::vector<RobotModel> robots;
  for (const auto& r : cell.robots) robots.push_back(loadRobotModel(r.urdf));
  std::vector<ClampModel> clamps;
  for (const auto& c : cell.clamps) clamps.push_back(loadClampModel(c.model, defaultClampRoots()));
  sim::SynthConfig synth = sim::readSynthConfig(cell);
  synth.harnesses.clear();
  return sim::buildCellScene(cell, synth, robots, clamps, cell.seed).surfaces;
}

}  // namespace twin::bench
