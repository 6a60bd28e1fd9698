#include "twin/app/internal/eval_cables.h"

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "reconstruction/accuracy_metrics.h"
#include "reconstruction/cable_curve_metrics.h"
#include "twin/app/internal/json_input.h"

namespace twin::app {
namespace {

using Json = nlohmann::ordered_json;

std::vector<Eigen::Vector3d> readPoints(const JsonAt& a, std::size_t min_size) {
  a.requireArray();
  if (a.size() < min_size) a.fail("at least " + std::to_string(min_size) + " points");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(a[i].vector3());
  return out;
}

struct TruthCable {
  std::vector<Eigen::Vector3d> centerline;
  double length_m = 0.0;
};

}  // namespace

CableSection evalCableSection(const std::filesystem::path& cables_file, const std::filesystem::path& truth_file) {
  const Json truth_doc = readJsonFile(truth_file);
  const JsonAt truth_root(truth_doc, truth_file.string());
  std::map<std::string, TruthCable> truth;
  std::vector<std::string> truth_order;
  const JsonAt truth_list = truth_root["cables"];
  for (std::size_t i = 0; i < truth_list.size(); ++i) {
    const JsonAt c = truth_list[i];
    TruthCable t;
    t.centerline = readPoints(c["centerline"], 2);
    t.length_m = c["length_m"].positiveNumber();
    const std::string name = c["name"].string();
    if (!truth.emplace(name, std::move(t)).second) c["name"].fail("a cable name not used before in the file");
    truth_order.push_back(name);
  }

  const Json doc = readJsonFile(cables_file);
  const JsonAt root(doc, cables_file.string());
  CableSection out;
  std::set<std::string> described;
  const JsonAt list = root["cables"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const JsonAt c = list[i];
    const std::string name = c["name"].string();
    const auto it = truth.find(name);
    if (it == truth.end()) c["name"].fail("a cable of the truth (" + truth_file.filename().string() + ")");
    const std::optional<JsonAt> curves = c.find("curves");
    if (!curves) continue;  // not found (the file says why)
    described.insert(name);
    for (std::size_t k = 0; k < curves->size(); ++k) {
      const JsonAt curve = (*curves)[k];
      const std::vector<Eigen::Vector3d> samples = readPoints(curve["samples"], 2);
      const CurveTruthDistance d = curveTruthDistance(samples, it->second.centerline);
      const double length_mm = curve["length_mm"].nonNegativeNumber();
      const double truth_mm = it->second.length_m * 1e3;
      Json e;
      e["name"] = name;
      e["method"] = curve["method"].string();
      e["smoothness_per_mm"] = curve["smoothness_per_mm"].nonNegativeNumber();
      e["length_mm"] = length_mm;
      e["length_truth_mm"] = truth_mm;
      e["length_error_rel"] = (length_mm - truth_mm) / truth_mm;
      e["chamfer_mm"] = curve["chamfer_mm"].nonNegativeNumber();
      e["truth_distance_mm"] = {{"mean", d.mean_mm}, {"max", d.max_mm}};
      out.cables.push_back(e);
    }
  }
  for (const std::string& name : truth_order) {
    if (!described.count(name)) out.not_found.push_back(name);
  }
  const std::optional<JsonAt> reg = root.find("registration");
  const std::optional<JsonAt> truth_T = truth_root.find("T_before_after");
  if (reg && truth_T) {
    const Eigen::Isometry3d found = (*reg)["T_before_after"].rigidPose();
    const PoseError e = poseError(truth_T->rigidPose(), found);
    out.registration = {{"method", (*reg)["method"].string()},
                        {"translation_error_mm", e.translation_m * 1e3},
                        {"rotation_error_deg", e.rotation_rad * 180.0 / std::numbers::pi}};
  }
  return out;
}

}  // namespace twin::app
