#include "twin/app/internal/check_inputs.h"

#include <algorithm>
#include <cmath>

#include "twin/app/internal/json_input.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"
#include "twin/core/program.h"
#include "twin/core/robot_loader.h"
#include "twin/core/trajectory_csv.h"

namespace twin::app {
namespace fs = std::filesystem;

Eigen::VectorXd CheckMotion::position(double t) const {
  if (timed) return timed->position(t);
  return trajectory->sample(t);
}

Trajectory CheckMotion::sampled(double dt) const {
  if (timed) return timed->sample(dt);
  return trajectory->resample(dt);
}

std::vector<Eigen::Vector3d> CheckRopes::at(std::size_t rope, double t) const {
  const auto& pos = ropes.at(rope).positions;
  if (times_s.size() == 1 || t <= times_s.front()) return pos.front();
  if (t >= times_s.back()) return pos.back();
  const std::size_t k = std::size_t(std::upper_bound(times_s.begin(), times_s.end(), t) - times_s.begin());
  const double t0 = times_s[k - 1], t1 = times_s[k];
  const double u = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
  std::vector<Eigen::Vector3d> out(pos[k].size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (1.0 - u) * pos[k - 1][i] + u * pos[k][i];
  return out;
}

double fastestNodeSpeed(const CheckRopes& ropes) {
  double fastest = 0.0;
  for (const CheckRope& rope : ropes.ropes) {
    for (std::size_t k = 1; k < rope.positions.size(); ++k) {
      const double dt = ropes.times_s[k] - ropes.times_s[k - 1];
      for (std::size_t i = 0; i < rope.positions[k].size(); ++i) {
        fastest = std::max(fastest, (rope.positions[k][i] - rope.positions[k - 1][i]).norm() / dt);
      }
    }
  }
  return fastest;
}

CheckRopes readRopesJson(const fs::path& file) {
  const nlohmann::ordered_json doc = readJsonFile(file);
  const JsonAt root(doc, file.string());
  root.requireObject();
  CheckRopes out;
  out.source = file.string();
  const JsonAt times = root["times_s"];
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i].number();
    if (!out.times_s.empty() && !(t > out.times_s.back())) times[i].fail("a time after the previous one");
    out.times_s.push_back(t);
  }
  if (out.times_s.empty()) times.fail("at least one time");
  if (auto b = root.find("bend_radius_limit_m")) out.bend_radius_limit_m = b->nonNegativeNumber();
  const JsonAt ropes = root["ropes"];
  for (std::size_t r = 0; r < ropes.size(); ++r) {
    const JsonAt j = ropes[r];
    CheckRope rope;
    rope.harness_id = int(j["harness_id"].integer());
    rope.name = j.has("name") ? j["name"].string() : "harness_" + std::to_string(rope.harness_id);
    if (j.has("clamps")) rope.clamps = j["clamps"].stringArray();
    const std::int64_t nodes = j["nodes"].integer();
    if (nodes < 2) j["nodes"].fail("at least 2 nodes");
    const JsonAt radius = j["radius_m"];
    if (radius.size() != std::size_t(nodes)) radius.fail("one radius per node (" + std::to_string(nodes) + ")");
    for (std::size_t i = 0; i < radius.size(); ++i) rope.radius_m.push_back(radius[i].nonNegativeNumber());
    const JsonAt positions = j["positions"];
    if (positions.size() != out.times_s.size()) positions.fail("one state per time (" + std::to_string(out.times_s.size()) + ")");
    for (std::size_t k = 0; k < positions.size(); ++k) {
      const JsonAt flat = positions[k];
      if (flat.size() != std::size_t(3 * nodes)) flat.fail(std::to_string(3 * nodes) + " numbers (x y z per node)");
      std::vector<Eigen::Vector3d> state(static_cast<std::size_t>(nodes));
      for (std::size_t i = 0; i < state.size(); ++i) {
        state[i] = {flat[3 * i].number(), flat[3 * i + 1].number(), flat[3 * i + 2].number()};
      }
      rope.positions.push_back(std::move(state));
    }
    if (auto v = j.find("max_strain")) rope.max_strain = v->number();
    if (auto v = j.find("min_bend_radius_m")) rope.min_bend_radius_m = v->json().is_null() ? INFINITY : v->number();
    rope.bend_radius_limit_m = out.bend_radius_limit_m;
    out.ropes.push_back(std::move(rope));
  }
  out.node_speed_max = fastestNodeSpeed(out);
  return out;
}

