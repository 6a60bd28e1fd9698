#include "reconstruction/cable_description.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "reconstruction/cable_curve_metrics.h"

namespace twin {
namespace {

std::size_t sampleCount(const std::vector<Eigen::Vector3d>& centers, double spacing) {
  double length = 0.0;
  for (std::size_t i = 1; i < centers.size(); ++i) length += (centers[i] - centers[i - 1]).norm();
  return std::max<std::size_t>(2, std::size_t(std::ceil(length / spacing)) + 1);
}

void measure(CableCurve& curve, const std::vector<Eigen::Vector3f>& points, double radius) {
  curve.smoothness_per_mm = curveSmoothnessPerMm(curve.samples);
  curve.length_mm = curveLengthMm(curve.samples);
  curve.chamfer_mm = chamferDistanceMm(points, curve.samples, radius);
  curve.chamfer_uncorrected_mm = chamferDistanceMm(points, curve.samples, 0.0);
}

void describeOne(CableDescription& cable, const std::vector<Eigen::Vector3f>& positions,
                 const std::vector<Eigen::Vector3d>& sensors, const std::vector<std::size_t>& class_points,
                 const CableDescriptionParams& params) {
  cable.class_points = class_points.size();
  const StatisticalOutlierResult sor = statisticalOutlierRemoval(positions, class_points, params.outliers);
  cable.outlier_threshold_m = sor.threshold_m;
  constexpr std::size_t kMinPoints = 30;
  if (sor.inliers.size() < kMinPoints) {
    cable.failure = "only " + std::to_string(sor.inliers.size()) + " points of this colour differ between the scans";
    return;
  }
  std::vector<Eigen::Vector3d> pts(sor.inliers.size());
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = positions[sor.inliers[i]].cast<double>();
  const CableOrdering ordering = orderCablePoints(pts, params.ordering);
  cable.ordering_dropped = ordering.dropped_points;
  cable.gaps = ordering.gaps;
  for (std::size_t i : ordering.order) cable.points.push_back(sor.inliers[i]);
  // Each point's ray back to the camera that saw it, where the scan says where that stood.
  std::vector<Eigen::Vector3d> views;
  if (!sensors.empty()) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d d = sensors[sor.inliers[i]] - pts[i];
      views.push_back(d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ());
    }
  }
  CableCenterlineParams centerline = params.centerline;
  if (cable.target.radius_m > 0) centerline.radius_m = cable.target.radius_m;
  try {
    cable.centerline = cableCenterline(pts, ordering, centerline, views);
  } catch (const std::invalid_argument& e) {
    cable.failure = e.what();
    return;
  }
  const std::vector<Eigen::Vector3d>& centers = cable.centerline.centers;
  if (centers.size() < 4) {
    cable.failure = "only " + std::to_string(centers.size()) + " cross-sections hold enough points";
    return;
  }
  std::vector<Eigen::Vector3f> surface(cable.points.size());
  for (std::size_t i = 0; i < surface.size(); ++i) surface[i] = positions[cable.points[i]];
  const std::size_t samples = sampleCount(centers, params.sample_spacing_m);
  const double radius = cable.centerline.radius_m;

  BSplineFitParams bp = params.bspline;
  if (params.knot_from_noise && bp.spans == 0) {
    const double length = cable.centerline.arc.back() - cable.centerline.arc.front();
    const double density = length > 0 ? double(centers.size()) / length : 1.0;
    bp.knot_spacing_m = bsplineKnotSpacing(cable.centerline.center_sigma_m, params.bend_radius_m, density);
  }
  const BSplineFit bs = fitCubicBSpline(centers, bp);
  CableCurve b;
  b.method = "bspline";
  b.degree = bs.curve.degree();
  b.knots = bs.curve.knots();
  b.control_points = bs.curve.controlPoints();
  b.samples = bs.curve.sample(samples);
  b.fit_rms_m = bs.rms_m;
  measure(b, surface, radius);
  cable.curves.push_back(std::move(b));

  const BezierFit bz = fitBezier(centers, params.bezier);
  CableCurve z;
  z.method = "bezier";
  z.degree = bz.curve.degree();
  z.control_points = bz.curve.controlPoints();
  z.samples = bz.curve.sample(samples);
  z.fit_rms_m = bz.rms_m;
  measure(z, surface, radius);
  cable.curves.push_back(std::move(z));
}

}  // namespace

const char* toString(CableRegistration r) {
  switch (r) {
    case CableRegistration::kColoredIcp: return "colored_icp";
    case CableRegistration::kPointToPlane: return "point_to_plane";
    case CableRegistration::kNone: return "none";
  }
  return "none";
}

CableDescriptionResult describeCables(const PointCloud& before, const PointCloud& after,
                                      const std::vector<CableColorTarget>& targets,
                                      const CableDescriptionParams& params) {
  if (!before.hasColors() || !after.hasColors()) throw std::invalid_argument("describeCables: both scans need colours");
  if (targets.empty()) throw std::invalid_argument("describeCables: no cable colour given");
  const auto t0 = std::chrono::steady_clock::now();
  CableDescriptionResult out;
  out.registration_method = params.registration;
  switch (params.registration) {
    case CableRegistration::kColoredIcp:
      out.registration = coloredIcp(after, before, Eigen::Isometry3d::Identity(), params.colored);
      break;
    case CableRegistration::kPointToPlane:
      out.registration = pointToPlaneIcp(after, before, Eigen::Isometry3d::Identity(), params.point_to_plane);
      break;
    case CableRegistration::kNone:
      break;
  }
  // Eq. 1: P'_after = T q_j.
  const Eigen::Isometry3f T = out.registration.T_target_source.cast<float>();
  out.after_in_before.resize(after.size());
  for (std::size_t i = 0; i < after.size(); ++i) out.after_in_before[i] = T * after.positions[i];
  out.difference = cableDifference(before.positions, out.after_in_before, params.difference);
  const std::vector<std::vector<std::size_t>> classes =
      classifyByColor(after.colors, out.difference.candidates, targets);
  // Where the camera of every after point stood (in the before frame), when the scan keeps its grids.
  std::vector<Eigen::Vector3d> sensors;
  if (after.hasGridIndex() && !after.scans.empty()) {
    sensors.resize(after.size());
    for (std::size_t i = 0; i < after.size(); ++i) {
      const std::int32_t s = after.scan_index[i];
      sensors[i] = s >= 0 && std::size_t(s) < after.scans.size()
                       ? Eigen::Vector3d(out.registration.T_target_source * after.scans[std::size_t(s)].T_world_scanner.translation())
                       : Eigen::Vector3d(out.after_in_before[i].cast<double>() + Eigen::Vector3d::UnitZ());
    }
  }
  for (std::size_t k = 0; k < targets.size(); ++k) {
    CableDescription cable;
    cable.target = targets[k];
    describeOne(cable, out.after_in_before, sensors, classes[k], params);
    out.cables.push_back(std::move(cable));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace twin
