// `twin synth` of a before/after cell (a stereo depth camera over an assembly board, sim/synth_config.h):
// every station is captured before and after the cables are laid, the stations of each pass merged
// into one cloud (docs/files.md: before.ply, after.ply, truth/cables.json, truth/state.json).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "sim/cell_scene.h"
#include "sim/synth_config.h"
#include "twin/core/cell_config.h"
#include "twin/core/robot_model.h"

namespace twin::app {

struct BoardSynthSummary {
  std::int64_t before_points = 0;
  std::int64_t after_points = 0;
  std::size_t stations = 0;
  std::size_t cables = 0;
};

// Writes into `dir` (the staging folder). `scene` holds what both passes see (robots, environment);
// the cables and their connectors are added for the after pass. Throws InputError (cell file and
// line) for cables that cannot be laid and stations that see nothing.
BoardSynthSummary synthBoard(const CellConfig& cell, const std::vector<RobotModel>& robots,
                             const sim::SynthConfig& synth, const sim::CellScene& scene, std::uint64_t seed,
                             const std::filesystem::path& dir, bool quiet);

}  // namespace twin::app
