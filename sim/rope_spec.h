// One dynamic harness as the rope simulation takes it: the reconstructed centerline at the scan
// pose, its radius profile and length, its material, and the two clamps that hold it, each fixed
// on a robot link (twin.json "harnesses" and "clamps", /tmp/contracts.md). The harness runs along
// the clamp frame's x axis through the clamp origin (assets/clamps/README.md); the direction into
// the rope is taken from the centerline.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace twin::sim {

struct RopeMaterial {
  double mass_per_m = 0.8;              // kg/m, a typical 30 mm dress pack
  double bending_stiffness_Nm2 = 0.3;   // EI, N m^2
  double friction = 0.4;                // Coulomb coefficient against links and environment
  double damping_per_s = 1.0;           // velocity decay of free motion
};

struct ClampAttachment {
  std::string name;
  int link = -1;  // index into RobotModel::links
  Eigen::Isometry3d T_link_clamp = Eigen::Isometry3d::Identity();
};

struct RopeSpec {
  int harness_id = -1;
  std::string name;
  std::string source;  // file named in errors (twin.json)
  // World frame at the scan pose, running from near clamp_a to near clamp_b (a reversed
  // centerline is turned round).
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius;  // per centerline point, or one value for the whole rope (m)
  // Per centerline point: no cross-section was fitted there (the scan did not see the harness;
  // the reconstruction bridged the span). Empty: every point seen. Sim-to-scan scores only what
  // was seen (sim/rope_calibration.h).
  std::vector<bool> interpolated;
  double length_m = 0.0;       // rest length; 0 = clamp a -> centerline -> clamp b polyline length
  RopeMaterial material;
  ClampAttachment clamp_a, clamp_b;
};

}  // namespace twin::sim