namespace {

Eigen::VectorXd fittedJoints(const TwinRobot& twin, const RobotModel& model, const fs::path& twin_file) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
  const std::vector<std::string> names = model.jointNames();
  for (const TwinJoint& j : twin.joints) {
    const auto it = std::find(names.begin(), names.end(), j.name);
    if (it == names.end()) {
      throw InputError(twin_file.string(), "robots." + twin.name + ".joints", j.name, "a joint of " + twin.urdf, "not in the URDF");
    }
    q[it - names.begin()] = j.value;
  }
  return q;
}

Eigen::VectorXd speedBound(const TimedProgram& timed, int dof) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(dof);
  for (const TimedStep& s : timed.steps) {
    if (s.profile.duration_s <= 0.0 || s.profile.delta.size() != dof || s.profile.cruise_end_s <= 0.0) continue;
    // Synchro-PTP: joint i peaks at d_i / c (time_parameterization.h).
    v = v.cwiseMax(s.profile.delta.cwiseAbs() / s.profile.cruise_end_s);
  }
  return v * (1.0 + 1e-9);
}

Eigen::VectorXd speedBound(const Trajectory& tr, int dof) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(dof);
  for (std::size_t k = 1; k < tr.size(); ++k) {
    v = v.cwiseMax((tr.positions[k] - tr.positions[k - 1]).cwiseAbs() / (tr.times[k] - tr.times[k - 1]));
  }
  return v;
}

}  // namespace

CheckInputs loadCheckInputsBase(const fs::path& twin_dir, const std::string& program) {
  if (!fs::is_directory(twin_dir)) {
    throw InputError(twin_dir.string(), "command line", "TWIN_DIR", "a twin folder (twin build --out)", "not a folder");
  }
  CheckInputs in;
  in.twin = readTwin(twin_dir);
  in.folder = in.twin.folder;
  const fs::path twin_file = in.folder / "twin.json";
  for (const TwinRobot& r : in.twin.robots) {
    CheckRobot robot;
    robot.name = r.name;
    RobotLoadOptions options;
    options.load_visual = false;
    options.search_roots = {in.folder};
    robot.model = loadRobotModel(in.folder / r.urdf, options);
    robot.q_scan = fittedJoints(r, robot.model, twin_file);
    in.robots.push_back(std::move(robot));
  }
  // The program: a name of twin.json, else a file.
  const TwinProgram* named = nullptr;
  for (const TwinProgram& p : in.twin.programs) {
    if (p.name == program) named = &p;
  }
  fs::path file = named ? named->file : fs::path(program);
  if (!named) {
    for (const TwinProgram& p : in.twin.programs) {
      std::error_code ec;
      if (fs::equivalent(p.file, file, ec)) named = &p;
    }
  }
  if (!fs::is_regular_file(file)) {
    std::string names;
    for (const TwinProgram& p : in.twin.programs) names += (names.empty() ? "" : ", ") + p.name;
    throw InputError(named ? twin_file.string() : "command line", "--program", "program",
                     "a program of twin.json (" + (names.empty() ? std::string("none") : names) + ") or a .yaml/.csv file",
                     named ? "missing file " + file.string() : program);
  }
  int robot = 0;
  if (named) {
    for (std::size_t i = 0; i < in.robots.size(); ++i) {
      if (in.robots[i].name == named->robot) robot = int(i);
    }
  }
  CheckMotion& m = in.motion;
  m.robot = robot;
  m.source = file.string();
  const RobotModel& model = in.robots[std::size_t(robot)].model;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".csv") {
    m.trajectory = readTrajectoryCsv(file, model);
    m.program = named ? named->name : file.stem().string();
    m.duration_s = m.trajectory->endTime();
    m.joint_speed_max = speedBound(*m.trajectory, model.dof());
    if (m.trajectory->startTime() < 0.0) {
      throw InputError(file.string(), "line 2", "time", "program time >= 0", std::to_string(m.trajectory->startTime()));
    }
  } else {
    const Program p = loadProgram(file, model, named ? in.robots[std::size_t(robot)].name : "");
    m.timed = planProgram(p, model, in.robots[std::size_t(robot)].q_scan);
    m.program = p.name;
    m.duration_s = m.timed->duration();
    m.joint_speed_max = speedBound(*m.timed, model.dof());
  }
  // The environment.
  in.environment_file = in.folder / in.twin.environment.points;
  if (fs::exists(in.environment_file)) {
    in.environment = readPointCloud(in.environment_file).positions;
  } else {
    throw InputError(in.environment_file.string(), "file", "environment.points", "the environment points of the twin",
                     "missing");
  }
  return in;
}

}  // namespace twin::app
