// The clamps that hold dynamic harnesses on the robot (harness-reconstruction-from-tls, Sec. 4.3,
// Fig. 7a). The paper assumes the clamp geometry is part of the robot CAD and has the user place
// clamps by hand where it is not. Both ways exist here:
//
//  - in the URDF: a link whose name starts with "clamp" (case-insensitive: clamp_a3, Clamp2) is a
//    clamp. Its link frame is the clamp frame of assets/clamps/README.md (x along the harness
//    through the bore centre) and its surface mesh is the clamp body. It hangs from the link it is
//    mounted on by a fixed joint; that link (the first non-clamp ancestor) is the clamp's link.
//    Visual elements are merged per link by the loader, so a clamp must be its own link;
//  - in the cell YAML (`clamps:`, twin/core/cell_config.h): a model of assets/clamps placed on a
//    link by its pose in the link frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "twin/core/mesh.h"
#include "twin/core/robot_model.h"

namespace twin {

struct HarnessClamp {
  enum class Source { kCell, kUrdf };
  std::string name;
  int robot = -1;        // index of the robot in the caller's list
  int link = -1;         // the link the clamp is mounted on (link index of that robot's model)
  int clamp_link = -1;   // kUrdf: the clamp's own link; -1 for kCell
  Eigen::Isometry3d T_link_clamp = Eigen::Isometry3d::Identity();  // clamp frame in `link`'s frame
  Eigen::AlignedBox3d body;  // the clamp body in the clamp frame (bounds of its mesh)
  // The radius of the harness it holds: the model's bore radius; for a URDF clamp, a quarter of
  // the body's smaller extent across the harness axis.
  double bore_radius_m = 0.0;
  // kCell: the clamp body (clamp frame); points on it are clamp points. Empty for a URDF clamp,
  // whose link surface is its body.
  Mesh mesh;
  Source source = Source::kCell;
};

// The URDF naming rule: the link's name starts with "clamp", ignoring case.
bool isClampLinkName(const std::string& link_name);

// The clamps a robot's URDF carries, by the naming rule, in link order. A clamp link without any
// geometry (no visual, no collision mesh) is skipped: it has no body to cut at.
std::vector<HarnessClamp> clampsFromRobot(const RobotModel& robot, int robot_index);

// A clamp of the cell YAML: `mesh` is the clamp model's mesh (clamp frame).
HarnessClamp clampFromModel(const std::string& name, int robot_index, int link,
                            const Eigen::Isometry3d& T_link_clamp, const Mesh& mesh, double bore_radius_m);

}  // namespace twin
