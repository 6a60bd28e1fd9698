#include "twin/app/internal/synth_truth.h"

#include <nlohmann/json.hpp>

#include "twin/app/internal/json_geometry.h"
#include "twin/app/internal/yaml_emit.h"
#include "twin/core/config_node.h"
#include "twin/core/mesh_io.h"

namespace twin::app {
namespace {

using json = nlohmann::ordered_json;

json vec(const Eigen::Vector3d& v) { return vec3Json(v); }
// Relative to the output folder when they share more than the root (the cell and its scans move
// together with the project); absolute otherwise.
std::string relativeTo(const std::filesystem::path& p, const std::filesystem::path& folder) {
  const std::filesystem::path abs = std::filesystem::absolute(p).lexically_normal();
  auto a = abs.begin();
  auto f = folder.begin();
  int shared = 0;
  for (; a != abs.end() && f != folder.end() && *a == *f; ++a, ++f) ++shared;
  if (shared <= 1) return abs.generic_string();
  return abs.lexically_relative(folder).generic_string();
}

}  // namespace

std::string truthStateJson(const CellConfig& cell, const std::vector<RobotModel>& robots, const sim::CellScene& scene,
                           std::uint64_t seed) {
  json doc;
  doc["cell"] = cell.name;
  doc["seed"] = seed;
  json rs = json::array();
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const RobotModel& model = robots[r];
    json joints = json::object();
    for (int k = 0; k < model.dof(); ++k) {
      const Joint& j = model.joints[std::size_t(model.actuated_joints[std::size_t(k)])];
      const double v = scene.robots[r].q[k];
      if (j.type == JointType::kPrismatic) {
        joints[j.name] = {{"m", v}, {"mm", v * 1e3}};
      } else {
        joints[j.name] = {{"rad", v}, {"deg", v * 180.0 / M_PI}};
      }
    }
    rs.push_back({{"name", scene.robots[r].name},
                  {"urdf", std::filesystem::absolute(cell.robots[r].urdf).lexically_normal().string()},
                  {"T_world_base", matrixJson(scene.robots[r].T_world_base)},
                  {"base", poseJson(scene.robots[r].T_world_base)},
                  {"joints", joints},
                  {"unobservable_joints", json::array()}});
  }
  doc["robots"] = rs;
  json clamps = json::array();
  for (const auto& c : scene.clamps) {
    clamps.push_back({{"name", c.name}, {"robot", c.robot}, {"link", c.link}, {"T_world_clamp", matrixJson(c.T_world_clamp)}});
  }
  doc["clamps"] = clamps;
  return doc.dump(1) + "\n";
}

std::string truthHarnessJson(const sim::CellScene& scene, const std::filesystem::path& folder) {
  json hs = json::array();
  std::filesystem::create_directories(folder / "truth" / "meshes");
  for (const auto& h : scene.harnesses) {
    json branches = json::array();
    for (const auto& b : h.branches) {
      json cl = json::array();
      for (const auto& p : b.centerline) cl.push_back(vec(p));
      branches.push_back({{"centerline", cl}, {"radius", b.radius}});
    }
    json ends = json::array(), junctions = json::array();
    for (const auto& p : h.ends) ends.push_back(vec(p));
    for (const auto& p : h.junctions) junctions.push_back(vec(p));
    const std::string mesh = "meshes/harness_" + std::to_string(h.id) + ".stl";
    exportMesh(h.mesh, folder / "truth" / mesh);
    json d = {{"id", h.id},
              {"name", h.name},
              {"kind", h.kind == sim::HarnessSpec::Kind::kStatic ? "static" : "dynamic"},
              {"branched", h.branched},
              {"robot", h.robot},
              {"parent_links", h.parent_links},
              {"clamps", h.clamps},
              {"length_m", h.length_m},
              {"branches", branches},
              {"ends", ends},
              {"junctions", junctions},
              {"mesh", mesh}};
    if (h.kind == sim::HarnessSpec::Kind::kDynamic) {
      d["rope"] = {{"settled", h.settled}, {"settle_time_s", h.settle_time_s}, {"stretch", h.stretch},
                   {"max_node_speed_m_per_s", h.max_node_speed_m_per_s}};
    }
    hs.push_back(d);
  }
  for (std::size_t i = 0; i < scene.clamps.size(); ++i) {
    exportMesh(scene.clamps[i].mesh, folder / "truth" / "meshes" / ("clamp_" + std::to_string(i) + ".stl"));
  }
  return json({{"harnesses", hs}}).dump(1) + "\n";
}

std::string synthCellYaml(const CellConfig& cell, const std::vector<std::string>& scan_files,
                          const std::filesystem::path& final_folder) {
  std::string y = "# Written by twin synth from " + cell.file.filename().string() +
                  ". The truth of this cell is in truth/, not here.\n";
  y += "cell: " + yamlScalar(cell.name) + "\n";
  y += "seed: " + std::to_string(cell.seed) + "\n";
  y += "safety_margin_m: " + yamlNumber(cell.safety_margin_m) + "\n";
  y += "scans:\n";
  for (const auto& s : scan_files) y += "  - " + yamlScalar(s) + "\n";
  y += "robots:\n";
  for (const auto& r : cell.robots) {
    y += "  - name: " + yamlScalar(r.name) + "\n";
    y += "    urdf: " + yamlScalar(relativeTo(r.urdf, final_folder)) + "\n";
    y += "    base: " + yamlPose(r.base) + "\n";
    if (r.has_joint_guess) {
      y += "    joint_guess_deg: {";
      for (std::size_t i = 0; i < r.joint_guess_deg.size(); ++i) {
        y += (i ? ", " : "") + yamlScalar(r.joint_guess_deg[i].joint) + ": " + yamlNumber(r.joint_guess_deg[i].value);
      }
      y += "}\n";
    }
  }
  if (!cell.clamps.empty()) {
    y += "clamps:\n";
    for (const auto& c : cell.clamps) {
      y += "  - name: " + yamlScalar(c.name) + "\n    robot: " + yamlScalar(c.robot) + "\n    link: " + yamlScalar(c.link) + "\n";
      y += "    model: " + yamlScalar(c.model_file.empty() ? c.model : relativeTo(c.model_file, final_folder)) + "\n";
      y += "    pose: " + yamlPose(c.pose) + "\n";
    }
  }
  if (!cell.programs.empty()) {
    y += "programs:\n";
    for (const auto& p : cell.programs) {
      y += "  - name: " + yamlScalar(p.name) + "\n    robot: " + yamlScalar(p.robot) + "\n    file: " +
           yamlScalar(relativeTo(p.file, final_folder)) + "\n";
    }
  }
  if (!cell.stages.empty()) {
    y += "stages:";
    for (const auto& [name, params] : cell.stages) {
      y += "\n  " + yamlScalar(name) + ":";
      const std::string body = yamlNode(params.node(), 4);
      y += body.empty() ? " {}" : body;
    }
    y += "\n";
  }
  return y;
}

}  // namespace twin::app
