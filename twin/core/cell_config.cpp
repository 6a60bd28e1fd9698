#include "twin/core/cell_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin {
namespace fs = std::filesystem;
using internal::quoteForMessage;

// ---- StageParams ---------------------------------------------------------------------------

StageParams::StageParams(std::string stage, const ConfigNode& node) : stage_(std::move(stage)) {
  if (node.isNull()) {
    node_ = node;
    node_.kind = ConfigNode::Kind::kMap;
    return;
  }
  node.requireMap();
  for (const auto& [key, value] : node.entries) {
    bool ok = value.isScalar() || value.isNull();
    if (value.isSequence()) {
      ok = std::all_of(value.items.begin(), value.items.end(),
                       [](const ConfigNode& item) { return item.isScalar(); });
    }
    if (!ok) throw value.error("a value or a list of values", value.describe());
  }
  node_ = node;
}

const ConfigNode* StageParams::find(std::string_view key) const {
  if (!node_.isMap()) return nullptr;
  const ConfigNode* n = node_.find(key);
  return (n && !n->isNull()) ? n : nullptr;
}

bool StageParams::has(std::string_view key) const { return find(key) != nullptr; }

long StageParams::line(std::string_view key) const {
  const ConfigNode* n = find(key);
  return n ? n->line : 0;
}

double StageParams::getDouble(std::string_view key, double fallback) const {
  const ConfigNode* n = find(key);
  return n ? n->asDouble() : fallback;
}

std::int64_t StageParams::getInt(std::string_view key, std::int64_t fallback) const {
  const ConfigNode* n = find(key);
  return n ? n->asInt() : fallback;
}

bool StageParams::getBool(std::string_view key, bool fallback) const {
  const ConfigNode* n = find(key);
  return n ? n->asBool() : fallback;
}

std::string StageParams::getString(std::string_view key, const std::string& fallback) const {
  const ConfigNode* n = find(key);
  return n ? n->asString() : fallback;
}

std::vector<double> StageParams::getDoubles(std::string_view key,
                                            const std::vector<double>& fallback) const {
  const ConfigNode* n = find(key);
  return n ? n->asDoubles() : fallback;
}

void StageParams::checkKnownKeys(std::initializer_list<std::string_view> known) const {
  if (node_.isMap()) node_.checkKnownKeys(known);
}

InputError StageParams::error(std::string_view key, const std::string& expected,
                              const std::string& found) const {
  if (const ConfigNode* n = find(key)) return n->error(expected, found);
  return InputError(node_.file, node_.line ? lineRef(node_.line) : "",
                    "stages." + stage_ + "." + std::string(key), expected, found);
}

// ---- CellConfig ----------------------------------------------------------------------------

const std::vector<std::string>& cellExtensionSections() {
  static const std::vector<std::string> kSections = {"environment", "harnesses", "scanner",
                                                     "scanner_stations", "noise", "truth"};
  return kSections;
}

int CellConfig::robotIndex(const std::string& robot) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].name == robot) return int(i);
  }
  return -1;
}

StageParams CellConfig::stage(const std::string& stage_name) const {
  auto it = stages.find(stage_name);
  return it == stages.end() ? StageParams() : it->second;
}

const ConfigNode* CellConfig::extension(const std::string& section) const {
  auto it = extensions.find(section);
  return it == extensions.end() ? nullptr : &it->second;
}

