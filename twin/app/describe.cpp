#include <cmath>
#include <limits>

#include "twin/app/internal/describe.h"
#include "twin/app/internal/json_geometry.h"
#include "twin/app/progress.h"
#include "twin/core/cell_config.h"
#include "twin/core/config_node.h"
#include "twin/core/error.h"
#include "twin/core/joint_values.h"
#include "twin/core/kinematics.h"
#include "twin/core/point_io.h"
#include "twin/core/program.h"
#include "twin/core/robot_loader.h"
#include "twin/core/time_parameterization.h"
#include "twin/core/trajectory_csv.h"

namespace twin::app {
namespace {

using json = nlohmann::ordered_json;

// Six significant digits are what a person reads; files carry full precision elsewhere.
double r6(double v) { return roundSignificant(v, 6); }
json vec(const Eigen::Vector3d& v) { return vec3Json(v, 6); }
json bounds(const Eigen::AlignedBox3d& b) {
  if (b.isEmpty()) return json::object();
  return {{"min", vec(b.min())}, {"max", vec(b.max())}, {"size", vec(b.sizes())}};
}
json pose(const Eigen::Isometry3d& T) { return poseJson(T, 6); }

json describeGeometry(const LinkGeometry& g) {
  json out = {{"triangles", g.mesh.triangles.size()}, {"vertices", g.mesh.vertices.size()}};
  json sources = json::array();
  for (const auto& s : g.sources) sources.push_back(std::filesystem::path(s).filename().string());
  out["sources"] = sources;
  out["bounds"] = bounds(g.mesh.bounds());
  return out;
}

json fieldList(const PointAttributes& a) {
  json f = json::array({"x", "y", "z"});
  if (a.colors) f.insert(f.end(), {"red", "green", "blue"});
  if (a.intensity) f.push_back("intensity");
  if (a.grid_index) f.insert(f.end(), {"scan", "row", "col"});
  if (a.labels) f.push_back("label");
  if (a.instances) f.push_back("instance");
  return f;
}

}  // namespace

json describeScan(const std::filesystem::path& file, const DescribeOptions& options) {
  auto reader = openPointReader(file);
  Eigen::AlignedBox3d box;
  std::vector<std::uint64_t> per_scan;
  PointCloud chunk;
  {
    ProgressBar bar("reading " + file.string(), !options.quiet);
    while (reader->next(chunk)) {
      for (const auto& p : chunk.positions) box.extend(p.cast<double>());
      if (chunk.hasGridIndex()) {
        for (std::int32_t s : chunk.scan_index) {
          if (std::size_t(s) >= per_scan.size()) per_scan.resize(std::size_t(s) + 1, 0);
          ++per_scan[std::size_t(s)];
        }
      }
      bar.update(reader->stats().bytes, reader->info().file_bytes);
    }
  }
  const PointFileInfo& info = reader->info();
  const PointReadStats& stats = reader->stats();
  json out;
  out["kind"] = "scan";
  out["file"] = file.string();
  out["format"] = toString(info.format);
  out["encoding"] = info.encoding;
  out["fields"] = fieldList(info.attributes);
  out["coordinates"] = info.double_coordinates ? "float64" : "float32";
  out["points"] = stats.points_kept;
  out["non_finite_dropped"] = stats.non_finite_dropped;
  out["missing_cells"] = stats.missing_cells;
  out["bytes"] = info.file_bytes;
  out["bounds"] = bounds(box);
  json scans = json::array();
  for (std::size_t i = 0; i < info.scans.size(); ++i) {
    const ScanGrid& g = info.scans[i];
    json s = {{"index", i}, {"rows", g.rows}, {"cols", g.cols},
              {"points", i < per_scan.size() ? per_scan[i] : 0}, {"scanner", pose(g.T_world_scanner)}};
    if (g.registration) s["registration_scaled"] = true;
    scans.push_back(s);
  }
  out["scans"] = scans;
  if (!info.notes.empty()) out["notes"] = info.notes;
  return out;
}

json describeRobot(const RobotModel& robot) {
  json out;
  out["kind"] = "robot";
  out["name"] = robot.name;
  out["file"] = robot.source_file;
  out["dof"] = robot.dof();
  json joints = json::array();
  for (const Joint& j : robot.joints) {
    json d = {{"name", j.name}, {"type", toString(j.type)},
              {"parent", robot.links[std::size_t(j.parent_link)].name},
              {"child", robot.links[std::size_t(j.child_link)].name}};
    if (j.moves()) {
      d["axis"] = vec(j.axis);
      const char* unit = displayUnit(j);
      if (j.type != JointType::kContinuous) {
        d[std::string("lower_") + unit] = r6(siToDisplay(j, j.limits.lower));
        d[std::string("upper_") + unit] = r6(siToDisplay(j, j.limits.upper));
      }
      d[std::string("velocity_") + unit + "_per_s"] = r6(siToDisplay(j, j.limits.velocity));
      d["effort"] = r6(j.limits.effort);
    }
    if (j.mimic) {
      d["mimic"] = {{"joint", robot.joints[std::size_t(j.mimic->joint)].name},
                    {"multiplier", j.mimic->multiplier}, {"offset", j.mimic->offset}};
    }
    joints.push_back(d);
  }
  out["joints"] = joints;
  json links = json::array();
  std::size_t tris = 0;
  for (const Link& l : robot.links) {
    json d = {{"name", l.name}};
    if (!l.visual.mesh.empty() || !l.visual.sources.empty()) d["visual"] = describeGeometry(l.visual);
    if (!l.collision.mesh.empty() || !l.collision.sources.empty()) d["collision"] = describeGeometry(l.collision);
    tris += l.visual.mesh.triangles.size() + l.collision.mesh.triangles.size();
    links.push_back(d);
  }
  out["links"] = links;
  out["triangles"] = tris;
  // Frames of the leaf links at zero joints (clamped into limits): the quick check of a URDF.
  const Eigen::VectorXd q0 = neutralJointVector(robot);
  const auto T = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q0);
  json leaves = json::object();
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    if (robot.links[i].child_joints.empty()) leaves[robot.links[i].name] = vec(T[i].translation());
  }
  out["leaf_links_at_neutral"] = leaves;
  return out;
}

