// What `twin cables` writes (docs/files.md): cables.json (registration, difference, per cable and
// method the curve's control points, samples and the paper's figures), cables.ply (the classified
// points in the before frame, instance = cable index) and curves/<cable>_<method>.obj polylines.
// Internal to twin/app.
#pragma once

#include <filesystem>
#include <string>

#include "reconstruction/cable_description.h"
#include "twin/core/point_cloud.h"

namespace twin::app {

struct CablesInputs {
  std::filesystem::path before, after;
  CableDescriptionParams params;
};

// Writes every file into `dir` (a staging folder).
void writeCablesOutputs(const std::filesystem::path& dir, const CablesInputs& inputs, const PointCloud& after,
                        const CableDescriptionResult& result);

// The paper's Table 1 for this run, one row per cable and method.
std::string cablesTable(const CableDescriptionResult& result);

// "blue_bspline.obj": the file name of a curve (cable names are made safe for file names).
std::string curveFileName(const std::string& cable, const std::string& method);

}  // namespace twin::app
