// A circle in a cutting plane by RANSAC (harness-reconstruction-from-tls Sec. 5.2): minimal
// samples of three section points give candidate circles (seeded std::mt19937_64, so the result
// is reproducible), the one with the most inliers wins, and a geometric least-squares fit to its
// inliers refines the centre (Gauss-Newton on sum (|p - c| - r)^2).
//
// The radius: the paper takes the farthest section point from the refined centre (conservative).
// With TLS range noise sigma that is biased by about +2.5 sigma for a few tens of points - +5 mm
// at 2 mm noise, +20 % on a 25 mm harness, while the acceptance wants [0, +3 %]. So three
// estimators are offered and measured (bench/harness_reconstruction_bench.cpp):
//  - kFarthest: the paper's choice, kept for comparison;
//  - kQuantile: the q-quantile of the inlier distances (a robust "almost farthest");
//  - kFit (default): the least-squares radius, unbiased for noise along the surface normal over a
//    half circle; the conservative margin is then added once to the smoothed profile, as an
//    upper confidence bound of the radius (radius_profile.h), instead of to every noisy section.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace twin {

enum class SectionRadiusEstimator { kFit, kQuantile, kFarthest };

struct RansacCircleParams {
  int iterations = 200;
  double inlier_threshold_m = 0.005;  // |distance - radius| of an inlier (2.5 sigma at 2 mm)
  std::size_t min_points = 6;
  double min_radius_m = 0.002;
  double max_radius_m = 0.1;
  // Inliers must cover at least this much of the circle (the widest gap between them is the rest):
  // a short arc fixes neither centre nor radius.
  double min_arc_deg = 90.0;
  SectionRadiusEstimator estimator = SectionRadiusEstimator::kFit;
  double quantile = 0.9;  // kQuantile
  std::uint64_t seed = 0;
};

struct RansacCircle {
  bool ok = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // in the plane
  double radius_m = 0.0;       // by the estimator
  double fit_radius_m = 0.0;   // least squares
  double farthest_m = 0.0;     // farthest inlier from the centre
  double residual_rms_m = 0.0;  // of the inliers about the least-squares circle
  double arc_deg = 0.0;        // covered by the inliers
  double chord_correction_m = 0.0;  // added to every radius (see chord_terms)
  std::size_t inliers = 0;
};

// Fits a circle to points lying in the plane through plane_point with unit normal plane_normal
// (points off the plane are projected). Fails (ok = false) for fewer than min_points, or no
// candidate with at least min_points inliers covering min_arc_deg.
// chord_terms (optional, one per point; cross_sections.h): the points are wireframe crossings on
// chords of the surface, t (1 - t) |c|^2 each; the radius is then corrected outward by the mean
// sagitta of the inliers, sum(term) / (2 R n) - about -0.6 % of the radius on a 3.7 mm grid over a
// 25 mm harness, measured on the synthetic tubes, otherwise a systematic under-estimate.
RansacCircle fitCircleRansac(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& plane_point,
                             const Eigen::Vector3d& plane_normal, const RansacCircleParams& params = {},
                             const std::vector<double>& chord_terms = {});

// The least-squares circle through 2-D points from an initial guess (Gauss-Newton); returns false
// when it does not converge to a finite circle.
bool fitCircleLeastSquares(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d& centre, double& radius,
                           int iterations = 20);

}  // namespace twin
