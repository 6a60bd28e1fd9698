// Cubic B-splines (cable-description-before-after eq. 5): the basis is a partition of unity, de
// Boor agrees with the basis sum, derivatives with finite differences, a clamped curve ends on its
// end control points; least squares reproduce a line exactly and a circle arc to its length, and
// bridge a stretch without data (a hidden part of a cable) smoothly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reconstruction/bspline_curve.h"
#include "reconstruction/cable_curve_metrics.h"

namespace twin {
namespace {

BSplineCurve randomCurve(int spans, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> p(std::size_t(spans + 3));
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return BSplineCurve(3, BSplineCurve::clampedUniformKnots(3, spans), p);
}

TEST(BSplineCurve, BasisSumsToOneAndDeBoorAgreesWithIt) {
  const BSplineCurve c = randomCurve(7, 1);
  for (double t : {0.0, 0.05, 1.0 / 7.0, 0.5, 0.93, 1.0}) {
    const std::vector<double> N = c.basis(t);
    double sum = 0.0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < N.size(); ++k) {
      EXPECT_GE(N[k], -1e-15);
      sum += N[k];
      p += N[k] * c.controlPoints()[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << t;
    EXPECT_LT((p - c.evaluate(t)).norm(), 1e-13) << t;
  }
  EXPECT_LT((c.evaluate(0.0) - c.controlPoints().front()).norm(), 1e-15);
  EXPECT_LT((c.evaluate(1.0) - c.controlPoints().back()).norm(), 1e-15);
}

TEST(BSplineCurve, DerivativesMatchFiniteDifferences) {
  const BSplineCurve c = randomCurve(5, 2);
  for (double t : {0.11, 0.5, 0.87}) {
    const double h = 1e-5;
    const Eigen::Vector3d d1 = (c.evaluate(t + h) - c.evaluate(t - h)) / (2 * h);
    const Eigen::Vector3d d2 = (c.evaluate(t + h) - 2 * c.evaluate(t) + c.evaluate(t - h)) / (h * h);
    EXPECT_LT((c.derivative(t, 1) - d1).norm(), 1e-5 * std::max(1.0, d1.norm()));
    EXPECT_LT((c.derivative(t, 2) - d2).norm(), 1e-3 * std::max(1.0, d2.norm()));
  }
  EXPECT_LT(c.derivative(0.4, 4).norm(), 1e-15);
  EXPECT_THROW(BSplineCurve(3, {0, 0, 1, 1}, {Eigen::Vector3d::Zero()}), std::invalid_argument);
}

TEST(BSplineFit, ReproducesALineAndACircleArc) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 80; ++i) line.emplace_back(0.003 * i, -0.001 * i, 0.0213);
  const BSplineFit fl = fitCubicBSpline(line);
  EXPECT_LT(fl.rms_m, 1e-9);
  EXPECT_NEAR(curveLengthMm(fl.curve.sample(400)), std::hypot(0.24, 0.08) * 1e3, 1e-6);

  const double R = 0.03;  // three quarters of a circle
  std::vector<Eigen::Vector3d> arc;
  for (int i = 0; i <= 200; ++i) {
    const double a = 1.5 * M_PI * i / 200.0;
    arc.emplace_back(R * std::cos(a), R * std::sin(a), 0.01);
  }
  BSplineFitParams p;
  p.knot_spacing_m = 0.01;
  const BSplineFit fa = fitCubicBSpline(arc, p);
  EXPECT_LT(fa.rms_m, 2e-6);
  EXPECT_NEAR(curveLengthMm(fa.curve.sample(4000)), 1.5 * M_PI * R * 1e3, 1e-4 * 1.5 * M_PI * R * 1e3);
}

TEST(BSplineFit, BridgesAStretchWithoutPoints) {
  // Points along a gentle curve, none between 40 and 70 mm (hidden by a crossing cable).
  auto truth = [](double s) { return Eigen::Vector3d(s, 0.002 * std::sin(s / 0.05), 0.02); };
  std::vector<Eigen::Vector3d> pts;
  for (double s = 0; s <= 0.15; s += 0.002) {
    if (s < 0.04 || s > 0.07) pts.push_back(truth(s));
  }
  const BSplineFit f = fitCubicBSpline(pts);
  double worst = 0.0;
  for (const Eigen::Vector3d& q : f.curve.sample(600)) worst = std::max(worst, std::abs(q.y() - truth(q.x()).y()));
  EXPECT_LT(worst, 0.2e-3);
}

TEST(BSplineKnotSpacing, GrowsWithNoiseAndBendRadiusWithinItsBounds) {
  const double a = bsplineKnotSpacing(0.0001, 0.008, 500);
  EXPECT_GT(bsplineKnotSpacing(0.0004, 0.008, 500), a);
  EXPECT_GT(bsplineKnotSpacing(0.0001, 0.02, 500), a);
  EXPECT_DOUBLE_EQ(bsplineKnotSpacing(1.0, 1.0, 1.0), 0.05);
  EXPECT_DOUBLE_EQ(bsplineKnotSpacing(1e-12, 1e-4, 1e6), 0.004);
  // h^4.5 = 768 R^3 sigma / sqrt(density)
  EXPECT_NEAR(std::pow(a, 4.5), 768 * std::pow(0.008, 3) * 0.0001 / std::sqrt(500.0), 1e-12);
}

}  // namespace
}  // namespace twin
