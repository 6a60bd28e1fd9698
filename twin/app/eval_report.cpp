#include "twin/app/eval_report.h"

#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "reconstruction/accuracy_metrics.h"
#include "twin/app/internal/eval_cables.h"
#include "twin/app/internal/eval_sections.h"
#include "twin/core/error.h"

namespace twin::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// An output (or truth file) is there when a regular file exists; anything else at that name is an
// error rather than "the stage did not run".
bool present(const fs::path& file) {
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (!fs::exists(st)) return false;
  if (!fs::is_regular_file(st)) throw InputError(file.string(), "", "file", "a regular file", "something else");
  return true;
}

void requireTruth(const fs::path& truth_file, const fs::path& output) {
  if (!present(truth_file)) {
    throw InputError(truth_file.string(), "", "file", "the truth for " + output.filename().string(),
                     "no such file");
  }
}

const RobotRecord& truthRobotFor(const RobotRecord& found, const fs::path& fit_file,
                                 const std::vector<RobotRecord>& truth) {
  std::string names;
  for (const RobotRecord& t : truth) {
    if (t.name == found.name) return t;
    names += (names.empty() ? "" : ", ") + t.name;
  }
  throw InputError(fit_file.string(), found.where + ".name", "",
                   "a robot of the truth (" + (names.empty() ? std::string("none") : names) + ")",
                   "\"" + found.name + "\"");
}

Json robotEntry(const RobotRecord& found, const fs::path& fit_file, const RobotRecord& truth) {
  std::map<std::string, const JointRecord*> found_joints;
  for (const JointRecord& j : found.joints) found_joints[j.name] = &j;
  std::set<std::string> truth_names;
  for (const JointRecord& j : truth.joints) truth_names.insert(j.name);

  for (const JointRecord& j : found.joints) {
    if (!truth_names.count(j.name)) {
      throw InputError(fit_file.string(), j.where, "", "a joint of robot " + truth.name + " in the truth",
                       "a joint the truth lacks");
    }
  }
  // Unobservable: what the truth or the fit says (DESIGN.md "Measuring"). Both must name joints.
  std::set<std::string> hidden;
  for (std::size_t k = 0; k < found.unobservable_joints.size(); ++k) {
    if (!truth_names.count(found.unobservable_joints[k])) {
      throw InputError(fit_file.string(), found.where + ".unobservable_joints[" + std::to_string(k) + "]", "",
                       "a joint of robot " + truth.name, "\"" + found.unobservable_joints[k] + "\"");
    }
    hidden.insert(found.unobservable_joints[k]);
  }
  hidden.insert(truth.unobservable_joints.begin(), truth.unobservable_joints.end());

  std::vector<JointComparison> angular;
  std::vector<std::pair<std::string, double>> linear_mm;
  Json unobservable = Json::array();
  for (const JointRecord& t : truth.joints) {
    if (hidden.count(t.name)) {
      unobservable.push_back(t.name);
      continue;
    }
    const auto it = found_joints.find(t.name);
    if (it == found_joints.end()) {
      throw InputError(fit_file.string(), found.where + ".joints", t.name,
                       "a value for every observable joint of the truth", "none");
    }
    const JointRecord& f = *it->second;
    if (f.angular != t.angular) {
      throw InputError(fit_file.string(), f.where, "", t.angular ? "an angle {\"rad\": ...}" : "a stroke {\"m\": ...}",
                       t.angular ? "a stroke" : "an angle");
    }
    if (t.angular) {
      angular.push_back({t.name, t.value, f.value});
    } else {
      linear_mm.emplace_back(t.name, (f.value - t.value) * 1000.0);
    }
  }

  Json out;
  out["name"] = found.name;
  const JointErrorStats stats = jointErrorStats(angular, {});
  Json deg;
  if (stats.median_abs_deg) deg["median"] = *stats.median_abs_deg;
  if (stats.max_abs_deg) deg["max"] = *stats.max_abs_deg;
  deg["per_joint"] = Json::object();
  for (const auto& [name, e] : stats.per_joint_deg) deg["per_joint"][name] = e;
  out["joint_error_deg"] = deg;
  // The error above is modulo a turn, as the scan sees a joint; a multi-turn joint (a wrist roll of
  // +-350 deg) fitted a whole turn away is still another robot state for its dress pack, which a
  // simulation starting from it winds round the link. Whole turns between found and truth, beyond
  // the wrapped error, per joint that has any.
  Json turns = Json::object();
  for (const JointComparison& j : angular) {
    const double raw_deg = (j.found_rad - j.truth_rad) * kRadToDeg;
    const long n = std::lround((raw_deg - wrapAngleDeg(raw_deg)) / 360.0);
    if (n != 0) turns[j.joint] = n;
  }
  out["joint_turns_off"] = turns;
  if (!linear_mm.empty()) {  // prismatic joints, if the robot has any
    std::vector<double> magnitudes;
    Json mm;
    for (const auto& [name, e] : linear_mm) magnitudes.push_back(std::abs(e));
    const auto s = summarize(magnitudes);
    mm["median"] = s->median;
    mm["max"] = s->max;
    mm["per_joint"] = Json::object();
    for (const auto& [name, e] : linear_mm) mm["per_joint"][name] = e;
    out["joint_error_mm"] = mm;
  }
  const PoseError pose = poseError(truth.T_world_base, found.T_world_base);
  out["base_translation_error_mm"] = pose.translation_m * 1000.0;
  out["base_rotation_error_deg"] = pose.rotation_rad * kRadToDeg;
  out["unobservable_joints"] = unobservable;
  return out;
}

