// Harness clamp models (assets/clamps). Clamp frame: the harness axis is x through the bore
// centre (the origin); the mount face is a plane below the bore with outward normal -z (the
// side that sits on the robot link); y completes a right-handed frame.
#pragma once

#include <Eigen/Core>
#include <string>

#include "demo_assets/shapes.h"
#include "twin/core/mesh.h"

namespace twin::demo {

struct ClampModel {
  std::string name;
  std::string description;
  double bore_radius = 0.0;  // m: the harness radius the clamp holds
  double mount_offset = 0.0;  // m: the mount face is z = -mount_offset
  Mesh mesh;
};

// Ring clamp for a 50 mm harness: a closed ring (bore radius 25 mm, 8 mm wall, 30 mm wide) on a
// bolted foot, with the tightening lug on top.
ClampModel ringClamp50(const Detail& d);
// Saddle clamp for a 32 mm harness: a cradle block with a half-round groove, a strap over the
// harness bolted down at both sides, on an L-bracket foot offset to -y.
ClampModel saddleClamp32(const Detail& d);

// The YAML description written beside the STL.
std::string clampYaml(const ClampModel& clamp);

}  // namespace twin::demo
