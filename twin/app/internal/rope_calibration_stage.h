// The last step of `twin build`: sim-to-scan validation and calibration of every dynamic
// harness (sim/rope_calibration.h), written back into twin.json as per-harness `sim_to_scan`
// {mean_over_radius, max_over_radius, bending_stiffness_Nm2, rest_length_m}. twin.json is
// rewritten atomically (read, changed, written whole).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/rope_calibration.h"

namespace twin::app {

struct RopeCalibrationStageEntry {
  long long harness_id = 0;
  sim::RopeCalibrationResult result;
};

struct RopeCalibrationStageResult {
  std::vector<RopeCalibrationStageEntry> harnesses;
  std::vector<std::string> skipped;  // dynamic harnesses not calibrated, with the reason
  double seconds = 0.0;
};

// `twin_dir` holds twin.json, the twin URDF(s) and environment.ply. Throws InputError for what
// loadRopeRobot refuses and for ropes that cannot be built.
RopeCalibrationStageResult calibrateTwinRopes(const std::filesystem::path& twin_dir,
                                              const sim::RopeCalibrationParams& params = {},
                                              double environment_voxel_m = 0.04);

}  // namespace twin::app