// Every figure to 10 significant digits: far more than any of them measures, and without the
// last-bit noise of the arithmetic (4.999999999999999 -> 5). Locale-independent and deterministic.
void roundFigures(Json& j) {
  if (j.is_number_float()) {
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, j.get<double>(), std::chars_format::general, 10).ptr;
    double v = 0.0;
    std::from_chars(buffer, end, v);
    j = v;
  } else if (j.is_structured()) {
    for (Json& child : j) roundFigures(child);
  }
}

}  // namespace

Json evalFitSection(const std::vector<RobotRecord>& fit, const fs::path& fit_file,
                    const std::vector<RobotRecord>& truth) {
  Json robots = Json::array();
  std::set<std::string> fitted;
  for (const RobotRecord& r : fit) {
    robots.push_back(robotEntry(r, fit_file, truthRobotFor(r, fit_file, truth)));
    fitted.insert(r.name);
  }
  Json missing = Json::array();
  for (const RobotRecord& t : truth) {
    if (!fitted.count(t.name)) missing.push_back(t.name);
  }
  Json out;
  out["robots"] = robots;
  out["robots_not_fitted"] = missing;
  return out;
}

std::string evaluateOutputs(const fs::path& out_dir, const fs::path& truth_dir, const EvalParams& params) {
  if (!fs::is_directory(out_dir)) {
    throw InputError(out_dir.string(), "", "OUT", "the folder of a pipeline run", "no such folder");
  }
  if (!fs::is_directory(truth_dir)) {
    throw InputError(truth_dir.string(), "", "--truth", "the truth/ folder of twin synth", "no such folder");
  }
  const fs::path fit_file = out_dir / "fit.json";
  const fs::path segmentation_file = out_dir / "segmentation.ply";
  const fs::path twin_file = out_dir / "twin.json";
  const fs::path state_file = truth_dir / "state.json";
  const fs::path labels_file = truth_dir / "labels.ply";
  const fs::path harness_file = truth_dir / "harness.json";

  Json doc = Json::object();
  Json timing = Json::object();

  if (present(fit_file)) {
    const std::vector<RobotRecord> fit = readRobotStates(fit_file, StateFile::kFit);
    requireTruth(state_file, fit_file);
    doc["fit"] = evalFitSection(fit, fit_file, readRobotStates(state_file, StateFile::kTruth));
    double seconds = 0.0;
    for (const RobotRecord& r : fit) seconds += r.time_s.value_or(0.0);
    timing["fit"] = seconds;
  }

  std::optional<HarnessFile> twin;
  if (present(twin_file)) twin = readHarnessFile(twin_file, HarnessSource::kTwin);
  bool found_meshes = false;
  if (twin && twin->harnesses) {
    for (const HarnessRecord& h : *twin->harnesses) found_meshes = found_meshes || h.mesh.has_value();
  }

  // labels.ply can hold every point of every station: read it once, only when a section needs it.
  const bool segmentation_ran = present(segmentation_file);
  std::optional<PointCloud> labels;
  if (segmentation_ran || found_meshes) {
    requireTruth(labels_file, segmentation_ran ? segmentation_file : twin_file);
    labels = readTruthLabels(labels_file);
  }
  if (segmentation_ran) doc["segmentation"] = evalSegmentationSection(segmentation_file, *labels, labels_file);

  if (twin && twin->harnesses) {
    requireTruth(harness_file, twin_file);
    const HarnessFile truth = readHarnessFile(harness_file, HarnessSource::kTruth);
    HarnessSection section = evalHarnessSection(*truth.harnesses, *twin->harnesses, twin_file,
                                                labels ? &*labels : nullptr, params);
    doc["harnesses"] = std::move(section.harnesses);
    doc["found_harnesses_unmatched"] = std::move(section.unmatched_found);
  }

  // Before/after cables (twin cables) against the cable truth of a before/after cell.
  const fs::path cables_file = out_dir / "cables.json";
  if (present(cables_file)) {
    const fs::path cable_truth = truth_dir / "cables.json";
    requireTruth(cable_truth, cables_file);
    CableSection section = evalCableSection(cables_file, cable_truth);
    doc["cables"] = std::move(section.cables);
    doc["cables_not_found"] = std::move(section.not_found);
    if (!section.registration.is_null()) doc["cable_registration"] = std::move(section.registration);
  }

  if (twin) {
    for (const auto& [stage, seconds] : twin->timing_s) {
      if (stage == "fit" && timing.contains("fit")) continue;  // fit.json's own times win
      timing[stage] = seconds;
    }
  }
  if (!timing.empty()) doc["timing_s"] = timing;
  roundFigures(doc);
  return doc.dump(2) + "\n";
}

}  // namespace twin::app
