// The figures of cable-description-before-after Sec. 5.2 and Table 1 for a curve that describes a
// cable, computed from the curve's samples, plus the two that tell whether it is the right curve
// where the truth is known (DESIGN.md, "Measuring"):
//   - smoothness: the second derivative of the curve in each axis, summed over axes and along the
//     curve, per mm of curve: (1/L) integral (|x''(s)| + |y''(s)| + |z''(s)|) ds with s the arc
//     length in mm, in 1/mm (0 for a straight line, 4 / (pi R) for a circle of radius R in a
//     coordinate plane);
//   - curve length: the sum of the distances between consecutive samples, mm;
//   - Chamfer distance: the mean squared distance (mm^2; Table 1 labels it mm) from each cable
//     point to its nearest point on the curve. The points lie on the cable's surface and the curve
//     describes its axis, so each point is first moved one radius towards the curve - what is left
//     is its distance to the described tube's surface. Without that step a perfect axis would score
//     radius^2, and a curve zigzagging through the surface points would score best;
//   - distance of the curve to the true centerline (mean, max over the samples, mm) and the
//     relative length error.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin {

// (1/L) sum over equal arc-length steps h of (|x''| + |y''| + |z''|) h, from central second
// differences of the curve resampled at `step_m`. 0 for fewer than 3 resampled points.
double curveSmoothnessPerMm(const std::vector<Eigen::Vector3d>& samples, double step_m = 0.0005);
double curveLengthMm(const std::vector<Eigen::Vector3d>& samples);
// Mean over `points` of (d - radius)^2 in mm^2, d the distance to the curve (its nearest sample,
// refined on the two segments there). radius_m = 0 gives the paper's figure uncorrected.
double chamferDistanceMm(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3d>& samples,
                         double radius_m);

struct CurveTruthDistance {
  double mean_mm = 0.0;
  double max_mm = 0.0;
};
// From every sample of the curve to the truth polyline.
CurveTruthDistance curveTruthDistance(const std::vector<Eigen::Vector3d>& samples,
                                      const std::vector<Eigen::Vector3d>& truth);

}  // namespace twin
