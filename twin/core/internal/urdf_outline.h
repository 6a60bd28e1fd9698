// The structure of a URDF as written, with the line of every element, checked before urdfdom sees
// it. urdfdom 3.0.1 only logs its errors, cites its own source lines, and silently drops a
// <visual>/<collision>/<inertial> it cannot parse (LIBRARY_NOTES, and probed: a bad origin or an
// unknown geometry leaves the link without that visual and the parse "succeeds"). This outline finds
// those cases itself and throws InputError naming the URDF element and its line, so urdfdom only
// ever parses files it will read completely.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace twin::internal {

struct UrdfShapeOutline {
  std::string group;     // "visual" or "collision"
  long line = 0;         // line of the <visual>/<collision> element
  std::string shape;     // "mesh", "box", "cylinder" or "sphere"
  std::string filename;  // <mesh filename>, verbatim
  long shape_line = 0;   // line of the <mesh>/<box>/<cylinder>/<sphere> element
};

struct UrdfLinkOutline {
  std::string name;
  long line = 0;
  int parent_joint = -1;          // index into UrdfOutline::joints, -1 for the root
  std::vector<int> child_joints;  // in document order
  std::vector<UrdfShapeOutline> visuals, collisions;
};

struct UrdfJointOutline {
  std::string name;
  long line = 0;
  std::string type;  // revolute, continuous, prismatic or fixed
  int parent_link = -1, child_link = -1;
  int mimic_source = -1;                // joint index; only for moving joints
  std::optional<double> acceleration;   // <twin:acceleration value="..."/>
  bool lower_given = false, upper_given = false;
};

struct UrdfOutline {
  std::string robot_name;
  long robot_line = 0;
  std::vector<UrdfLinkOutline> links;    // document order
  std::vector<UrdfJointOutline> joints;  // document order
  int root_link = -1;
  // Depth-first walk from the root, children in document order: parents before children.
  std::vector<int> link_order;
  std::vector<int> joint_order;
  std::vector<std::string> warnings;
};

// `line 12, <joint name="a3">` (what InputError calls `where`).
std::string elementWhere(long line, const std::string& tag, const std::string& name);

// Parses and checks `xml`; every error is an InputError with `file` and the element's line.
UrdfOutline outlineUrdf(const std::string& xml, const std::string& file);

}  // namespace twin::internal
