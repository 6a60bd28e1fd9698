#include "twin/app/internal/cables_output.h"

#include <charconv>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "twin/app/internal/json_geometry.h"
#include "twin/core/atomic_file.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {

using json = nlohmann::ordered_json;

json points3(const std::vector<Eigen::Vector3d>& pts) {
  json a = json::array();
  for (const Eigen::Vector3d& p : pts) a.push_back(vec3Json(p));
  return a;
}

std::string number(double v) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

// A polyline as OBJ: its vertices and one `l` element through all of them.
std::string polylineObj(const std::string& name, const std::vector<Eigen::Vector3d>& samples) {
  std::string s = "# written by HarnessTwin twin cables: " + name + "\no " + name + "\n";
  for (const Eigen::Vector3d& p : samples) s += "v " + number(p.x()) + " " + number(p.y()) + " " + number(p.z()) + "\n";
  s += "l";
  for (std::size_t i = 0; i < samples.size(); ++i) s += " " + std::to_string(i + 1);
  return s + "\n";
}

json registrationJson(const CableDescriptionResult& r) {
  json scales = json::array();
  for (const RegistrationScaleReport& s : r.registration.scales) {
    scales.push_back({{"voxel_mm", s.voxel_m * 1e3},
                      {"max_correspondence_mm", s.max_correspondence_m * 1e3},
                      {"source_points", s.source_points},
                      {"target_points", s.target_points},
                      {"iterations", s.iterations},
                      {"converged", s.converged},
                      {"fitness", s.fitness},
                      {"inlier_rmse_mm", s.inlier_rmse_m * 1e3},
                      {"color_rmse", s.color_rmse}});
  }
  return {{"method", toString(r.registration_method)},
          {"T_before_after", matrixJson(r.registration.T_target_source)},
          {"pose", poseJson(r.registration.T_target_source)},
          {"iterations", r.registration.iterations},
          {"scales", scales}};
}

json curveJson(const std::string& cable, const CableCurve& c) {
  json j;
  j["method"] = c.method;
  j["degree"] = c.degree;
  if (!c.knots.empty()) j["knots"] = c.knots;
  j["control_points"] = points3(c.control_points);
  j["smoothness_per_mm"] = c.smoothness_per_mm;
  j["length_mm"] = c.length_mm;
  j["chamfer_mm"] = c.chamfer_mm;
  j["chamfer_uncorrected_mm"] = c.chamfer_uncorrected_mm;
  j["fit_rms_mm"] = c.fit_rms_m * 1e3;
  j["polyline"] = "curves/" + curveFileName(cable, c.method);
  j["samples"] = points3(c.samples);
  return j;
}

}  // namespace

std::string curveFileName(const std::string& cable, const std::string& method) {
  std::string safe;
  for (char ch : cable) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
                    ch == '_' || ch == '.';
    safe += ok ? ch : '_';
  }
  return safe + "_" + method + ".obj";
}

void writeCablesOutputs(const std::filesystem::path& dir, const CablesInputs& inputs, const PointCloud& after,
                        const CableDescriptionResult& result) {
  json doc;
  doc["before"] = std::filesystem::absolute(inputs.before).lexically_normal().generic_string();
  doc["after"] = std::filesystem::absolute(inputs.after).lexically_normal().generic_string();
  doc["registration"] = registrationJson(result);
  doc["difference"] = {{"theta_mm", result.difference.theta_m * 1e3},
                       {"after_points", result.difference.after_points},
                       {"candidates", result.difference.candidates.size()}};
  json cables = json::array();
  PointCloud classified;
  PointAttributes attributes;
  attributes.colors = attributes.instances = true;
  std::filesystem::create_directories(dir / "curves");
  for (std::size_t k = 0; k < result.cables.size(); ++k) {
    const CableDescription& c = result.cables[k];
    json j;
    j["name"] = c.target.name;
    j["color"] = {c.target.color[0], c.target.color[1], c.target.color[2]};
    j["tolerance"] = c.target.tolerance;
    j["class_points"] = c.class_points;
    j["points"] = c.points.size();
    j["outlier_threshold_mm"] = c.outlier_threshold_m * 1e3;
    j["dropped_points"] = c.ordering_dropped;
    json gaps = json::array();
    for (const CableGap& g : c.gaps) gaps.push_back({g.from_m * 1e3, g.to_m * 1e3});
    j["gaps_mm"] = gaps;
    if (!c.failure.empty()) {
      j["failure"] = c.failure;
    } else {
      j["radius_mm"] = c.centerline.radius_m * 1e3;
      j["radius_estimated"] = c.centerline.radius_estimated;
      j["center_points"] = c.centerline.centers.size();
      j["residual_rms_mm"] = c.centerline.residual_rms_m * 1e3;
      j["along_rays"] = c.centerline.along_rays;
      json curves = json::array();
      for (const CableCurve& curve : c.curves) {
        curves.push_back(curveJson(c.target.name, curve));
        writeFileAtomically(dir / "curves" / curveFileName(c.target.name, curve.method),
                            polylineObj(c.target.name + "_" + curve.method, curve.samples));
      }
      j["curves"] = curves;
    }
    cables.push_back(j);
    const std::size_t first = classified.size();
    classified.resize(first + c.points.size(), attributes);
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      classified.positions[first + i] = result.after_in_before[c.points[i]];
      classified.colors[first + i] = after.colors[c.points[i]];
      classified.instance[first + i] = std::int32_t(k);
    }
  }
  doc["cables"] = cables;
  writeFileAtomically(dir / "cables.json", doc.dump(1) + "\n");
  writePointCloud(dir / "cables.ply", classified);
}

std::string cablesTable(const CableDescriptionResult& result) {
  std::string s = "cable            method     points   smoothness [1/mm]   curve length [mm]   chamfer [mm]\n";
  char line[256];
  for (const CableDescription& c : result.cables) {
    if (!c.failure.empty()) {
      std::snprintf(line, sizeof line, "%-16s not found: %s\n", c.target.name.c_str(), c.failure.c_str());
      s += line;
      continue;
    }
    for (const CableCurve& curve : c.curves) {
      std::snprintf(line, sizeof line, "%-16s %-10s %6zu   %17.3e   %17.1f   %12.3f\n", c.target.name.c_str(),
                    curve.method == "bspline" ? "B-spline" : "Bezier", c.points.size(), curve.smoothness_per_mm,
                    curve.length_mm, curve.chamfer_mm);
      s += line;
    }
  }
  return s;
}

}  // namespace twin::app
