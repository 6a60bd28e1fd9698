// Harness clamp models (assets/clamps/<name>.yaml + mesh): the clamp frame has the harness axis
// along x through the bore centre at the origin (assets/clamps/README.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

struct ClampModel {
  std::string name;
  std::filesystem::path file;  // the YAML
  Mesh mesh;                   // clamp frame, metres
  double bore_radius_m = 0.0;
  Eigen::Vector3d harness_axis = Eigen::Vector3d::UnitX();
};

// `model` is a name looked up as <root>/<model>.yaml in each of `roots` (in order), or a path to a
// YAML file. Throws InputError naming the file (or the model and the roots searched).
ClampModel loadClampModel(const std::string& model, const std::vector<std::filesystem::path>& roots);

// The clamp folders searched by default: $TWIN_ASSETS_DIR/clamps, then the project's assets/clamps
// (compiled in), so a cell names "ring_clamp_50" without a path.
std::vector<std::filesystem::path> defaultClampRoots();

}  // namespace twin
