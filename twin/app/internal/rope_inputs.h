// What `twin simulate` and the rope calibration stage read from a twin folder: twin.json
// (readTwin), the robot's twin URDF (root `world`, so T_world_root = identity), its fitted joint
// values, each dynamic reconstructed harness as a sim::RopeSpec, the environment points, and a
// program (by its name in twin.json or as a file: YAML program or CSV trajectory).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/rope_spec.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/robot_model.h"
#include "twin/core/trajectory.h"

namespace twin::app {

struct RopeRobotInputs {
  std::size_t robot = 0;  // index into twin.robots
  RobotModel model;
  Eigen::VectorXd q_scan;                 // fitted joints, model q order (absent ones 0, clamped)
  std::vector<sim::RopeSpec> specs;       // the robot's dynamic reconstructed harnesses
  std::vector<std::size_t> harness_index; // per spec, into twin.harnesses
  std::vector<std::string> skipped;       // dynamic harnesses not simulated, with the reason
};

// `use_calibration`: a harness's sim_to_scan (when present) gives its bending stiffness and rest
// length. Throws InputError for an unknown robot, a missing/broken URDF, fitted joints the model
// does not have, clamps on unknown links.
RopeRobotInputs loadRopeRobot(const TwinDescription& twin, const std::string& robot_name, bool use_calibration);

struct RopeProgram {
  std::string name;
  std::string robot;  // the robot it runs on (twin.json's assignment, or the first robot)
  std::filesystem::path file;
  bool listed = false;  // named in twin.json (then its robot is checked against the file's)
};

// `name_or_file`: a program name of twin.json, else an existing file. Throws InputError naming
// the command line otherwise.
RopeProgram resolveRopeProgram(const TwinDescription& twin, const std::string& name_or_file);

// The program's trajectory: CSV files by readTrajectoryCsv, others as YAML programs (loadProgram,
// timed from the scan pose by programTrajectory at sample_dt_s).
Trajectory loadRopeTrajectory(const RopeProgram& program, const RobotModel& model, const Eigen::VectorXd& q_scan,
                              double sample_dt_s = 0.004);

// DIR/environment.ply positions (none when twin.json lists no environment points).
std::vector<Eigen::Vector3f> readEnvironmentPoints(const TwinDescription& twin);

}  // namespace twin::app
