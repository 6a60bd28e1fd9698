// The pipeline of harness_reconstruction.h: Algorithm 1 (harness_centerline.h), then Sec. 5.2
// (harness_wireframe.h, cross_sections.h, ransac_circle.h, radius_profile.h) and the sweep
// (generalized_cylinder.h).
#include "reconstruction/harness_reconstruction.h"

#include "reconstruction/branched_harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "reconstruction/cross_sections.h"
#include "reconstruction/generalized_cylinder.h"
#include "reconstruction/harness_centerline.h"
#include "reconstruction/harness_wireframe.h"
#include "reconstruction/internal/convex_hull_mesh.h"
#include "reconstruction/radius_profile.h"
#include "twin/core/error.h"

namespace twin {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void validate(const PointCloud& cloud, const std::vector<std::size_t>& indices,
              const HarnessReconstructionParams& p) {
  for (std::size_t i : indices) {
    if (i >= cloud.size()) {
      throw InternalError("reconstructHarness: point index " + std::to_string(i) + " >= cloud size " +
                          std::to_string(cloud.size()));
    }
  }
  const double values[] = {p.radius_margin, p.neighbour_radius_m, p.min_component_share, p.obb_max_length_m, p.growth_distance_m,
                           p.growth_angle_deg,   p.gap_bridge_distance_m,   p.section_step_m,      p.ransac_inlier_threshold_m,
                           p.radius_knot_spacing_m, p.radius_confidence_z, p.centerline_knot_spacing_m};
  for (double v : values) {
    if (!std::isfinite(v)) throw InternalError("reconstructHarness: non-finite parameter");
  }
  if (!(p.section_step_m > 0.0) || !(p.obb_max_length_m > 0.0) || !(p.growth_distance_m > 0.0)) {
    throw InternalError("reconstructHarness: section_step_m, obb_max_length_m and growth_distance_m must be > 0");
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// A clamped cubic through the circle centres (and the clamp ends, which it then meets exactly:
// the first and last control points of a clamped spline are its ends).
BSplineCurve refitCenterline(const std::vector<Eigen::Vector3d>& centres, const std::vector<HarnessEnd>& ends,
                             double knot_spacing, double smoothing) {
  std::vector<Eigen::Vector3d> line;
  if (!ends.empty()) line.push_back(ends[0].point);
  line.insert(line.end(), centres.begin(), centres.end());
  if (ends.size() >= 2) line.push_back(ends[1].point);
  BSplineCurve curve = smoothPolyline(line, knot_spacing, smoothing);
  if (ends.empty()) return curve;
  std::vector<Eigen::Vector3d> control = curve.controlPoints();
  control.front() = ends[0].point;
  if (ends.size() >= 2) control.back() = ends[1].point;
  return BSplineCurve(curve.degree(), curve.knots(), std::move(control));
}

struct SectionPass {
  CurveSamples samples;
  std::vector<RansacCircle> circles;
};

SectionPass cutAndFit(const BSplineCurve& curve, const Wireframe& wireframe, double search_radius,
                      const HarnessReconstructionParams& p) {
  SectionPass pass;
  pass.samples = sampleByArcLength(curve, p.section_step_m);
  const std::vector<CuttingPlaneAt> planes =
      cuttingPlanes(pass.samples.points, pass.samples.tangents, pass.samples.arc_length_m);
  CrossSectionParams cut;
  cut.max_radius_m = search_radius;
  const std::vector<CrossSection> sections = crossSections(wireframe, planes, cut);
  RansacCircleParams circle;
  circle.iterations = p.ransac_iterations;
  circle.inlier_threshold_m = p.ransac_inlier_threshold_m;
  circle.min_points = std::size_t(std::max(3, p.min_section_points));
  circle.max_radius_m = search_radius;
  circle.estimator = p.radius_estimator;
  pass.circles.resize(sections.size());
  for (std::size_t k = 0; k < sections.size(); ++k) {
    // One stream per section (splitmix-style spread), so sections do not share random draws.
    circle.seed = p.seed ^ (0x9E3779B97F4A7C15ull * (k + 1));
    pass.circles[k] =
        fitCircleRansac(sections[k].points, planes[k].point, planes[k].normal, circle, sections[k].chord_terms);
  }
  return pass;
}

HarnessReconstruction reconstruct(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                  const std::vector<HarnessEnd>& ends_in, const HarnessReconstructionParams& p) {
  validate(cloud, indices, p);
  HarnessReconstruction out;
  out.diagnostics.points = indices.size();
  if (indices.size() < std::max<std::size_t>(p.min_points, 4)) {
    out.failure = "too few points for a centerline: " + std::to_string(indices.size()) + " < " +
                  std::to_string(std::max<std::size_t>(p.min_points, 4));
    return out;
  }
  std::vector<HarnessEnd> ends(ends_in.begin(), ends_in.begin() + std::ptrdiff_t(std::min<std::size_t>(2, ends_in.size())));
  // ---- Algorithm 1 ----
  const Clock::time_point t0 = Clock::now();
  std::vector<Eigen::Vector3d> points;
  points.reserve(indices.size());
  for (std::size_t i : indices) points.push_back(cloud.positions[i].cast<double>());
  CenterlineParams cp;
  cp.neighbour_radius_m = p.neighbour_radius_m;
  cp.min_component_share = p.min_component_share;
  cp.obb.min_points = p.obb_min_points;
  cp.obb.max_length_m = p.obb_max_length_m;
  cp.growth.distance_m = p.growth_distance_m;
  cp.growth.angle_deg = p.growth_angle_deg;
  cp.growth.bridge_distance_m = p.gap_bridge_distance_m;
  std::vector<CenterlineEnd> cends;
  for (const HarnessEnd& e : ends) cends.push_back({e.point, e.direction});
  const CenterlineEstimate estimate = estimateCenterline(points, cends, cp);
  out.diagnostics.component_points = estimate.component.size();
  out.diagnostics.obb_leaves = estimate.tree.leaves.size();
  out.diagnostics.polyline_centres = estimate.polyline_centres;
  out.diagnostics.neighbour_radius_m = estimate.neighbour_radius_m;
  out.diagnostics.centerline_s = secondsSince(t0);
  if (!estimate.ok) {
    out.failure = estimate.failure;
    return out;
  }
  // ---- Sec. 5.2: sections, circles, the refined centerline, the radius profile ----
  const Clock::time_point t1 = Clock::now();
  std::vector<std::size_t> component;
  component.reserve(estimate.component.size());
  for (std::size_t k : estimate.component) component.push_back(indices[k]);
  const Wireframe wireframe = harnessWireframe(cloud, component);
  // Crossings are searched within a few radii of the centerline: the OBB centres sit up to about
  // a radius off the axis, and the first guess of the radius is the leaves' half width.
  const double rough = estimate.rough_radius_m > 0.0 ? estimate.rough_radius_m : 0.02;
  double search = std::clamp(3.0 * rough, 0.02, std::max(0.02, p.growth_distance_m));
  BSplineCurve curve = estimate.curve;
  SectionPass pass;
  const int passes = std::max(1, p.refinement_passes);
  for (int k = 0; k < passes; ++k) {
    pass = cutAndFit(curve, wireframe, search, p);
    if (k + 1 == passes) break;
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> radii;
    for (const RansacCircle& c : pass.circles) {
      if (!c.ok) continue;
      centres.push_back(c.centre);
      radii.push_back(c.fit_radius_m);
    }
    if (centres.size() < 4) break;  // keep the OBB centerline
    curve = refitCenterline(centres, ends, p.centerline_knot_spacing_m, 1e-4);
    search = std::clamp(2.5 * median(radii), 0.01, std::max(0.02, p.growth_distance_m));
  }
  const std::size_t n = pass.samples.points.size();
  std::vector<double> section_radius(n, 0.0);
  std::vector<bool> fitted(n, false);
  std::vector<double> fitted_radii;
  for (std::size_t k = 0; k < n; ++k) {
    if (!pass.circles[k].ok) continue;
    fitted[k] = true;
    section_radius[k] = pass.circles[k].radius_m;
    fitted_radii.push_back(pass.circles[k].radius_m);
  }
  RadiusProfileParams rp;
  rp.knot_spacing_m = p.radius_knot_spacing_m;
  rp.confidence_z = p.radius_confidence_z;
  rp.relative_margin = p.radius_margin;
  rp.fallback_radius_m = rough;
  const RadiusProfile profile = smoothRadiusProfile(pass.samples.arc_length_m, section_radius, fitted, rp);
  out.diagnostics.sections = n;
  out.diagnostics.sections_fitted = fitted_radii.size();
  HarnessBranch branch;
  branch.centerline = pass.samples.points;
  branch.radius_m = profile.radius_m;
  branch.interpolated = profile.interpolated;
  branch.arc_length_m = pass.samples.arc_length_m;
  branch.control_points = curve.controlPoints();
  branch.knots = curve.knots();
  out.diagnostics.radius_s = secondsSince(t1);
  // ---- the sweep ----
  const Clock::time_point t2 = Clock::now();
  const GeneralizedCylinder tube = sweepGeneralizedCylinder(branch.centerline, branch.radius_m);
  out.mesh = tube.mesh;
  out.diagnostics.sweep_s = secondsSince(t2);
  out.length_m = pass.samples.length_m;
  out.ends = {branch.centerline.front(), branch.centerline.back()};
  out.branches.push_back(std::move(branch));
  out.reconstructed = true;
  return out;
}

}  // namespace

HarnessReconstruction reconstructHarness(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                         const std::vector<HarnessEnd>& ends,
                                         const HarnessReconstructionParams& params) {
  using Topology = HarnessReconstructionParams::Topology;
  const bool branched = params.topology == Topology::kBranched ||
                        (params.topology == Topology::kAuto && (ends.size() > 2 || looksBranched(cloud, indices, ends)));
  if (branched) {
    HarnessReconstruction out = reconstructBranchedHarness(cloud, indices, ends, params);
    // Left to decide, a tree that cannot be built is tried as one tube (with its reason kept).
    if (out.reconstructed || params.topology == Topology::kBranched) return out;
    HarnessReconstruction tube = reconstruct(cloud, indices, ends, params);
    if (!tube.reconstructed) tube.failure = "as a tree: " + out.failure + "; as one tube: " + tube.failure;
    return tube;
  }
  return reconstruct(cloud, indices, ends, params);
}

HarnessReconstruction reconstructStaticHarness(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                               const HarnessReconstructionParams& params) {
  HarnessReconstruction out = reconstruct(cloud, indices, {}, params);
  if (out.reconstructed) return out;
  // A short, blobby piece: its closed convex hull.
  std::vector<Eigen::Vector3d> points;
  points.reserve(indices.size());
  for (std::size_t i : indices) points.push_back(cloud.positions[i].cast<double>());
  Mesh hull = internal::convexHullMesh(points);
  if (hull.empty()) {
    out.failure += "; the points span no volume for a convex hull either";
    return out;
  }
  out.mesh = std::move(hull);
  out.failure = "no centerline (" + out.failure + "): described by the convex hull of its points";
  out.reconstructed = true;
  return out;
}

}  // namespace twin