void CellConfig::checkKnownStages(std::initializer_list<std::string_view> known) const {
  // std::map is sorted by name; report the unknown stage that comes first in the file.
  const StageParams* first = nullptr;
  for (const auto& [stage_name, params] : stages) {
    if (std::find(known.begin(), known.end(), stage_name) != known.end()) continue;
    if (!first || params.keyLine() < first->keyLine()) first = &params;
  }
  if (!first) return;
  std::string list;
  for (auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  throw InputError(file.string(), lineRef(first->keyLine()), "stages." + first->stage(),
                   "one of the stages " + list, "the unknown stage " + quoteForMessage(first->stage()));
}

namespace {

fs::path resolvePath(const fs::path& folder, const ConfigNode& node) {
  const std::string text = node.asString();
  fs::path p(text);
  if (p.is_relative()) p = folder / p;
  return p.lexically_normal();
}

std::string requireName(const ConfigNode& entry, std::string_view key) {
  const ConfigNode& n = entry.at(key);
  std::string name = n.asString();
  return name;
}

// A name seen twice among robots, clamps or programs.
void checkUnique(std::map<std::string, long>& seen, const std::string& name, const ConfigNode& at,
                 const char* what) {
  auto [it, inserted] = seen.emplace(name, at.line);
  if (!inserted) {
    throw at.error(std::string("a unique ") + what + " name (" + quoteForMessage(name) + " is already used at " +
                       lineRef(it->second) + ")",
                   quoteForMessage(name));
  }
}

CropBox readCrop(const ConfigNode& node) {
  node.checkKnownKeys({"min", "max"});
  CropBox box;
  box.line = node.line;
  box.min = node.at("min").asVector3();
  box.max = node.at("max").asVector3();
  for (int i = 0; i < 3; ++i) {
    if (!(box.min[i] < box.max[i])) {
      throw node.at("max").error("max greater than min on every axis",
                                 "min " + internal::formatForMessage(box.min[i]) + " >= max " +
                                     internal::formatForMessage(box.max[i]) + " on axis " +
                                     "xyz"[i]);
    }
  }
  return box;
}

RobotConfig readRobot(const ConfigNode& entry, const fs::path& folder) {
  entry.requireMap();
  entry.checkKnownKeys({"name", "urdf", "base", "joint_guess_deg"});
  RobotConfig r;
  r.line = entry.line;
  r.name = requireName(entry, "name");
  const ConfigNode& urdf = entry.at("urdf");
  r.urdf = resolvePath(folder, urdf);
  r.urdf_line = urdf.line;
  if (const ConfigNode* base = entry.find("base")) r.base = readPose(*base);
  if (const ConfigNode* guess = entry.find("joint_guess_deg")) {
    r.has_joint_guess = true;
    r.joint_guess_deg = readJointDisplayMap(*guess);
  }
  return r;
}

ClampConfig readClamp(const ConfigNode& entry, const fs::path& folder) {
  entry.requireMap();
  entry.checkKnownKeys({"name", "robot", "link", "model", "pose"});
  ClampConfig c;
  c.line = entry.line;
  c.name = requireName(entry, "name");
  c.robot = requireName(entry, "robot");
  const ConfigNode& link = entry.at("link");
  c.link = link.asString();
  c.link_line = link.line;
  const ConfigNode& model = entry.at("model");
  c.model = model.asString();
  c.model_line = model.line;
  const bool is_path = c.model.find('/') != std::string::npos || c.model.ends_with(".yaml") ||
                       c.model.ends_with(".yml");
  if (is_path) c.model_file = resolvePath(folder, model);
  if (const ConfigNode* pose = entry.find("pose")) c.pose = readPose(*pose);
  return c;
}

ProgramConfig readProgramEntry(const ConfigNode& entry, const fs::path& folder) {
  entry.requireMap();
  entry.checkKnownKeys({"name", "file", "robot"});
  ProgramConfig p;
  p.line = entry.line;
  p.name = requireName(entry, "name");
  const ConfigNode& file = entry.at("file");
  p.file = resolvePath(folder, file);
  p.file_line = file.line;
  std::string ext = p.file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return char(std::tolower(ch)); });
  if (ext == ".yaml" || ext == ".yml") {
    p.format = ProgramConfig::Format::kYaml;
  } else if (ext == ".csv") {
    p.format = ProgramConfig::Format::kCsv;
  } else {
    throw file.error("a program file ending in .yaml, .yml or .csv", quoteForMessage(file.text));
  }
  if (const ConfigNode* robot = entry.find("robot")) p.robot = robot->asString();
  return p;
}

}  // namespace

