// The before/after difference (cable-description-before-after eqs. 1-3), colour classes (eq. 4)
// and statistical outlier removal on clouds whose answer is known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reconstruction/cable_color_classes.h"
#include "reconstruction/cable_difference.h"
#include "reconstruction/statistical_outlier_removal.h"

namespace twin {
namespace {

std::vector<Eigen::Vector3f> plane(double step, double z) {
  std::vector<Eigen::Vector3f> p;
  for (double x = 0; x <= 0.1 + 1e-9; x += step) {
    for (double y = 0; y <= 0.1 + 1e-9; y += step) p.emplace_back(float(x), float(y), float(z));
  }
  return p;
}

TEST(CableDifference, KeepsExactlyTheAfterPointsFartherThanTheta) {
  const std::vector<Eigen::Vector3f> before = plane(0.0005, 0.0);
  std::vector<Eigen::Vector3f> after = plane(0.0005, 0.0);  // the same board ...
  const std::size_t board = after.size();
  for (int i = 0; i < 50; ++i) {                             // ... and points at known heights
    after.emplace_back(0.05f, 0.05f, float(0.0001 + 0.0002 * i));  // 0.1 .. 9.9 mm
  }
  CableDifferenceParams p;
  p.theta_m = 0.0012;
  p.coverage_m = 0.0;
  const CableDifferenceResult r = cableDifference(before, after, p);
  std::vector<std::size_t> expected;
  for (int i = 0; i < 50; ++i) {
    if (0.0001 + 0.0002 * i > 0.0012) expected.push_back(board + std::size_t(i));
  }
  EXPECT_EQ(r.candidates, expected);
  EXPECT_EQ(r.after_points, after.size());
  // With a coverage of 5 mm, the points above 5 mm are outside what the before scan saw.
  p.coverage_m = 0.005;
  const CableDifferenceResult c = cableDifference(before, after, p);
  for (std::size_t i : c.candidates) EXPECT_LE(after[i].z(), 0.005f + 1e-6f);
  EXPECT_EQ(c.uncovered, std::size_t(25));  // 5.1 .. 9.9 mm
  p.theta_m = 0.0;
  EXPECT_THROW(cableDifference(before, after, p), std::invalid_argument);
}

TEST(CableColorClasses, EuclideanRgbDistanceAndTheNearerTarget) {
  EXPECT_DOUBLE_EQ(colorDistance({10, 20, 30}, {13, 24, 30}), 5.0);
  const std::vector<Rgb8> colors = {{35, 70, 200}, {20, 40, 120}, {40, 160, 70}, {90, 90, 90}, {60, 110, 140}, {255, 0, 0}};
  const std::vector<CableColorTarget> targets = {{"blue", {35, 70, 200}, 90.0}, {"green", {40, 160, 70}, 90.0}};
  const auto classes = classifyByColor(colors, {0, 1, 2, 3, 4, 5}, targets);
  ASSERT_EQ(classes.size(), 2u);
  // (20, 40, 120) is a shaded blue (85 away); (90, 90, 90) is 88 from green; (60, 110, 140) lies
  // within both tolerances and goes to the nearer, blue (74 vs 85).
  EXPECT_EQ(classes[0], (std::vector<std::size_t>{0, 1, 4}));
  EXPECT_EQ(classes[1], (std::vector<std::size_t>{2, 3}));
  const auto only = classifyByColor(colors, {2, 5}, targets);
  EXPECT_EQ(only[0], std::vector<std::size_t>{});
  EXPECT_EQ(only[1], std::vector<std::size_t>{2});
}

TEST(StatisticalOutlierRemoval, DropsIsolatedPointsAndKeepsTheCable) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 0.0003);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(float(0.0001 * i), float(n(rng)), float(n(rng)));  // a dense strand
  const std::size_t strand = pts.size();
  for (int i = 0; i < 20; ++i) pts.emplace_back(float(0.01 * i), 0.02f + float(0.003 * i), 0.01f);  // stray points
  std::vector<std::size_t> all(pts.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const StatisticalOutlierResult r = statisticalOutlierRemoval(pts, all, {16, 2.0});
  std::size_t strays_kept = 0, strand_kept = 0;
  for (std::size_t i : r.inliers) (i < strand ? strand_kept : strays_kept)++;
  EXPECT_EQ(strays_kept, 0u);
  EXPECT_GT(strand_kept, std::size_t(0.97 * double(strand)));
  // PCL's defaults (k = 1, no margin) would cut about half of the strand: why both are set.
  const StatisticalOutlierResult naive = statisticalOutlierRemoval(pts, all, {1, 0.0});
  EXPECT_LT(naive.inliers.size(), std::size_t(0.8 * double(pts.size())));
  EXPECT_THROW(statisticalOutlierRemoval(pts, all, {0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace twin
