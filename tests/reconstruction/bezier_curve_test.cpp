// Bezier curves (cable-description-before-after eq. 6): de Casteljau against the Bernstein form,
// the linear precision of evenly spaced collinear control points at any degree, the hodograph
// against finite differences, the standard cubic quarter circle, and least-squares fits of a line
// and a circle arc.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reconstruction/bezier_curve.h"
#include "reconstruction/cable_curve_metrics.h"

namespace twin {
namespace {

std::vector<Eigen::Vector3d> randomPoints(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

TEST(BezierCurve, DeCasteljauAgreesWithTheBernsteinForm) {
  for (std::size_t n : {1u, 2u, 3u, 7u, 15u, 30u}) {
    const BezierCurve curve(randomPoints(n + 1, n));
    EXPECT_EQ(curve.degree(), int(n));
    for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      EXPECT_LT((curve.evaluate(t) - curve.evaluateBernstein(t)).norm(), 1e-12 * std::max(1.0, double(n))) << n << " " << t;
    }
    // The curve starts and ends on its end control points.
    EXPECT_LT((curve.evaluate(0.0) - curve.controlPoints().front()).norm(), 1e-15);
    EXPECT_LT((curve.evaluate(1.0) - curve.controlPoints().back()).norm(), 1e-15);
  }
}

TEST(BezierCurve, EvenlySpacedCollinearControlPointsGiveTheLineAtAnyDegree) {
  // Linear precision: sum_i (i/n) B_{i,n}(t) = t. De Casteljau keeps it to rounding at degree 400.
  const Eigen::Vector3d a(0.1, -0.2, 0.3), b(1.4, 0.9, -0.7);
  for (int n : {3, 50, 400}) {
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i <= n; ++i) p.push_back(a + (b - a) * (double(i) / n));
    const BezierCurve curve(p);
    for (double t : {0.0, 0.01, 0.37, 0.5, 0.99}) {
      EXPECT_LT((curve.evaluate(t) - (a + t * (b - a))).norm(), 1e-13) << n << " " << t;
    }
  }
}

TEST(BezierCurve, HodographIsTheDerivative) {
  const BezierCurve curve(randomPoints(9, 3));
  const BezierCurve d = curve.derivative();
  EXPECT_EQ(d.degree(), 7);
  for (double t : {0.1, 0.5, 0.9}) {
    const double h = 1e-6;
    const Eigen::Vector3d fd = (curve.evaluate(t + h) - curve.evaluate(t - h)) / (2 * h);
    EXPECT_LT((d.evaluate(t) - fd).norm(), 1e-6 * std::max(1.0, fd.norm()));
  }
  EXPECT_LT(BezierCurve({Eigen::Vector3d(1, 2, 3)}).derivative().evaluate(0.4).norm(), 1e-15);
  const std::vector<double> basis = bernsteinBasis(6, 0.3);
  double sum = 0.0;
  for (double v : basis) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(basis[2], 15 * std::pow(0.7, 4) * 0.09, 1e-15);
}

TEST(BezierCurve, CubicQuarterCircleHasTheArcLength) {
  // The standard approximation: handles of k = 4/3 tan(pi/8) times the radius (radial error
  // below 2.7e-4 of the radius, arc length 1.4e-4 long).
  const double R = 0.05, k = 4.0 / 3.0 * std::tan(M_PI / 8.0);
  const BezierCurve q({{R, 0, 0}, {R, k * R, 0}, {k * R, R, 0}, {0, R, 0}});
  const std::vector<Eigen::Vector3d> s = q.sample(2001);
  for (const auto& p : s) EXPECT_NEAR(p.norm(), R, 2.8e-4 * R);
  EXPECT_NEAR(curveLengthMm(s), M_PI / 2 * R * 1e3, 2e-4 * M_PI / 2 * R * 1e3);
}

TEST(BezierFit, ReproducesALineAndACircleArc) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 100; ++i) line.emplace_back(0.002 * i, 0.001 * i, 0.02);
  const BezierFit fl = fitBezier(line);
  EXPECT_LT(fl.rms_m, 1e-9);
  EXPECT_NEAR(curveLengthMm(fl.curve.sample(500)), std::hypot(0.2, 0.1) * 1e3, 1e-6);

  const double R = 0.04;  // a half circle, 126 mm of arc: degree 25 from the length
  std::vector<Eigen::Vector3d> arc;
  for (int i = 0; i <= 300; ++i) {
    const double a = M_PI * i / 300.0;
    arc.emplace_back(R * std::cos(a), R * std::sin(a), 0.0);
  }
  const BezierFit fa = fitBezier(arc);
  EXPECT_GE(fa.curve.degree(), 20);
  EXPECT_LT(fa.rms_m, 1e-6);
  EXPECT_NEAR(curveLengthMm(fa.curve.sample(4000)), M_PI * R * 1e3, 1e-4 * M_PI * R * 1e3);
  EXPECT_THROW(fitBezier({Eigen::Vector3d::Zero()}), std::invalid_argument);
}

}  // namespace
}  // namespace twin