CellConfig parseCellConfig(const std::string& yaml_text, const fs::path& file) {
  const ConfigNode root = parseYamlText(yaml_text, file.string());
  if (!root.isMap()) throw root.error("a cell: a map with the keys cell and robots", root.describe());
  std::vector<std::string> known = {"cell",  "description", "seed",     "safety_margin_m",
                                    "scans", "crop",        "robots",   "clamps",
                                    "programs", "stages"};
  for (const auto& s : cellExtensionSections()) known.push_back(s);
  root.checkKnownKeys(known);

  CellConfig cell;
  cell.file = file;
  cell.folder = file.parent_path();
  cell.name = root.at("cell").asString();
  cell.description = root.getString("description", "");
  if (const ConfigNode* seed = root.find("seed")) cell.seed = seed->asUint();
  if (const ConfigNode* margin = root.find("safety_margin_m")) {
    cell.safety_margin_m = margin->asDouble();
    if (cell.safety_margin_m < 0.0) {
      throw margin->error("a margin >= 0 m", internal::formatForMessage(cell.safety_margin_m));
    }
  }
  if (const ConfigNode* scans = root.find("scans")) {
    scans->requireSequence(true);
    for (const ConfigNode& s : scans->items) cell.scans.push_back({resolvePath(cell.folder, s), s.line});
  }
  if (const ConfigNode* crop = root.find("crop")) cell.crop = readCrop(*crop);

  const ConfigNode& robots = root.at("robots");
  robots.requireSequence();
  if (robots.items.empty()) throw robots.error("at least one robot", "an empty list");
  std::map<std::string, long> robot_names;
  for (const ConfigNode& entry : robots.items) {
    cell.robots.push_back(readRobot(entry, cell.folder));
    checkUnique(robot_names, cell.robots.back().name, entry.at("name"), "robot");
  }

  if (const ConfigNode* clamps = root.find("clamps")) {
    clamps->requireSequence(true);
    std::map<std::string, long> names;
    for (const ConfigNode& entry : clamps->items) {
      ClampConfig c = readClamp(entry, cell.folder);
      checkUnique(names, c.name, entry.at("name"), "clamp");
      if (cell.robotIndex(c.robot) < 0) {
        throw entry.at("robot").error("one of the cell's robots", "the unknown robot " + quoteForMessage(c.robot));
      }
      cell.clamps.push_back(std::move(c));
    }
  }

  if (const ConfigNode* programs = root.find("programs")) {
    programs->requireSequence(true);
    std::map<std::string, long> names;
    for (const ConfigNode& entry : programs->items) {
      ProgramConfig p = readProgramEntry(entry, cell.folder);
      checkUnique(names, p.name, entry.at("name"), "program");
      if (p.robot.empty()) {
        if (cell.robots.size() != 1) {
          throw InputError(entry.file, entry.where(), entry.path + ".robot",
                           "the robot that runs the program (the cell has " +
                               std::to_string(cell.robots.size()) + " robots)",
                           "no robot: key");
        }
        p.robot = cell.robots.front().name;
      } else if (cell.robotIndex(p.robot) < 0) {
        throw entry.at("robot").error("one of the cell's robots", "the unknown robot " + quoteForMessage(p.robot));
      }
      cell.programs.push_back(std::move(p));
    }
  }

  if (const ConfigNode* stages = root.find("stages")) {
    cell.stages_line = stages->line;
    if (!stages->isNull()) {
      stages->requireMap();
      for (const auto& [stage_name, params] : stages->entries) {
        cell.stages.emplace(stage_name, StageParams(stage_name, params));
      }
    }
  }

  for (const auto& section : cellExtensionSections()) {
    if (const ConfigNode* n = root.find(section)) cell.extensions.emplace(section, *n);
  }
  return cell;
}

CellConfig loadCellConfig(const fs::path& file) {
  return parseCellConfig(internal::readTextFile(file), file);
}

void validateCellAgainstRobots(const CellConfig& cell, const std::vector<RobotModel>& robots) {
  if (robots.size() != cell.robots.size()) {
    throw std::invalid_argument("validateCellAgainstRobots: one RobotModel per cell robot expected");
  }
  for (std::size_t i = 0; i < cell.robots.size(); ++i) jointGuess(cell, i, robots[i]);
  for (std::size_t ci = 0; ci < cell.clamps.size(); ++ci) {
    const ClampConfig& c = cell.clamps[ci];
    const int r = cell.robotIndex(c.robot);
    if (r < 0) throw InternalError("validateCellAgainstRobots: clamp on an unknown robot");
    const RobotModel& robot = robots[std::size_t(r)];
    if (robot.linkIndex(c.link) >= 0) continue;
    std::string links;
    for (const Link& l : robot.links) links += (links.empty() ? "" : ", ") + l.name;
    throw InputError(cell.file.string(), lineRef(c.link_line),
                     "clamps[" + std::to_string(ci) + "].link",
                     "a link of robot " + quoteForMessage(c.robot) + " (" + links + ")",
                     "the unknown link " + quoteForMessage(c.link));
  }
}

std::optional<Eigen::VectorXd> jointGuess(const CellConfig& cell, std::size_t index,
                                          const RobotModel& robot) {
  const RobotConfig& rc = cell.robots.at(index);
  if (!rc.has_joint_guess) return std::nullopt;
  const auto values = resolveJointValues(rc.joint_guess_deg, robot, cell.file.string(),
                                         "robots[" + std::to_string(index) + "].joint_guess_deg");
  return applyJointValues(neutralJointVector(robot), values);
}

}  // namespace twin
