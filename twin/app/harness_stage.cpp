#include "twin/app/internal/harness_stage.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "twin/core/error.h"

namespace twin::app {
namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A finite value in [lo, hi] (open at the ends flagged), at the key's line otherwise.
void readReal(const StageParams& s, const char* key, double& value, double lo, double hi, bool lo_open,
              const char* expected) {
  if (!s.has(key)) return;
  const double v = s.getDouble(key, value);
  if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo)) throw s.error(key, expected, number(v));
  value = v;
}

template <typename Int>
void readCount(const StageParams& s, const char* key, Int& value, std::int64_t min) {
  if (!s.has(key)) return;
  const std::int64_t v = s.getInt(key, std::int64_t(value));
  if (v < min || v > std::int64_t(1) << 40) {
    throw s.error(key, "an integer >= " + std::to_string(min), std::to_string(v));
  }
  value = Int(v);
}

// How far from the clamp origin segment points tell which side of the clamp the harness is on.
constexpr double kEndNeighbourhoodM = 0.15;

}  // namespace

HarnessReconstructionParams readReconstructionParams(const CellConfig& cell) {
  const StageParams s = cell.stage("reconstruction");
  s.checkKnownKeys({"neighbour_radius_m", "min_component_share", "obb_min_points", "obb_max_length_m",
                    "growth_distance_m", "growth_angle_deg", "gap_bridge_distance_m", "section_step_m", "min_section_points",
                    "ransac_iterations", "min_points", "ransac_inlier_threshold_m", "radius_knot_spacing_m",
                    "radius_confidence_z", "refinement_passes", "centerline_knot_spacing_m", "topology"});
  HarnessReconstructionParams p;
  p.seed = cell.seed;
  const double inf = INFINITY;
  readReal(s, "neighbour_radius_m", p.neighbour_radius_m, 0.0, inf, false, "a number >= 0 (0: from the point spacing)");
  readReal(s, "min_component_share", p.min_component_share, 0.0, 1.0, false, "a share in [0, 1]");
  readCount(s, "obb_min_points", p.obb_min_points, 1);
  readReal(s, "obb_max_length_m", p.obb_max_length_m, 0.0, inf, true, "a number > 0");
  readReal(s, "growth_distance_m", p.growth_distance_m, 0.0, inf, true, "a number > 0");
  readReal(s, "growth_angle_deg", p.growth_angle_deg, 0.0, 180.0, true, "an angle in (0, 180] degrees");
  readReal(s, "gap_bridge_distance_m", p.gap_bridge_distance_m, 0.0, inf, false, "a number >= 0 (0: no bridging)");
  readReal(s, "section_step_m", p.section_step_m, 0.0, inf, true, "a number > 0");
  readCount(s, "min_section_points", p.min_section_points, 3);
  readCount(s, "ransac_iterations", p.ransac_iterations, 1);
  readCount(s, "min_points", p.min_points, 1);
  readReal(s, "ransac_inlier_threshold_m", p.ransac_inlier_threshold_m, 0.0, inf, true, "a number > 0");
  readReal(s, "radius_knot_spacing_m", p.radius_knot_spacing_m, 0.0, inf, true, "a number > 0");
  readReal(s, "radius_confidence_z", p.radius_confidence_z, 0.0, inf, false, "a number >= 0");
  readCount(s, "refinement_passes", p.refinement_passes, 1);
  readReal(s, "centerline_knot_spacing_m", p.centerline_knot_spacing_m, 0.0, inf, true, "a number > 0");
  if (s.has("topology")) {
    const std::string t = s.getString("topology", "auto");
    using Topology = HarnessReconstructionParams::Topology;
    if (t == "auto") p.topology = Topology::kAuto;
    else if (t == "unbranched") p.topology = Topology::kUnbranched;
    else if (t == "branched") p.topology = Topology::kBranched;
    else throw s.error("topology", "auto, unbranched or branched", "\"" + t + "\"");
  }
  return p;
}

TwinMaterial readHarnessMaterial(const CellConfig& cell) {
  const StageParams s = cell.stage("harness");
  s.checkKnownKeys({"mass_per_m", "bending_stiffness_Nm2"});
  TwinMaterial m;
  readReal(s, "mass_per_m", m.mass_per_m, 0.0, INFINITY, true, "a mass per length > 0 (kg/m)");
  readReal(s, "bending_stiffness_Nm2", m.bending_stiffness_Nm2, 0.0, INFINITY, true, "a bending stiffness > 0 (N m^2)");
  return m;
}

std::vector<Eigen::Isometry3d> clampPoses(const std::vector<HarnessClamp>& clamps,
                                          const std::vector<std::vector<Eigen::Isometry3d>>& T_world_links) {
  std::vector<Eigen::Isometry3d> out;
  for (const HarnessClamp& c : clamps) {
    out.push_back(T_world_links.at(std::size_t(c.robot)).at(std::size_t(c.link)) * c.T_link_clamp);
  }
  return out;
}

std::vector<std::vector<std::size_t>> segmentPoints(const SegmentationResult& seg) {
  std::map<std::int32_t, std::size_t> slot;
  for (std::size_t k = 0; k < seg.segments.size(); ++k) slot[seg.segments[k].id] = k;
  std::vector<std::vector<std::size_t>> out(seg.segments.size());
  const auto is_harness = [](std::int32_t l) {
    return l == std::int32_t(PointLabel::kStaticHarness) || l == std::int32_t(PointLabel::kDynamicHarness);
  };
  for (std::size_t i = 0; i < seg.label.size(); ++i) {
    if (!is_harness(seg.label[i])) continue;
    const auto it = slot.find(seg.instance[i]);
    if (it != slot.end()) out[it->second].push_back(i);
  }
  return out;
}

HarnessEnd harnessEnd(const PointCloud& cloud, const std::vector<std::size_t>& indices, const HarnessClamp& clamp,
                      const Eigen::Isometry3d& T_world_clamp) {
  HarnessEnd end;
  end.clamp = clamp.name;
  end.point = T_world_clamp.translation();
  const Eigen::Vector3d x = T_world_clamp.linear().col(0).normalized();
  Eigen::Vector3d near_sum = Eigen::Vector3d::Zero(), all_sum = Eigen::Vector3d::Zero();
  std::size_t near = 0;
  for (std::size_t i : indices) {
    const Eigen::Vector3d p = cloud.positions[i].cast<double>();
    all_sum += p;
    if ((p - end.point).norm() <= kEndNeighbourhoodM) {
      near_sum += p;
      ++near;
    }
  }
  const Eigen::Vector3d towards =
      near > 0 ? Eigen::Vector3d(near_sum / double(near) - end.point)
               : indices.empty() ? Eigen::Vector3d(x) : Eigen::Vector3d(all_sum / double(indices.size()) - end.point);
  end.direction = towards.dot(x) < 0.0 ? Eigen::Vector3d(-x) : x;
  return end;
}

}  // namespace twin::app
