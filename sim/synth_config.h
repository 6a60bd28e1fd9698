// The parts of a cell YAML that only the virtual scanner reads (cellExtensionSections()): the truth
// state of each robot, environment objects, harnesses, scanner stations and noise. The common parts
// (robots, clamps, programs, stages) are in twin/core/cell_config.h.
//
//   truth:
//     r1: {base: {xyz: [..], rpy_deg: [..]}, joints_deg: {joint_a1: 20, ...}}   # base defaults to
//                                                          # robots[].base, joints to 0 (clamped)
//   environment:
//     - {name: floor,   box: {size: [8, 8, 0.02]}, pose: {xyz: [0, 0, -0.01]}, material: {color: [90, 90, 95], reflectance: 0.3}}
//     - {name: column,  cylinder: {radius: 0.2, length: 3}, pose: ...}
//     - {name: ball,    sphere: {radius: 0.1}, pose: ...}
//     - {name: table,   table: {size: [1.2, 0.8], height: 0.9, top_thickness: 0.04, leg_width: 0.06}, pose: ...}
//     - {name: fence,   fence: {from: [x, y], to: [x, y], height: 2.0, post_spacing: 1.5, mesh_pitch: 0.05, bar_radius: 0.002}}
//     - {name: fixture, mesh: {file: parts/fixture.stl, scale: 1.0}, pose: ...}
//   harnesses:
//     - {name: arm_pack, kind: static, robot: r1, link: link_3, radius_m: 0.025,
//        route: [[x, y, z], ...]}                  # link frame; snapped onto the link surface
//     - {name: wrist_loop, kind: dynamic, from: c1, to: c2, length_m: 1.3, radius_m: 0.03,
//        branches: [{at: 0.4, to: c3, length_m: 0.5, radius_m: 0.015}]}   # optional branches
//     - {name: base_tree, kind: static, robot: r1, link: link_1, radius_m: 0.02,
//        route: [...], branches: [{radius_m: 0.012, route: [...]}, ...]}   # branched: each branch
//                                                   # starts at the tree point nearest its first waypoint
//   scanner_stations:
//     - {name: s1, pose: {xyz: [4, -3, 1.6]}, look_at: [0, 0, 1.2], azimuth_deg: [-50, 50],
//        elevation_deg: [-40, 45], step_deg: 0.05, max_range_m: 30}
//   noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.1, angular_jitter_deg: 0,
//           mixed_pixel_probability: 0.2, surface_irregularity_mm: 2}
//
// Before/after cells (an assembly board scanned before and after its cables are laid,
// cable-description-before-after Sec. 3) name a stereo depth camera instead of a laser scanner and
// lay cables on the board; `twin synth` then writes before.ply, after.ply and truth/cables.json:
//   scanner: {kind: stereo_depth, image: [424, 240], horizontal_fov_deg: 87, depth_range_m: [0.07, 0.5],
//             baseline_mm: 18, disparity_sigma_px: 0.08, native_width: 1280, flying_pixel_probability: 0.1,
//             color_sigma: 2, ambient: 0.6,
//             pose_change: {xyz: [0.004, -0.003, 0.001], rpy_deg: [0.3, -0.2, 0.8]}}  # after vs before
//   harnesses:
//     - {name: blue, kind: cable, radius_m: 0.0013, board_z: 0.02, route: [[x, y], ...],
//        material: {color: [30, 60, 200]}, connector: {size: [0.014, 0.01, 0.008], color: [40, 40, 45]}}
//   scanner_stations: [{name: c01, pose: {xyz: [..]}, look_at: [..]}, ...]   # the camera aims at look_at
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "sim/board_cables.h"
#include "sim/depth_camera.h"
#include "sim/virtual_scanner.h"
#include "twin/core/cell_config.h"
#include "twin/core/joint_values.h"
#include "twin/core/mesh.h"

namespace twin::sim {

struct TruthRobotState {
  std::string robot;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::vector<JointDisplayValue> joints_deg;
  long line = 0;
};

struct EnvironmentObject {
  std::string name;
  Mesh mesh;  // world frame
  ScanMaterial material;
  long line = 0;
};

struct HarnessRoute {
  std::vector<Eigen::Vector3d> waypoints;  // link frame
  double radius_m = 0.0;
  long line = 0;
};

// A branch of a dynamic harness: leaves the trunk at `at_fraction` of its length and hangs to a
// clamp of its own.
struct DynamicBranch {
  double at_fraction = 0.5;
  std::string to_clamp;
  double length_m = 0.0;
  double radius_m = 0.0;
  long line = 0;
};

struct HarnessSpec {
  enum class Kind { kStatic, kDynamic };
  std::string name;
  Kind kind = Kind::kStatic;
  // static (and branched): fixed to this link; routes[0] is the trunk, the rest are branches.
  std::string robot;
  std::string link;
  std::vector<HarnessRoute> routes;
  bool snap_to_surface = true;
  // dynamic: hangs between two clamps of the cell.
  std::string from_clamp, to_clamp;
  double length_m = 0.0;
  double radius_m = 0.0;
  std::vector<DynamicBranch> dynamic_branches;
  ScanMaterial material{{30, 30, 32}, 0.12};  // black corrugated tube
  long line = 0;

  bool branched() const { return routes.size() > 1 || !dynamic_branches.empty(); }
};

struct StationSpec {
  ScannerStation station;
  std::optional<Eigen::Vector3d> look_at;  // as written (a laser scanner only turns towards it)
  long line = 0;
};

// The stereo depth camera of a before/after cell. The "after" pass sees the scene from every
// station moved by `pose_change` (T_world_actual = pose_change * T_world_station) but reports its
// points in the frame it believes it is in, so the after cloud is offset by pose_change^-1.
struct BeforeAfterCamera {
  StereoDepthCameraModel model;
  Eigen::Isometry3d pose_change = Eigen::Isometry3d::Identity();
  long line = 0;
};

struct SynthConfig {
  std::vector<TruthRobotState> truth;  // one per cell robot, in cell order
  std::vector<EnvironmentObject> environment;
  std::vector<HarnessSpec> harnesses;
  std::vector<StationSpec> stations;
  std::vector<BoardCableSpec> cables;         // harnesses of kind cable
  std::optional<BeforeAfterCamera> camera;    // scanner: {kind: stereo_depth}
  ScannerNoise noise;
  double surface_irregularity_m = 0.002;
  long line = 0;
};

// Reads the synth sections of `cell` (meshes of environment objects loaded, relative to the cell).
// Throws InputError with the YAML line for unknown keys, wrong types, unknown robots/links/clamps
// by name, radii outside 5-100 mm, fewer than 2 waypoints, no stations, and a station whose pose
// is not finite.
SynthConfig readSynthConfig(const CellConfig& cell);

}  // namespace twin::sim
