// What `twin check` loads from a twin folder (docs in check_files.md): the robots of twin.json at
// their fitted placement (robot_twin.urdf, root `world`), the program as a motion q(t) with joint
// speed bounds, the environment points, and the rope states (ropes.json as `twin simulate` writes
// it, or the rope simulation run here) interpolated at any time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "twin/app/internal/twin_json.h"
#include "twin/core/robot_model.h"
#include "twin/core/time_parameterization.h"
#include "twin/core/trajectory.h"

namespace twin::app {

struct CheckRobot {
  std::string name;
  RobotModel model;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  // identity: the URDF holds it
  Eigen::VectorXd q_scan;  // fitted joints
};

// The program as a motion: a planned YAML program or a CSV trajectory.
struct CheckMotion {
  std::string program;  // name
  std::string source;   // file
  int robot = 0;        // index into CheckInputs::robots
  double duration_s = 0.0;
  std::optional<TimedProgram> timed;
  std::optional<Trajectory> trajectory;
  Eigen::VectorXd joint_speed_max;  // per actuated joint, exact for both forms

  Eigen::VectorXd position(double t) const;
  Trajectory sampled(double dt) const;  // for the rope simulation
};

struct CheckRope {
  int harness_id = -1;
  std::string name;
  std::vector<std::string> clamps;
  std::vector<std::string> clamp_links;  // link of clamp a, of clamp b ("" if unknown)
  std::vector<double> radius_m;          // per node
  std::vector<std::vector<Eigen::Vector3d>> positions;  // per time
  double max_strain = 0.0;
  double min_bend_radius_m = 0.0;
  double bend_radius_limit_m = 0.0;
};

struct CheckRopes {
  std::string source;  // ropes.json path, or "simulated"
  std::vector<double> times_s;
  double bend_radius_limit_m = 0.0;
  std::vector<CheckRope> ropes;
  double node_speed_max = 0.0;  // m/s, from consecutive states
  double simulate_seconds = 0.0;  // wall time of the rope simulation (0 when read), diagnostic

  // Node positions of rope r at time t (linear between states, clamped outside).
  std::vector<Eigen::Vector3d> at(std::size_t rope, double t) const;
};

struct CheckInputs {
  std::filesystem::path folder;
  TwinDescription twin;
  std::vector<CheckRobot> robots;
  CheckMotion motion;
  std::vector<Eigen::Vector3f> environment;
  std::filesystem::path environment_file;
  CheckRopes ropes;
  std::vector<std::string> notes;  // things the report should say (no ropes, ...)
};

// Throws InputError naming the file and place. `ropes_file` empty: run the rope simulation for the
// dynamic harnesses (none when the twin has none).
CheckInputs loadCheckInputs(const std::filesystem::path& twin_dir, const std::string& program,
                            const std::filesystem::path& ropes_file, bool simulate_ropes);

// Everything but the ropes.
CheckInputs loadCheckInputsBase(const std::filesystem::path& twin_dir, const std::string& program);

// ropes.json as `twin simulate` writes it (docs/files.md); nodes checked against radius_m.
CheckRopes readRopesJson(const std::filesystem::path& file);

// The fastest rope node between consecutive states (m/s): the ropes' part of the sampling step.
double fastestNodeSpeed(const CheckRopes& ropes);

}  // namespace twin::app
