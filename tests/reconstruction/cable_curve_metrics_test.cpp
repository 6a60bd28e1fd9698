// The figures of Table 1 on curves whose values are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "reconstruction/cable_curve_metrics.h"

namespace twin {
namespace {

std::vector<Eigen::Vector3d> circle(double R, double turn, std::size_t n) {
  std::vector<Eigen::Vector3d> s;
  for (std::size_t i = 0; i <= n; ++i) {
    const double a = turn * double(i) / double(n);
    s.emplace_back(R * std::cos(a), R * std::sin(a), 0.0);
  }
  return s;
}

TEST(CableCurveMetrics, LengthAndSmoothnessOfALineAndACircle) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {0.1, 0.05, 0.02}, {0.2, 0.1, 0.04}};
  EXPECT_NEAR(curveLengthMm(line), std::sqrt(0.2 * 0.2 + 0.1 * 0.1 + 0.04 * 0.04) * 1e3, 1e-9);
  EXPECT_NEAR(curveSmoothnessPerMm(line), 0.0, 1e-9);
  // A full circle of R = 50 mm in the xy plane: |x''| + |y''| = (|cos| + |sin|) / R, mean 4 / (pi R).
  const double R = 0.05;
  const std::vector<Eigen::Vector3d> c = circle(R, 2 * M_PI, 20000);
  EXPECT_NEAR(curveLengthMm(c), 2 * M_PI * R * 1e3, 1e-3);
  EXPECT_NEAR(curveSmoothnessPerMm(c), 4.0 / (M_PI * R * 1e3), 3e-3 * 4.0 / (M_PI * R * 1e3));
  // A zigzag of the same length scores far worse than the circle: what smoothness is for.
  std::vector<Eigen::Vector3d> zig;
  for (int i = 0; i <= 400; ++i) zig.emplace_back(0.001 * i, (i % 2) * 0.0003, 0.0);
  EXPECT_GT(curveSmoothnessPerMm(zig), 10 * curveSmoothnessPerMm(c));
}

TEST(CableCurveMetrics, ChamferMovesSurfacePointsOneRadiusTowardsTheAxis) {
  // Points on a tube of radius 1.2 mm around the x axis, the curve is the axis.
  std::vector<Eigen::Vector3d> axis;
  for (int i = 0; i <= 1000; ++i) axis.emplace_back(0.0001 * i, 0.0, 0.0);
  std::vector<Eigen::Vector3f> surface;
  for (int i = 0; i < 500; ++i) {
    const double a = 0.01 * i, x = 0.0002 * i;
    const double r = 0.0012 + (i % 2 ? 0.0001 : -0.0001);  // +-0.1 mm off the surface
    surface.emplace_back(float(x), float(r * std::cos(a)), float(r * std::sin(a)));
  }
  EXPECT_NEAR(chamferDistanceMm(surface, axis, 0.0012), 0.01, 1e-5);          // (0.1 mm)^2
  EXPECT_NEAR(chamferDistanceMm(surface, axis, 0.0), 1.2 * 1.2 + 0.01, 1e-4);  // the paper's, uncorrected
}

TEST(CableCurveMetrics, DistanceToTheTruth) {
  std::vector<Eigen::Vector3d> truth, found;
  for (int i = 0; i <= 200; ++i) {
    truth.emplace_back(0.001 * i, 0.0, 0.0);
    found.emplace_back(0.001 * i + 0.0004, 0.0003, (i == 100 ? 0.002 : 0.0));
  }
  const CurveTruthDistance d = curveTruthDistance(found, truth);
  EXPECT_NEAR(d.max_mm, std::hypot(0.3, 2.0), 1e-6);
  // The last sample lies 0.4 mm past the truth's end: its distance is to the end point.
  EXPECT_NEAR(d.mean_mm, (199 * 0.3 + std::hypot(0.3, 2.0) + std::hypot(0.3, 0.4)) / 201.0, 1e-6);
}

}  // namespace
}  // namespace twin
