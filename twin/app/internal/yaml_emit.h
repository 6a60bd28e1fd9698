// A small YAML writer for the cells that commands write (twin synth's cell.yaml): block maps,
// flow lists of scalars, numbers in shortest round-trip form.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "twin/core/config_node.h"

namespace twin::app {

// A scalar as YAML: numbers and plain words as they are, anything else double-quoted.
std::string yamlScalar(const std::string& text);
std::string yamlNumber(double v);
// {xyz: [..], rpy_deg: [..]} in URDF's fixed-axis roll-pitch-yaw (the inverse of readPose).
std::string yamlPose(const Eigen::Isometry3d& T);
// A parsed node written back (maps in block style, indented by `indent` spaces).
std::string yamlNode(const ConfigNode& node, int indent);

}  // namespace twin::app
