#include "reconstruction/segmentation_params.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "twin/core/error.h"

namespace twin {
namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// `key` must be > 0 (positive) or >= 0 (zero allowed: "derive it").
void readPositive(const StageParams& s, const char* key, double& value, bool zero_means_derived) {
  if (!s.has(key)) return;
  const double v = s.getDouble(key, value);
  if (!std::isfinite(v) || v < 0.0 || (!zero_means_derived && v == 0.0)) {
    throw s.error(key, zero_means_derived ? "a number >= 0 (0: derived from the scan)" : "a number > 0", number(v));
  }
  value = v;
}

void readCount(const StageParams& s, const char* key, std::int64_t& value, std::int64_t min) {
  if (!s.has(key)) return;
  const std::int64_t v = s.getInt(key, value);
  if (v < min) throw s.error(key, "an integer >= " + std::to_string(min), std::to_string(v));
  value = v;
}

}  // namespace

SegmentationParams segmentationParamsFrom(const StageParams& s) {
  s.checkKnownKeys({"harness_diameter_min_m", "harness_diameter_max_m", "max_link_distance_m", "link_distance_sigmas",
                    "link_distance_max_m", "link_height_sigmas", "noise_sigma_m", "height_radius_m",
                    "edge_spacing_factor", "bridge_radius_m", "static_gap_max_m", "noise_min_points", "touch_distance_m",
                    "deflection_threshold_m", "deflection_quantile", "clamp_tolerance_m", "clamp_reach_m",
                    "clamp_min_points", "infer_hidden_ends", "joint_plane_radius_m"});
  SegmentationParams p;
  readPositive(s, "harness_diameter_min_m", p.harness_diameter_min_m, false);
  readPositive(s, "harness_diameter_max_m", p.harness_diameter_max_m, false);
  if (p.harness_diameter_min_m > p.harness_diameter_max_m) {
    const char* key = s.has("harness_diameter_min_m") ? "harness_diameter_min_m" : "harness_diameter_max_m";
    throw s.error(key, "harness_diameter_min_m <= harness_diameter_max_m",
                  number(p.harness_diameter_min_m) + " > " + number(p.harness_diameter_max_m));
  }
  readPositive(s, "max_link_distance_m", p.max_link_distance_m, false);
  readPositive(s, "link_distance_sigmas", p.link_distance_sigmas, false);
  readPositive(s, "link_distance_max_m", p.link_distance_max_m, false);
  if (p.link_distance_max_m >= p.max_link_distance_m) {
    throw s.error(s.has("link_distance_max_m") ? "link_distance_max_m" : "max_link_distance_m",
                  "link_distance_max_m < max_link_distance_m",
                  number(p.link_distance_max_m) + " >= " + number(p.max_link_distance_m));
  }
  readPositive(s, "link_height_sigmas", p.link_height_sigmas, false);
  readPositive(s, "noise_sigma_m", p.noise_sigma_m, true);
  readPositive(s, "height_radius_m", p.height_radius_m, true);
  readPositive(s, "edge_spacing_factor", p.edge_spacing_factor, false);
  readPositive(s, "bridge_radius_m", p.bridge_radius_m, true);
  readPositive(s, "static_gap_max_m", p.static_gap_max_m, true);
  readCount(s, "noise_min_points", p.noise_min_points, 0);
  readPositive(s, "touch_distance_m", p.touch_distance_m, true);
  readPositive(s, "deflection_threshold_m", p.deflection_threshold_m, true);
  readPositive(s, "deflection_quantile", p.deflection_quantile, false);
  if (p.deflection_quantile > 1.0) throw s.error("deflection_quantile", "a quantile in (0, 1]", number(p.deflection_quantile));
  readPositive(s, "clamp_tolerance_m", p.clamp_tolerance_m, true);
  readPositive(s, "clamp_reach_m", p.clamp_reach_m, true);
  readCount(s, "clamp_min_points", p.clamp_min_points, 1);
  p.infer_hidden_ends = s.getBool("infer_hidden_ends", p.infer_hidden_ends);
  readPositive(s, "joint_plane_radius_m", p.joint_plane_radius_m, false);
  return p;
}

}  // namespace twin
