// scene.glb (docs/files.md): the whole twin for any glTF viewer, glTF 2.0 binary (Khronos glTF 2.0
// spec, section 4.4 "GLB File Format Specification"): the robots' links at the fitted pose and the
// harness meshes as indexed triangles (no normals: viewers then compute flat ones, spec 3.7.2.1),
// a decimated scan as POINTS (mode 0) with per-point colours (COLOR_0, normalized unsigned bytes).
// One root node turns our Z-up world into glTF's Y-up (spec 3.4), as the core GLB export does.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::app {

struct SceneMeshPart {
  std::string name;  // "r1/link_3", "harness_2"
  Mesh mesh;         // world frame
  Eigen::Vector4d rgba{0.7, 0.7, 0.72, 1.0};
};

struct ScenePointPart {
  std::string name;
  std::vector<Eigen::Vector3f> positions;  // world frame
  std::vector<std::array<std::uint8_t, 3>> colors;  // one per position
};

// The GLB bytes (deterministic). Empty meshes and point sets are left out. Throws InternalError
// for colours that do not match the positions, or a buffer beyond 4 GiB.
std::string sceneGlb(const std::vector<SceneMeshPart>& meshes, const std::vector<ScenePointPart>& points);

}  // namespace twin::app
