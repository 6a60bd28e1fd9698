#include "twin/app/internal/segmentation_stage.h"

#include <nlohmann/json.hpp>

#include <set>

#include "twin/app/internal/eval_inputs.h"
#include "twin/app/internal/json_geometry.h"
#include "twin/core/clamp_model.h"
#include "twin/core/error.h"

namespace twin::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::vector<PosedRobot> posedRobotsFromFit(const fs::path& fit_json, const CellConfig& cell,
                                           const std::vector<RobotModel>& robots) {
  const std::vector<RobotRecord> records = readRobotStates(fit_json, StateFile::kFit);
  std::vector<PosedRobot> out;
  for (std::size_t r = 0; r < cell.robots.size(); ++r) {
    const RobotModel& model = robots[r];
    const RobotRecord* rec = nullptr;
    for (const RobotRecord& x : records) {
      if (x.name == cell.robots[r].name) rec = &x;
    }
    if (!rec) {
      throw InputError(fit_json.string(), "robots", "robots[].name",
                       "an entry for robot \"" + cell.robots[r].name + "\" of " + cell.file.filename().string(),
                       "none");
    }
    PosedRobot p;
    p.name = cell.robots[r].name;
    p.model = &model;
    p.T_world_base = rec->T_world_base;
    p.q = Eigen::VectorXd::Zero(model.dof());
    const std::vector<std::string> names = model.jointNames();
    for (int k = 0; k < model.dof(); ++k) {
      const JointRecord* j = nullptr;
      for (const JointRecord& x : rec->joints) {
        if (x.name == names[std::size_t(k)]) j = &x;
      }
      if (!j) {
        throw InputError(fit_json.string(), rec->where + ".joints", names[std::size_t(k)],
                         "a value for every actuated joint of " + model.name, "none");
      }
      const bool prismatic = model.joints[std::size_t(model.actuated_joints[std::size_t(k)])].type == JointType::kPrismatic;
      if (prismatic == j->angular) {
        throw InputError(fit_json.string(), j->where, prismatic ? "m" : "rad",
                         prismatic ? "a length {\"m\": ...} for a prismatic joint" : "an angle {\"rad\": ...}",
                         prismatic ? "an angle" : "a length");
      }
      p.q[k] = j->value;
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<HarnessClamp> cellClamps(const CellConfig& cell, const std::vector<RobotModel>& robots) {
  std::vector<HarnessClamp> out;
  std::vector<fs::path> roots = {cell.folder};
  for (const auto& r : defaultClampRoots()) roots.push_back(r);
  std::set<std::string> names;
  for (const ClampConfig& c : cell.clamps) {
    ClampModel model;
    try {
      model = loadClampModel(c.model_file.empty() ? c.model : c.model_file.string(), roots);
    } catch (const InputError& e) {
      throw InputError(cell.file.string(), lineRef(c.model_line), "clamps." + c.name + ".model", "a clamp model", e.what());
    }
    const int r = cell.robotIndex(c.robot);
    const int link = robots[std::size_t(r)].linkIndex(c.link);
    if (link < 0) {
      throw InputError(cell.file.string(), lineRef(c.link_line), "clamps." + c.name + ".link",
                       "a link of " + robots[std::size_t(r)].name, c.link);
    }
    out.push_back(clampFromModel(c.name, r, link, c.pose, model.mesh, model.bore_radius_m));
    names.insert(c.name);
  }
  for (std::size_t r = 0; r < robots.size(); ++r) {
    for (HarnessClamp& c : clampsFromRobot(robots[r], int(r))) {
      if (names.insert(c.name).second) out.push_back(std::move(c));
    }
  }
  return out;
}

SegmentationParams readSegmentationParams(const CellConfig& cell) {
  return segmentationParamsFrom(cell.stage("segmentation"));
}

PointCloud segmentationCloud(const PointCloud& scan, const SegmentationResult& result) {
  PointCloud out = labelledCloud(scan, result);
  // The truth's labels.ply carries no colour either; the scans keep it.
  out.colors.clear();
  out.intensity.clear();
  return out;
}

std::string segmentsJson(const CellConfig& cell, const std::vector<RobotModel>& robots,
                         const std::vector<HarnessClamp>& clamps, const SegmentationResult& result) {
  auto linkName = [&](int robot, int link) {
    return robots[std::size_t(robot)].links[std::size_t(link)].name;
  };
  auto clampJson = [&](int k) {
    const HarnessClamp& c = clamps[std::size_t(k)];
    return Json{{"name", c.name}, {"robot", cell.robots[std::size_t(c.robot)].name}, {"link", linkName(c.robot, c.link)}};
  };
  Json segments = Json::array();
  for (const HarnessSegment& s : result.segments) {
    Json j;
    j["id"] = s.id;
    j["kind"] = toString(s.kind);
    j["points"] = s.points;
    if (s.kind == HarnessSegment::Kind::kStatic) {
      j["robot"] = cell.robots[std::size_t(s.robot)].name;
      j["link"] = linkName(s.robot, s.link);
    } else {
      Json cl = Json::array(), links = Json::array();
      std::set<std::pair<int, int>> seen;
      for (int k : s.clamps) {
        cl.push_back(clampJson(k));
        const HarnessClamp& c = clamps[std::size_t(k)];
        if (seen.insert({c.robot, c.link}).second) {
          links.push_back(Json{{"robot", cell.robots[std::size_t(c.robot)].name}, {"link", linkName(c.robot, c.link)}});
        }
      }
      j["clamps"] = cl;
      j["links"] = links;
      j["unknown_ends"] = s.unknown_ends;
      if (!s.inferred_clamps.empty()) {
        Json inferred = Json::array();
        for (int k : s.inferred_clamps) inferred.push_back(clamps[std::size_t(k)].name);
        j["inferred_clamps"] = inferred;
      }
    }
    j["deflection_m"] = s.deflection_m;
    j["bounds"] = Json{{"min", vec3Json(s.bounds.min())}, {"max", vec3Json(s.bounds.max())}};
    segments.push_back(j);
  }
  Json clamp_list = Json::array();
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    Json c = clampJson(int(k));
    c["source"] = clamps[k].source == HarnessClamp::Source::kCell ? "cell" : "urdf";
    c["bore_radius_m"] = clamps[k].bore_radius_m;
    clamp_list.push_back(c);
  }
  Json planes = Json::array();
  for (const JointCuttingPlane& p : result.joint_planes) {
    const RobotModel& m = robots[std::size_t(p.robot)];
    planes.push_back(Json{{"robot", cell.robots[std::size_t(p.robot)].name},
                          {"joint", m.joints[std::size_t(p.joint)].name},
                          {"parent_link", linkName(p.robot, p.parent_link)},
                          {"child_link", linkName(p.robot, p.child_link)},
                          {"valid", p.valid},
                          {"placed", p.placed},
                          {"point", vec3Json(p.plane.point)},
                          {"x_axis", vec3Json(p.plane.x_axis)},
                          {"normal", vec3Json(p.plane.normal)}});
  }
  const SegmentationDiagnostics& d = result.diagnostics;
  Json labels = Json::object();
  for (int l = 0; l < 6; ++l) labels[toString(PointLabel(l))] = d.label_counts[l];
  Json doc;
  doc["cell"] = cell.name;
  doc["segments"] = segments;
  doc["clamps"] = clamp_list;
  doc["joint_planes"] = planes;
  doc["thresholds"] = Json{{"noise_sigma_m", d.noise_sigma_m},
                           {"point_spacing_m", d.point_spacing_m},
                           {"link_distance_m", d.link_distance_m},
                           {"touch_distance_m", d.touch_distance_m},
                           {"bridge_radius_m", d.bridge_radius_m},
                           {"static_gap_max_m", d.static_gap_max_m},
                           {"noise_min_points", d.noise_min_points},
                           {"deflection_threshold_m", d.deflection_threshold_m},
                           {"clamp_tolerance_m", d.clamp_tolerance_m},
                           {"clamp_reach_m", d.clamp_reach_m}};
  doc["counts"] = Json{{"points", d.points},
                       {"candidate_points", d.candidate_points},
                       {"near_points", d.near_points},
                       {"components", d.components},
                       {"labels", labels},
                       {"joint_planes_placed", d.joint_planes_placed},
                       {"points_moved_by_joint_planes", d.points_moved_by_joint_planes}};
  return doc.dump(1) + "\n";
}

}  // namespace twin::app
