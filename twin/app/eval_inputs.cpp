#include "twin/app/internal/eval_inputs.h"

#include <set>

#include "twin/app/internal/json_input.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {

JointRecord readJoint(const std::string& name, const JsonAt& j) {
  JointRecord out;
  out.name = name;
  out.where = j.path();
  j.requireObject();
  if (auto rad = j.find("rad")) {
    out.value = rad->number();
    out.angular = true;
  } else if (auto m = j.find("m")) {
    out.value = m->number();
    out.angular = false;
  } else {
    j.fail("{\"rad\": angle} for a revolute joint or {\"m\": stroke} for a prismatic one");
  }
  return out;
}

RobotRecord readRobot(const JsonAt& r, StateFile kind) {
  RobotRecord out;
  out.where = r.path();
  r.requireObject();
  out.name = r["name"].string();
  if (out.name.empty()) r["name"].fail("a robot name");
  out.T_world_base = r["T_world_base"].rigidPose();
  for (const auto& [name, value] : r["joints"].items()) out.joints.push_back(readJoint(name, value));
  const JsonAt hidden = r["unobservable_joints"];
  for (std::size_t i = 0; i < hidden.size(); ++i) out.unobservable_joints.push_back(hidden[i].string());
  if (kind == StateFile::kFit) out.time_s = r["time_s"].nonNegativeNumber();
  return out;
}

CenterlineBranch readBranch(const JsonAt& b) {
  CenterlineBranch out;
  const JsonAt line = b["centerline"];
  const JsonAt radius = b["radius"];
  if (line.size() == 0) line.fail("at least one centerline sample [x, y, z]");
  if (radius.size() != line.size()) {
    radius.fail("one radius per centerline sample (" + std::to_string(line.size()) + ")",
                std::to_string(radius.size()) + " radii");
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    out.centerline.push_back(line[i].vector3());
    out.radius.push_back(radius[i].positiveNumber());
  }
  return out;
}

std::size_t countPoints(const JsonAt& list) {
  for (std::size_t i = 0; i < list.size(); ++i) list[i].vector3();  // each a point
  return list.size();
}

HarnessRecord readHarness(const JsonAt& h, HarnessSource source, const std::filesystem::path& folder) {
  HarnessRecord out;
  out.where = h.path();
  h.requireObject();
  out.id = h["id"].integer();
  if (source == HarnessSource::kTruth) out.name = h["name"].string();
  out.kind = h["kind"].string();
  if (out.kind != "static" && out.kind != "dynamic") h["kind"].fail("\"static\" or \"dynamic\"");
  out.branched = h["branched"].boolean();
  const JsonAt branches = h["branches"];
  // A twin's harness without branches was not reconstructed (its reason is in `failure`) or is a
  // static piece described by its hull only: it has no centerline to be scored by (the caller
  // leaves it out). The truth always has one.
  if (branches.size() == 0 && source == HarnessSource::kTruth) branches.fail("at least one branch");
  for (std::size_t i = 0; i < branches.size(); ++i) out.branches.push_back(readBranch(branches[i]));
  out.ends = countPoints(h["ends"]);
  out.junctions = countPoints(h["junctions"]);
  if (auto mesh = h.find("mesh")) {
    const std::filesystem::path p = mesh->string();
    if (p.empty()) mesh->fail("a mesh file path");
    out.mesh = p.is_absolute() ? p : folder / p;
  }
  return out;
}

}  // namespace

std::vector<RobotRecord> readRobotStates(const std::filesystem::path& file, StateFile kind) {
  const nlohmann::ordered_json doc = readJsonFile(file);
  const JsonAt root(doc, file.string());
  const JsonAt robots = root["robots"];
  std::vector<RobotRecord> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    out.push_back(readRobot(robots[i], kind));
    if (!names.insert(out.back().name).second) {
      robots[i]["name"].fail("a robot name not used before in the file", "\"" + out.back().name + "\" again");
    }
  }
  return out;
}

HarnessFile readHarnessFile(const std::filesystem::path& file, HarnessSource source) {
  const nlohmann::ordered_json doc = readJsonFile(file);
  const JsonAt root(doc, file.string());
  HarnessFile out;
  std::optional<JsonAt> list = source == HarnessSource::kTruth ? std::optional<JsonAt>(root["harnesses"])
                                                                : root.find("harnesses");
  if (list) {
    out.harnesses.emplace();
    std::set<std::int64_t> ids;
    for (std::size_t i = 0; i < list->size(); ++i) {
      HarnessRecord h = readHarness((*list)[i], source, file.parent_path());
      if (!ids.insert(h.id).second) {
        (*list)[i]["id"].fail("a harness id not used before in the file", std::to_string(h.id) + " again");
      }
      if (!h.branches.empty()) out.harnesses->push_back(std::move(h));
    }
  }
  if (source == HarnessSource::kTwin) {
    if (auto timing = root.find("timing_s")) {
      for (const auto& [stage, seconds] : timing->items()) out.timing_s.emplace_back(stage, seconds.nonNegativeNumber());
    }
  }
  return out;
}

}  // namespace twin::app
