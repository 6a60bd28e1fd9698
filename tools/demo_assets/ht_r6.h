// ht_r6: HarnessTwin's own six-axis demo robot, KR 210 size (2.70 m from the A1 axis to the wrist
// centre), designed for this project. Link frames follow the ROS-Industrial convention (z up,
// x forward at zero joints, A2/A3/A5 about y, A4/A6 about x); at zero joints the upper arm stands
// vertical and the forearm points forward.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "demo_assets/shapes.h"
#include "twin/core/mesh.h"

namespace twin::demo {

struct DemoLink {
  std::string name;
  Mesh visual, collision;  // empty for frames without geometry (tool0)
  double mass = 0.0;       // kg; the inertia follows from the collision mesh at uniform density
  Eigen::Vector4d rgba{0.8, 0.8, 0.8, 1.0};
};

struct DemoJoint {
  std::string name, type, parent, child;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0, velocity = 0, effort = 0;  // rad, rad/s, N m
};

struct DemoRobot {
  std::string name;
  std::vector<DemoLink> links;
  std::vector<DemoJoint> joints;
};

// Link meshes at one level of detail, in their link frames.
Mesh htR6BaseLink(const Detail& d);
Mesh htR6Link1(const Detail& d);
Mesh htR6Link2(const Detail& d);
Mesh htR6Link3(const Detail& d);
Mesh htR6Link4(const Detail& d);
Mesh htR6Link5(const Detail& d);
Mesh htR6Link6(const Detail& d);
Mesh htR6SpotWeldGun(const Detail& d);  // in the tool0 frame: z is the approach direction

DemoRobot buildHtR6();

// The URDF text (mesh paths meshes/visual/<link>.stl, meshes/collision/<link>.stl).
std::string urdfText(const DemoRobot& robot);

// tool0 in base_link at zero joints, by chaining the joint origins.
Eigen::Isometry3d toolAtZero(const DemoRobot& robot, const std::string& link);

}  // namespace twin::demo
