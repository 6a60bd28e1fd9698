#include "twin/app/internal/rope_inputs.h"

#include <algorithm>

#include "sim/rope_trunk.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"
#include "twin/core/program.h"
#include "twin/core/robot_loader.h"
#include "twin/core/time_parameterization.h"
#include "twin/core/trajectory_csv.h"

namespace twin::app {
namespace fs = std::filesystem;
namespace {

const TwinClamp* findClamp(const TwinDescription& twin, const std::string& name) {
  for (const TwinClamp& c : twin.clamps)
    if (c.name == name) return &c;
  return nullptr;
}

std::string twinFile(const TwinDescription& twin) { return (twin.folder / "twin.json").string(); }

}  // namespace

RopeRobotInputs loadRopeRobot(const TwinDescription& twin, const std::string& robot_name, bool use_calibration) {
  RopeRobotInputs in;
  const std::string file = twinFile(twin);
  if (twin.robots.empty()) throw InputError(file, "robots", "robots", "at least one robot", "none");
  const TwinRobot* robot = robot_name.empty() ? &twin.robots[0] : twin.robot(robot_name);
  if (!robot) throw InputError(file, "robots", "name", "a robot named '" + robot_name + "'", "none");
  in.robot = static_cast<std::size_t>(robot - twin.robots.data());
  in.model = loadRobotModel(twin.folder / robot->urdf);
  in.q_scan = Eigen::VectorXd::Zero(in.model.dof());
  for (const TwinJoint& j : robot->joints) {
    const int ji = in.model.jointIndex(j.name);
    if (ji < 0 || !in.model.joints[ji].actuated()) {
      throw InputError(file, "robots[" + std::to_string(in.robot) + "].joints." + j.name, "joint",
                       "an actuated joint of " + robot->urdf, "unknown joint");
    }
    in.q_scan[in.model.joints[ji].q_index] = j.value;
  }
  for (int k = 0; k < in.model.dof(); ++k) {
    const JointLimits& l = in.model.joints[in.model.actuated_joints[k]].limits;
    in.q_scan[k] = std::clamp(in.q_scan[k], l.lower, l.upper);
  }
  for (std::size_t h = 0; h < twin.harnesses.size(); ++h) {
    const TwinHarness& th = twin.harnesses[h];
    if (th.kind != "dynamic" || th.robot != robot->name) continue;
    const std::string label = "harness " + std::to_string(th.id);
    if (!th.reconstructed || th.branches.empty()) {
      in.skipped.push_back(label + ": not reconstructed" + (th.failure.empty() ? "" : " (" + th.failure + ")"));
      continue;
    }
    if (th.clamps.size() < 2) {
      in.skipped.push_back(label + ": fewer than two clamps");
      continue;
    }
    std::vector<const TwinClamp*> all;
    for (std::size_t k = 0; k < th.clamps.size(); ++k) {
      const TwinClamp* c = findClamp(twin, th.clamps[k]);
      if (!c) throw InputError(file, "harnesses[" + std::to_string(h) + "].clamps", "clamp", "a clamp of twin.json", "'" + th.clamps[k] + "'");
      all.push_back(c);
    }
    // The rope is the harness's trunk: the longest path through its branch tree between two of
    // its clamps (sim/rope_trunk.h). Earlier the first branch alone was simulated with the whole
    // harness's length between its first and last clamps, which for a branched harness tied a
    // branch that ends at a junction to a clamp it never reaches (8 radii of sim-to-scan error).
    std::vector<sim::TrunkBranch> tree;
    for (const TwinBranch& b : th.branches) tree.push_back({b.centerline, b.radius, b.interpolated});
    std::vector<Eigen::Vector3d> clamp_points;
    for (const TwinClamp* c : all) clamp_points.push_back(c->T_world_clamp.translation());
    sim::RopeTrunk trunk = sim::ropeTrunk(tree, clamp_points);
    if (!trunk.found) {  // clamps not at distinct ends of the tree: the first branch, end to end
      trunk.centerline = th.branches[0].centerline;
      trunk.radius = th.branches[0].radius;
      trunk.interpolated = th.branches[0].interpolated;
      trunk.clamp_a = 0;
      trunk.clamp_b = all.size() - 1;
    }
    const TwinClamp* clamps[2] = {all[trunk.clamp_a], all[trunk.clamp_b]};
    sim::RopeSpec s;
    for (int e = 0; e < 2; ++e) {
      const int link = in.model.linkIndex(clamps[e]->link);
      if (link < 0) throw InputError(file, "clamps '" + clamps[e]->name + "'", "link", "a link of " + robot->urdf, "'" + clamps[e]->link + "'");
      (e == 0 ? s.clamp_a : s.clamp_b) = sim::ClampAttachment{clamps[e]->name, link, clamps[e]->T_link_clamp};
    }
    s.harness_id = static_cast<int>(th.id);
    s.name = "harness_" + std::to_string(th.id);
    s.source = file;
    s.centerline = std::move(trunk.centerline);
    s.radius = std::move(trunk.radius);
    if (trunk.interpolated.size() == s.centerline.size()) s.interpolated = std::move(trunk.interpolated);
    // Rest length: the scanned trunk plus the gaps between its ends and the clamp points
    // (length_m 0 = the clamp a -> centerline -> clamp b polyline, sim/rope_spec.h). The harness's
    // length_m sums every branch, which is not the trunk's length for a branched harness.
    s.length_m = 0.0;
    s.material.mass_per_m = th.material.mass_per_m;
    s.material.bending_stiffness_Nm2 = th.material.bending_stiffness_Nm2;
    if (use_calibration && th.sim_to_scan) {
      s.material.bending_stiffness_Nm2 = th.sim_to_scan->bending_stiffness_Nm2;
      if (th.sim_to_scan->rest_length_m > 0.0) s.length_m = th.sim_to_scan->rest_length_m;
    }
    in.specs.push_back(std::move(s));
    in.harness_index.push_back(h);
  }
  return in;
}

RopeProgram resolveRopeProgram(const TwinDescription& twin, const std::string& name_or_file) {
  RopeProgram p;
  for (const TwinProgram& tp : twin.programs) {
    if (tp.name == name_or_file) {
      p.name = tp.name;
      p.robot = tp.robot;
      p.file = tp.file;
      p.listed = true;
      return p;
    }
  }
  std::error_code ec;
  if (!name_or_file.empty() && fs::is_regular_file(name_or_file, ec)) {
    p.file = name_or_file;
    p.name = fs::path(name_or_file).stem().string();
    p.robot = twin.robots.empty() ? "" : twin.robots[0].name;
    return p;
  }
  std::string known;
  for (const TwinProgram& tp : twin.programs) known += (known.empty() ? "" : ", ") + tp.name;
  throw InputError("command line", "--program " + name_or_file, "program",
                   "a program of twin.json (" + (known.empty() ? std::string("none listed") : known) + ") or a program file",
                   "no such program or file");
}

Trajectory loadRopeTrajectory(const RopeProgram& program, const RobotModel& model, const Eigen::VectorXd& q_scan,
                              double sample_dt_s) {
  std::string ext = program.file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv") return readTrajectoryCsv(program.file, model);
  const Program prog = loadProgram(program.file, model, program.listed ? program.robot : "");
  TimeParameterizationParams tp;
  tp.sample_dt_s = sample_dt_s;
  return programTrajectory(prog, model, tp, q_scan);
}

std::vector<Eigen::Vector3f> readEnvironmentPoints(const TwinDescription& twin) {
  if (twin.environment.count == 0 || twin.environment.points.empty()) return {};
  return readPointCloud(twin.folder / twin.environment.points).positions;
}

}  // namespace twin::app
