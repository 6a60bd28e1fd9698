// robot_twin.urdf (docs/files.md): the robot's own URDF at its fitted placement. A root link
// `world` and a fixed joint `world_to_<root link>` carry the fitted base pose; the robot's links and
// joints are written back unchanged (names, origins, axes, limits, dynamics, mimics, inertials,
// materials), their mesh files copied to meshes/<robot>/ and referenced relatively so that the twin
// folder stands alone; every static harness piece becomes a fixed child link `harness_<id>` of its
// link with a visual and a collision mesh; an XML comment lists the fitted joint angles. urdfdom's
// own exporter writes 6 significant digits (LIBRARY_NOTES), so the XML is ours: shortest
// round-trip decimals, far below 0.01 mm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "twin/core/robot_model.h"

namespace twin::app {

// A static harness piece fixed to `link`; `mesh` is relative to the twin folder and in the link
// frame (harness/harness_<id>_link.stl).
struct TwinUrdfPiece {
  std::string name;  // harness_<id>
  std::string link;
  std::string mesh;
};

struct TwinUrdfRequest {
  const RobotModel* model = nullptr;  // loaded from model->source_file
  std::string robot;                  // the cell's name for it: meshes/<robot>/
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;                             // fitted, model q order (for the comment)
  std::vector<std::string> unobservable_joints;  // marked in the comment
  std::vector<TwinUrdfPiece> pieces;
  std::vector<std::filesystem::path> search_roots;  // package:// roots, as the model was loaded
};

struct TwinUrdf {
  std::string xml;
  // Mesh files to copy: source file -> path relative to the twin folder (meshes/<robot>/...).
  std::vector<std::pair<std::filesystem::path, std::string>> meshes;
};

// Throws InputError naming the source URDF for a model that cannot be re-read, one that already
// has a link named `world` or a link named like a harness piece, or a mesh path that does not
// resolve.
TwinUrdf twinUrdf(const TwinUrdfRequest& request);

// Copies the meshes under `dir` and writes dir/urdf_name (atomically).
void writeTwinUrdf(const TwinUrdf& urdf, const std::filesystem::path& dir, const std::string& urdf_name);

}  // namespace twin::app
