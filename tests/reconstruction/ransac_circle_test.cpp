// RANSAC circles in a cutting plane: exact on clean points (any plane orientation), robust to
// outliers, reproducible for a seed, refusing short arcs; the three radius estimators compared on
// a noisy half circle against the truth (the reason kFit is the default: ransac_circle.h).
#include "reconstruction/ransac_circle.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace twin {
namespace {

struct Plane {
  Eigen::Vector3d point, normal, u, v;
};

Plane tiltedPlane() {
  Plane p;
  p.point = Eigen::Vector3d(0.3, -0.2, 1.1);
  p.normal = Eigen::Vector3d(1, 2, 2).normalized();
  p.u = p.normal.unitOrthogonal();
  p.v = p.normal.cross(p.u);
  return p;
}

std::vector<Eigen::Vector3d> arc(const Plane& p, const Eigen::Vector2d& c, double r, double from_deg, double to_deg,
                                 int n, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, noise);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double a = (from_deg + (to_deg - from_deg) * i / (n - 1)) * M_PI / 180.0;
    const double rr = r + (noise > 0.0 ? g(rng) : 0.0);
    out.push_back(p.point + (c.x() + rr * std::cos(a)) * p.u + (c.y() + rr * std::sin(a)) * p.v);
  }
  return out;
}

TEST(RansacCircle, ExactOnCleanPoints) {
  const Plane p = tiltedPlane();
  std::mt19937_64 rng(1);
  const Eigen::Vector2d c(0.004, -0.007);
  const auto points = arc(p, c, 0.025, -30.0, 170.0, 25, 0.0, rng);
  for (auto est : {SectionRadiusEstimator::kFit, SectionRadiusEstimator::kFarthest, SectionRadiusEstimator::kQuantile}) {
    RansacCircleParams params;
    params.estimator = est;
    const RansacCircle fit = fitCircleRansac(points, p.point, p.normal, params);
    ASSERT_TRUE(fit.ok);
    EXPECT_LT((fit.centre - (p.point + c.x() * p.u + c.y() * p.v)).norm(), 1e-9);
    EXPECT_NEAR(fit.radius_m, 0.025, 1e-9);
    EXPECT_EQ(fit.inliers, 25u);
    EXPECT_NEAR(fit.arc_deg, 200.0, 1e-6);
    EXPECT_LT(fit.residual_rms_m, 1e-10);
  }
}

TEST(RansacCircle, RobustToOutliers) {
  const Plane p = tiltedPlane();
  std::mt19937_64 rng(2);
  auto points = arc(p, {0.0, 0.0}, 0.03, 0.0, 180.0, 30, 0.0005, rng);
  // 40 % outliers: a background patch and scattered points inside the circle.
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  for (int i = 0; i < 20; ++i) points.push_back(p.point + u(rng) * p.u + u(rng) * p.v);
  RansacCircleParams params;
  params.inlier_threshold_m = 0.002;
  const RansacCircle fit = fitCircleRansac(points, p.point, p.normal, params);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.centre - p.point).norm(), 0.002);
  EXPECT_NEAR(fit.fit_radius_m, 0.03, 0.001);
  EXPECT_GE(fit.inliers, 28u);
  // The same seed, the same circle; a different seed may differ only within noise.
  const RansacCircle again = fitCircleRansac(points, p.point, p.normal, params);
  EXPECT_EQ(again.centre, fit.centre);
  EXPECT_EQ(again.radius_m, fit.radius_m);
}

TEST(RansacCircle, ShortArcsAndTooFewPointsFail) {
  const Plane p = tiltedPlane();
  std::mt19937_64 rng(3);
  EXPECT_FALSE(fitCircleRansac(arc(p, {0, 0}, 0.02, 0.0, 40.0, 20, 0.0, rng), p.point, p.normal).ok);
  EXPECT_FALSE(fitCircleRansac(arc(p, {0, 0}, 0.02, 0.0, 180.0, 5, 0.0, rng), p.point, p.normal).ok);
  // Collinear points have no circle.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 20; ++i) line.push_back(p.point + 0.002 * i * p.u);
  EXPECT_FALSE(fitCircleRansac(line, p.point, p.normal).ok);
}

TEST(RansacCircle, EstimatorsOnANoisyHalfCircle) {
  // 2 mm noise, 24 points over 170 degrees, r = 25 mm, 400 sections: the farthest point is biased
  // by about +2 sigma, the least-squares radius is not.
  const Plane p = tiltedPlane();
  std::mt19937_64 rng(4);
  double fit_sum = 0.0, far_sum = 0.0, q_sum = 0.0;
  int count = 0;
  for (int s = 0; s < 400; ++s) {
    const auto points = arc(p, {0, 0}, 0.025, 5.0, 175.0, 24, 0.002, rng);
    RansacCircleParams params;
    params.seed = std::uint64_t(s);
    params.estimator = SectionRadiusEstimator::kQuantile;
    const RansacCircle fit = fitCircleRansac(points, p.point, p.normal, params);
    if (!fit.ok) continue;
    fit_sum += fit.fit_radius_m;
    far_sum += fit.farthest_m;
    q_sum += fit.radius_m;
    ++count;
  }
  ASSERT_GT(count, 380);
  const double fit = fit_sum / count - 0.025, far = far_sum / count - 0.025, q = q_sum / count - 0.025;
  EXPECT_LT(std::abs(fit), 0.0004);  // unbiased within 1.6 % of the radius
  EXPECT_GT(far, 0.0025);            // the paper's estimator: > +10 % here
  EXPECT_GT(q, fit);
  EXPECT_LT(q, far);
}

TEST(RansacCircle, LeastSquaresFromAPoorGuess) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 12; ++i) pts.emplace_back(1.0 + 0.5 * std::cos(i * 0.4), 2.0 + 0.5 * std::sin(i * 0.4));
  Eigen::Vector2d c(1.2, 1.8);
  double r = 0.3;
  ASSERT_TRUE(fitCircleLeastSquares(pts, c, r));
  EXPECT_LT((c - Eigen::Vector2d(1.0, 2.0)).norm(), 1e-9);
  EXPECT_NEAR(r, 0.5, 1e-9);
}

}  // namespace
}  // namespace twin
