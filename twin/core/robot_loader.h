// URDF -> RobotModel through urdfdom (behind robot_loader.cpp). Mesh references are resolved
// relative to the URDF and, for package://NAME/..., under the search roots; every resolved path must
// stay inside the URDF's folder or a search root (no "..", absolute or file:// escapes; the rules are
// in mesh_path_resolver.h). Links and joints come out depth-first from the root, children in the
// URDF's order; q follows the same walk. Axes are normalised; mimic chains are flattened.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "twin/core/robot_model.h"

namespace twin {

struct RobotLoadOptions {
  // Roots for package:// and for absolute paths. TWIN_PACKAGE_PATH (colon-separated) is appended.
  std::vector<std::filesystem::path> search_roots;
  // false: kinematics only, no geometry at all (mesh paths are not even resolved).
  bool load_meshes = true;
  // Visual meshes are loaded too (collision only when false): the fit may use either.
  bool load_visual = true;
};

// Throws InputError naming the URDF file and the element (e.g. <joint name="a3">) for: unreadable
// or malformed XML, missing parent/child links, cycles or several roots, revolute/prismatic joints
// without <limit>, non-finite numbers, unknown joint types, mesh paths escaping their root, missing
// or broken mesh files.
RobotModel loadRobotModel(const std::filesystem::path& urdf_file, const RobotLoadOptions& options = {});

// For fuzzing and tests: parse URDF text; `resolve_mesh` maps a URDF mesh filename to a mesh (or
// throws InputError). `name_for_errors` stands in for the file name in messages.
using MeshResolver = std::function<Mesh(const std::string& filename)>;
RobotModel parseRobotModel(const std::string& urdf_xml, const std::string& name_for_errors,
                           const MeshResolver& resolve_mesh);

}  // namespace twin
