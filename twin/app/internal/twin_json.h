// twin.json (docs/files.md): everything `twin build` knows about the twin of a cell, and what the
// later stages (rope simulation, interference check, twin eval) read back: the robots at their
// fitted placement, the clamps, every harness segment (reconstructed or not, with the reason), the
// environment points and the programs. One struct for both directions, so that what is written is
// exactly what is read. Eigen and std only: the sim and collision callers include it without
// nlohmann.
//
// Bytes are deterministic (fixed key order, shortest round-trip decimals); `timing_s` is the one
// run-dependent field, as fit.json's time_s.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace twin::app {

struct TwinJoint {
  std::string name;
  double value = 0.0;   // rad (angular) or m (prismatic)
  bool angular = true;  // "rad"/"deg" in the file; false: "m"/"mm"
};

struct TwinRobot {
  std::string name;
  std::filesystem::path source_urdf;  // absolute
  std::string urdf;                   // the twin URDF, relative to the twin folder
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::vector<TwinJoint> joints;  // actuated, model q order
  std::vector<std::string> unobservable_joints;
  bool converged = true;
};

struct TwinClamp {
  std::string name;
  std::string robot;
  std::string link;   // the link it is mounted on
  std::string model;  // clamp model name (cell clamps) or "urdf:<clamp link>" (URDF clamps)
  Eigen::Isometry3d T_link_clamp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_clamp = Eigen::Isometry3d::Identity();  // at the scan pose
};

struct TwinBranch {
  std::vector<Eigen::Vector3d> centerline;  // world frame, scan pose
  std::vector<double> radius;               // m, one per centerline point
  std::vector<bool> interpolated;           // per point: no section fitted there
  std::vector<double> arc_length_m;         // per point
  std::vector<Eigen::Vector3d> control_points_link;  // cubic B-spline, in frame.link
  std::vector<double> knots;
};

// Harness material for the rope simulation. Defaults: a typical robot dress pack of about 25 mm
// diameter (hose package with power and signal cables); `stages: harness:` overrides them.
struct TwinMaterial {
  double mass_per_m = 0.8;             // kg/m
  double bending_stiffness_Nm2 = 0.3;  // EI, N m^2
};

// Added by the rope calibration (not by `twin build`).
struct TwinSimToScan {
  double mean_over_radius = 0.0;
  double max_over_radius = 0.0;
  double bending_stiffness_Nm2 = 0.0;
  double rest_length_m = 0.0;
  double compared_fraction = 1.0;  // of the rope's nodes: those nearest a seen part of the scan
};

struct TwinHarnessFrame {
  std::string robot;
  std::string link;  // dynamic: the first clamp's link; static: its link
  Eigen::Isometry3d T_world_link = Eigen::Isometry3d::Identity();  // at the scan pose
};

struct TwinHarness {
  std::int64_t id = 0;  // the segment id (segmentation.ply instance)
  std::string kind;     // "static" or "dynamic"
  bool branched = false;
  bool reconstructed = false;
  std::string failure;  // why not reconstructed, or the static convex-hull fallback; else empty
  std::size_t points = 0;  // segment points
  std::string robot;
  std::vector<std::string> parent_links;
  std::vector<std::string> clamps;
  // Of `clamps`, those the scan did not show holding it (its end there hidden; segmentation
  // inferred it). Written only when not empty.
  std::vector<std::string> inferred_clamps;
  TwinHarnessFrame frame;
  double length_m = 0.0;
  // Empty when not reconstructed, and for a static piece described by its convex hull
  // (reconstructed, with the reason in `failure` and a mesh).
  std::vector<TwinBranch> branches;
  // Arc-length spans whose radius is interpolated (branches concatenated in order, m).
  std::vector<std::array<double, 2>> interpolated_spans_m;
  std::vector<double> confidence;  // per branch: the share of its sections with a fitted circle
  std::vector<Eigen::Vector3d> ends;
  std::vector<Eigen::Vector3d> junctions;
  std::string mesh, mesh_obj, mesh_link;  // relative to the twin folder; empty without a mesh
  TwinMaterial material;
  std::optional<TwinSimToScan> sim_to_scan;
};

struct TwinEnvironment {
  std::string points = "environment.ply";  // relative to the twin folder
  std::size_t count = 0;
};

struct TwinProgram {
  std::string name;
  std::string robot;
  std::filesystem::path file;  // absolute
};

struct TwinDescription {
  std::string cell;
  std::filesystem::path cell_file;  // absolute
  std::uint64_t seed = 0;
  double safety_margin_m = 0.05;
  std::vector<TwinRobot> robots;
  std::vector<TwinClamp> clamps;
  std::vector<TwinHarness> harnesses;
  TwinEnvironment environment;
  std::vector<TwinProgram> programs;
  std::vector<std::pair<std::string, double>> timing_s;  // stage -> wall time, in run order
  // Set by readTwin: the folder the relative paths above are relative to.
  std::filesystem::path folder;

  const TwinRobot* robot(const std::string& name) const;  // nullptr if absent
};

constexpr const char* kTwinFormat = "harnesstwin-twin";
constexpr int kTwinVersion = 1;

// The text of twin.json (ends with a newline).
std::string twinJson(const TwinDescription& twin);

// Reads DIR/twin.json (`path` may also name the file itself). Throws InputError naming twin.json
// and the JSON path (harnesses[1].branches[0].radius[3]) for a syntax error, a missing key, a
// wrong type, a non-finite or out-of-range number, a pose that is not rigid, per-point arrays of
// different lengths, an unknown kind, a harness on an unknown robot, duplicate ids or names.
TwinDescription readTwin(const std::filesystem::path& path);

}  // namespace twin::app
