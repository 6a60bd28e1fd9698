// The centerline of a cable from the points on its visible surface. A camera sees the upper part
// of a cable lying on a board, so a curve through the points runs about one radius above the axis
// (and off to the side the cameras look from). Cut into short sections across the ordered points,
// each section's points lie on an arc of the cable's circular cross-section, and a circle fit in
// the plane normal to the cable finds its centre.
//
// The fit follows the sensor's noise: a depth camera errs along its rays, and over the +-60-70 deg
// of arc that cameras above a cable see, a fit of the distances to the circle (isotropic noise)
// shrinks the radius by a quarter or more, while heights along one view direction inflate it for
// oblique rays. So each point's residual is its distance to the circle along its own ray (the
// errors-in-variables model with known noise directions). Without rays, the section's mean view
// direction stands in for them. The
// radius is fitted freely per section first and its median then held fixed, which keeps centres
// stable where a section sees only a narrow arc. Two passes: the second cuts sections across the
// centres of the first (a principal-curve step). At both ends the centres are continued straight
// to the outermost points, where the cable ends.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "reconstruction/cable_ordering.h"

namespace twin {

struct CableCenterlineParams {
  double section_length_m = 0.002;
  std::size_t min_section_points = 10;
  std::optional<double> radius_m;  // known cable radius; default: estimated
  double min_radius_m = 0.0003;
  double max_radius_m = 0.01;
  int passes = 2;
};

struct CableCenterline {
  std::vector<Eigen::Vector3d> centers;  // one per section with enough points, in order
  std::vector<double> arc;               // the section's position along the ordering's backbone
  std::vector<std::size_t> section_points;  // 0 for the two end points continued to the cable's ends
  double radius_m = 0.0;                 // held fixed in the last pass (estimated or given)
  bool radius_estimated = true;
  bool along_rays = false;               // residuals along each point's own ray
  double residual_rms_m = 0.0;           // of the points' residuals to their sections' circles
  double center_sigma_m = 0.0;           // expected noise of one centre (rms / sqrt(points))
  std::size_t sections = 0;              // cut, including those with too few points
};

// `ordering` must come from orderCablePoints(points). `views` (empty, or one per point): the unit
// direction from each point towards the sensor that saw it. Throws std::invalid_argument when no
// section holds enough points or `views` has another size.
CableCenterline cableCenterline(const std::vector<Eigen::Vector3d>& points, const CableOrdering& ordering,
                                const CableCenterlineParams& params = {},
                                const std::vector<Eigen::Vector3d>& views = {});

// Circle fits in the plane, exposed for tests.
struct CircleFit2d {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double rms = 0.0;
};
// Distances to the circle (isotropic noise): the algebraic fit of Kasa 1976, refined by
// Gauss-Newton. nullopt for fewer than 3 points or collinear ones.
std::optional<CircleFit2d> fitCircle2d(const std::vector<Eigen::Vector2d>& points);
// Noise along known directions: each point's residual is the distance along `directions[i]`
// (unit, pointing towards the sensor) to the circle's near side; a ray that misses the circle
// counts its distance at closest approach on top. `radius` > 0 holds the radius
// fixed. Starts from `start`; nullopt for fewer than 3 points or a fit that runs away.
std::optional<CircleFit2d> fitCircleAlongRays2d(const std::vector<Eigen::Vector2d>& points,
                                                const std::vector<Eigen::Vector2d>& directions,
                                                const CircleFit2d& start, double radius = 0.0);

}  // namespace twin
