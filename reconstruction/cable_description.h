// The before/after cable method end to end (cable-description-before-after Sec. 4, DESIGN.md "its
// own path"): colored ICP aligns the after scan onto the before scan, the difference (eqs. 1-3)
// keeps what was added, colour classes (eq. 4) and statistical outlier removal split it into
// cables, each cable's points are ordered along it and reduced to centre points one radius inside
// its visible surface, and a cubic B-spline (eq. 5) and a Bezier curve (eq. 6) describe it, with
// the paper's smoothness, curve length and Chamfer distance (Table 1).
#pragma once

#include <string>
#include <vector>

#include "reconstruction/bezier_curve.h"
#include "reconstruction/bspline_curve.h"
#include "reconstruction/cable_centerline.h"
#include "reconstruction/cable_color_classes.h"
#include "reconstruction/cable_difference.h"
#include "reconstruction/cable_ordering.h"
#include "reconstruction/colored_icp.h"
#include "reconstruction/point_to_plane_icp.h"
#include "reconstruction/statistical_outlier_removal.h"
#include "twin/core/point_cloud.h"

namespace twin {

enum class CableRegistration { kColoredIcp, kPointToPlane, kNone };
const char* toString(CableRegistration r);  // "colored_icp", "point_to_plane", "none"

struct CableDescriptionParams {
  CableRegistration registration = CableRegistration::kColoredIcp;
  // A board seen from 0.2 m (about 0.5 mm between points): the tutorial's schedule scaled to
  // 6, 3, 1.5 mm voxels.
  ColoredIcpParams colored = [] {
    ColoredIcpParams p;
    p.scales = coarseToFineSchedule(0.15);
    return p;
  }();
  PointToPlaneIcpParams point_to_plane = [] {
    PointToPlaneIcpParams p;
    p.scales = coarseToFineSchedule(0.15);
    return p;
  }();
  CableDifferenceParams difference;
  StatisticalOutlierParams outliers;
  CableOrderingParams ordering;
  CableCenterlineParams centerline;
  // The B-spline's knot spacing balances its error on the tightest bend a cable makes (a cable
  // rising over another bends at about this radius) against the noise of the centre points
  // (bsplineKnotSpacing); fit.knot_spacing_m is used when knot_from_noise is false.
  bool knot_from_noise = true;
  double bend_radius_m = 0.008;
  BSplineFitParams bspline;
  BezierFitParams bezier;
  double sample_spacing_m = 0.0005;  // curve samples (metrics, files)
};

struct CableCurve {
  std::string method;  // "bspline" or "bezier"
  int degree = 0;
  std::vector<double> knots;  // B-spline only
  std::vector<Eigen::Vector3d> control_points;
  std::vector<Eigen::Vector3d> samples;
  double smoothness_per_mm = 0.0;
  double length_mm = 0.0;
  double chamfer_mm = 0.0;              // points moved one radius towards the curve (mm^2)
  double chamfer_uncorrected_mm = 0.0;  // the paper's formula on the surface points as they are
  double fit_rms_m = 0.0;               // of the centre points to the curve
};

struct CableDescription {
  CableColorTarget target;
  std::size_t class_points = 0;        // within the colour tolerance
  std::vector<std::size_t> points;     // after outlier removal and ordering: indices into the after cloud
  double outlier_threshold_m = 0.0;
  std::size_t ordering_dropped = 0;
  std::vector<CableGap> gaps;
  CableCenterline centerline;
  std::vector<CableCurve> curves;      // bspline, bezier; empty when the cable was not found
  std::string failure;                 // why not, when not
};

struct CableDescriptionResult {
  CableRegistration registration_method = CableRegistration::kColoredIcp;
  RegistrationResult registration;      // T_target_source = T_before_after
  CableDifferenceResult difference;
  std::vector<Eigen::Vector3f> after_in_before;  // P'_after (eq. 1)
  std::vector<CableDescription> cables;
  double seconds = 0.0;
};

// `before` and `after` need colours (for colour classes; colored ICP also for registration).
// Throws std::invalid_argument for clouds without colours or no target.
CableDescriptionResult describeCables(const PointCloud& before, const PointCloud& after,
                                      const std::vector<CableColorTarget>& targets,
                                      const CableDescriptionParams& params = {});

}  // namespace twin
