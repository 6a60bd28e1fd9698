#include "twin/core/program.h"

#include <stdexcept>

#include "twin/core/config_node.h"
#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin {
namespace {

constexpr double kMaxWait = 86400.0;  // s; a day, so that sampling a typo cannot exhaust memory

double readFraction(const ConfigNode& node) {
  const double f = node.asDouble();
  if (!(f > 0.0 && f <= 1.0)) {
    throw node.error("a fraction of the limit in (0, 1]", internal::formatForMessage(f));
  }
  return f;
}

std::vector<JointValue> readTargets(const ConfigNode& node, const RobotModel& robot) {
  node.requireMap();
  if (node.entries.empty()) throw node.error("at least one joint: value", "an empty map");
  return resolveJointValues(readJointDisplayMap(node), robot, node.file, node.path);
}

ProgramStep readStep(const ConfigNode& item, const RobotModel& robot, double default_velocity,
                     double default_acceleration) {
  item.requireMap();
  ProgramStep step;
  step.line = item.line;
  const ConfigNode* ptp = item.find("ptp");
  const ConfigNode* wait = item.find("wait");
  if (ptp && wait) {
    throw item.error("one motion per step (ptp or wait)", "both ptp and wait");
  }
  if (!ptp && !wait) {
    throw InputError(item.file, item.where(), item.path, "a step with ptp: or wait:",
                     item.entries.empty() ? std::string("an empty step")
                                          : "the key " + internal::quoteForMessage(item.entries[0].first));
  }
  if (ptp) {
    item.checkKnownKeys({"ptp", "velocity", "acceleration", "label"});
    step.kind = ProgramStep::Kind::kPtp;
    step.target = readTargets(*ptp, robot);
    step.velocity_fraction = default_velocity;
    step.acceleration_fraction = default_acceleration;
    if (const ConfigNode* v = item.find("velocity")) step.velocity_fraction = readFraction(*v);
    if (const ConfigNode* a = item.find("acceleration")) {
      step.acceleration_fraction = readFraction(*a);
    }
  } else {
    item.checkKnownKeys({"wait", "label"});
    step.kind = ProgramStep::Kind::kWait;
    step.wait_s = wait->asDouble();
    if (!(step.wait_s >= 0.0 && step.wait_s <= kMaxWait)) {
      throw wait->error("a wait in seconds within [0, 86400]",
                        internal::formatForMessage(step.wait_s) + " s");
    }
  }
  if (const ConfigNode* label = item.find("label")) step.label = label->asString();
  return step;
}

}  // namespace

Program parseProgram(const std::string& yaml_text, const std::string& file,
                     const RobotModel& robot, const std::string& expected_robot) {
  const ConfigNode root = parseYamlText(yaml_text, file);
  if (!root.isMap()) {
    throw root.error("a program: a map with the keys program and steps", root.describe());
  }
  root.checkKnownKeys(
      {"program", "robot", "description", "velocity", "acceleration", "start_deg", "steps"});
  Program program;
  program.source_file = file;
  program.joint_names = robot.jointNames();
  program.name = root.at("program").asString();
  if (const ConfigNode* r = root.find("robot")) {
    program.robot = r->asString();
    if (!expected_robot.empty() && program.robot != expected_robot) {
      throw r->error("the robot the cell assigns this program to, " +
                         internal::quoteForMessage(expected_robot),
                     internal::quoteForMessage(program.robot));
    }
  }
  if (const ConfigNode* d = root.find("description")) {
    program.description = d->isNull() ? std::string() : d->asString();
  }
  double default_velocity = 1.0, default_acceleration = 1.0;
  if (const ConfigNode* v = root.find("velocity")) default_velocity = readFraction(*v);
  if (const ConfigNode* a = root.find("acceleration")) default_acceleration = readFraction(*a);
  if (const ConfigNode* s = root.find("start_deg")) {
    s->requireMap();
    program.has_start = true;
    program.start = resolveJointValues(readJointDisplayMap(*s), robot, file, s->path);
  }
  const ConfigNode& steps = root.at("steps");
  steps.requireSequence();
  if (steps.items.empty()) throw steps.error("at least one step", "an empty list");
  program.steps.reserve(steps.items.size());
  for (const ConfigNode& item : steps.items) {
    program.steps.push_back(readStep(item, robot, default_velocity, default_acceleration));
  }
  return program;
}

Program loadProgram(const std::filesystem::path& file, const RobotModel& robot,
                    const std::string& expected_robot) {
  return parseProgram(internal::readTextFile(file), file.string(), robot, expected_robot);
}

Eigen::VectorXd programStart(const Program& program, const RobotModel& robot,
                             const Eigen::VectorXd& scan_state) {
  if (scan_state.size() != 0 && scan_state.size() != robot.dof()) {
    throw std::invalid_argument("programStart: scan_state has the wrong size");
  }
  if (program.joint_names != robot.jointNames()) {
    throw std::invalid_argument("programStart: program parsed for another robot");
  }
  Eigen::VectorXd base = scan_state.size() ? scan_state : neutralJointVector(robot);
  if (program.has_start) return applyJointValues(base, program.start);
  for (const auto& step : program.steps) {
    if (step.kind == ProgramStep::Kind::kPtp) return applyJointValues(base, step.target);
  }
  return base;
}

}  // namespace twin
