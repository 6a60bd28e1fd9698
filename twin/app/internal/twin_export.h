// The export stage of `twin build`: the fitted robots, the clamps, the segmentation and the
// reconstructed harnesses turned into the twin folder (docs/files.md): robot_twin.urdf (one per
// robot when the cell has several) with its meshes/, harness/harness_<id>.stl, .obj and
// _link.stl, environment.ply, scene.glb, and the TwinDescription that twin.json is written from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "reconstruction/harness_clamps.h"
#include "reconstruction/harness_reconstruction.h"
#include "reconstruction/harness_segmentation.h"
#include "twin/app/internal/fit_stage.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/cell_config.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin::app {

struct TwinExportInputs {
  const CellConfig* cell = nullptr;
  const std::vector<RobotModel>* robots = nullptr;  // cell order
  std::vector<std::filesystem::path> search_roots;   // package:// roots the models were loaded with
  const FitStageResult* fit = nullptr;
  const std::vector<HarnessClamp>* clamps = nullptr;
  const SegmentationResult* segmentation = nullptr;
  const PointCloud* scan = nullptr;                          // the cloud segmentation labelled
  const std::vector<HarnessReconstruction>* harnesses = nullptr;  // one per segment, segment order
  TwinMaterial material;
  std::size_t scene_points = 200000;  // the decimated cloud of scene.glb holds at most this many
};

struct TwinExportResult {
  TwinDescription twin;            // everything but timing_s
  std::vector<std::string> files;  // written, relative to the folder, in write order
};

// Writes every file except twin.json into `dir` (an empty staging folder). Throws InputError for a
// model that cannot be exported (urdf), a mesh that fails validation.
TwinExportResult exportTwin(const TwinExportInputs& in, const std::filesystem::path& dir);

// The twin URDF's file name for robot `name` of a cell with `robot_count` robots.
std::string twinUrdfName(const std::string& name, std::size_t robot_count);

}  // namespace twin::app
