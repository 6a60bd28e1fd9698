// The flatness that tells a patch of floor or wall by the robot from a harness
// (internal/segmentation_classes.h), on analytic patches and tubes with the noise of real scans.
#include "reconstruction/internal/segmentation_classes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <utility>

namespace twin::segmentation {
namespace {

ScanGeometry noiseOf(double sigma) {
  ScanGeometry g;
  g.sigma = {sigma};
  return g;
}

std::vector<std::size_t> all(const PointCloud& c) {
  std::vector<std::size_t> v(c.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

// A small patch of floor (30 points, a 10 x 3 strip at 8 mm spacing, 2 mm range noise, like the
// one beside the base of scenarios/demo_occluded): the bare ratio of its least to middle variance
// is above the 0.05 that once called a patch flat, as its middle variance is small too; less the
// noise, it is flat. So is a large one.
TEST(SegmentationFlatness, APatchOfFloorIsFlatWhateverItsSize) {
  const double sigma = 0.002, ball = 0.10;
  for (const auto& [rows, cols] : {std::pair{10, 3}, std::pair{30, 29}}) {
    for (const unsigned seed : {1u, 2u, 3u}) {
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> noise(0.0, sigma);
      PointCloud c;
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) c.positions.emplace_back(0.008f * float(i), 0.008f * float(j), float(noise(rng)));
      }
      EXPECT_LT(flatness(c, all(c), ball, noiseOf(sigma)), kFlatRatio) << rows << " x " << cols << ", seed " << seed;
      if (cols == 3) EXPECT_GT(flatness(c, all(c), ball, noiseOf(0.0)), 0.05) << "the bare ratio of a small patch";
    }
  }
}

// The visible half (or a third) of a tube, from a thin cable to a dress pack, with the noise of
// a scan from across the cell: not flat.
TEST(SegmentationFlatness, APartlySeenTubeIsNot) {
  const double ball = 0.10;
  for (const double r : {0.004, 0.008, 0.016, 0.025}) {
    for (const double sigma : {0.0005, 0.002}) {
      for (const double seen : {std::numbers::pi, std::numbers::pi / 1.5}) {
        std::mt19937_64 rng(7);
        std::normal_distribution<double> noise(0.0, sigma);
        PointCloud c;
        const int around = std::max(6, int(std::ceil(seen * r / 0.002)));  // 2 mm spacing around it
        for (double x = 0.0; x <= 0.3; x += 0.004) {
          for (int k = 0; k <= around; ++k) {
            const double a = -seen / 2 + seen * k / around;
            // Range noise along the view direction (z).
            c.positions.emplace_back(float(x), float(r * std::sin(a)), float(r * std::cos(a) + noise(rng)));
          }
        }
        EXPECT_GT(flatness(c, all(c), ball, noiseOf(sigma)), kFlatRatio)
            << "radius " << r << ", sigma " << sigma << ", arc " << seen;
      }
    }
  }
}

}  // namespace
}  // namespace twin::segmentation