json describeProgram(const std::filesystem::path& file, const RobotModel& robot, double dt) {
  json out;
  out["kind"] = "program";
  out["file"] = file.string();
  out["robot"] = robot.name;
  out["joints"] = robot.jointNames();
  Trajectory traj;
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".csv") {
    traj = readTrajectoryCsv(file, robot);
    out["format"] = "csv";
    out["source_samples"] = traj.size();
  } else {
    const Program program = loadProgram(file, robot);
    const TimedProgram timed = planProgram(program, robot);
    out["format"] = "yaml";
    out["name"] = program.name;
    std::size_t ptp = 0, waits = 0;
    for (const auto& s : program.steps) (s.kind == ProgramStep::Kind::kPtp ? ptp : waits)++;
    out["steps"] = {{"ptp", ptp}, {"wait", waits}};
    traj = timed.sample(dt);
  }
  out["duration_s"] = r6(traj.duration());
  out["samples"] = traj.size();
  out["sample_dt_s"] = ext == ".csv" ? json(nullptr) : json(dt);
  json ranges = json::object();
  for (int k = 0; k < robot.dof(); ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& q : traj.positions) {
      lo = std::min(lo, q[k]);
      hi = std::max(hi, q[k]);
    }
    const Joint& j = robot.joints[std::size_t(robot.actuated_joints[std::size_t(k)])];
    ranges[j.name + "_" + displayUnit(j)] = json::array({r6(siToDisplay(j, lo)), r6(siToDisplay(j, hi))});
  }
  out["joint_ranges"] = ranges;
  return out;
}

json describeCell(const std::filesystem::path& file, const DescribeOptions& options, double dt) {
  const CellConfig cell = loadCellConfig(file);
  std::vector<RobotModel> robots;
  RobotLoadOptions load;
  load.search_roots = options.package_roots;
  for (const RobotConfig& r : cell.robots) robots.push_back(loadRobotModel(r.urdf, load));
  validateCellAgainstRobots(cell, robots);

  json out;
  out["kind"] = "cell";
  out["file"] = file.string();
  out["name"] = cell.name;
  out["safety_margin_m"] = cell.safety_margin_m;
  json scans = json::array();
  for (const ScanInput& s : cell.scans) scans.push_back(describeScan(s.file, options));
  out["scans"] = scans;
  json rs = json::array();
  for (std::size_t i = 0; i < cell.robots.size(); ++i) {
    json d = describeRobot(robots[i]);
    d["cell_name"] = cell.robots[i].name;
    d["rough_base"] = pose(cell.robots[i].base);
    d["has_joint_guess"] = cell.robots[i].has_joint_guess;
    rs.push_back(d);
  }
  out["robots"] = rs;
  json clamps = json::array();
  for (const ClampConfig& c : cell.clamps) {
    clamps.push_back({{"name", c.name}, {"robot", c.robot}, {"link", c.link}, {"model", c.model},
                      {"pose_in_link", pose(c.pose)}});
  }
  out["clamps"] = clamps;
  json programs = json::array();
  for (const ProgramConfig& p : cell.programs) {
    const int ri = cell.robotIndex(p.robot);
    json d = describeProgram(p.file, robots[std::size_t(ri)], dt);
    d["cell_name"] = p.name;
    programs.push_back(d);
  }
  out["programs"] = programs;
  json stages = json::object();
  for (const auto& [name, params] : cell.stages) stages[name] = params.empty() ? "defaults" : "set";
  out["stages"] = stages;
  json ext = json::array();
  for (const auto& [name, node] : cell.extensions) ext.push_back(name);
  out["sections_for_synth"] = ext;
  return out;
}

}  // namespace twin::app
