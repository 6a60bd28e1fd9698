// The distance field against brute force: the 1-D transform exactly, the grid within one voxel
// diagonal everywhere in its region, and the k-d tree's nearest point exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision/environment_distance_field.h"
#include "collision_test_scenes.h"

namespace twin {
namespace {

TEST(SquaredDistanceTransform1d, MatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 50.0f);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + int(rng() % 40);
    const auto un = static_cast<std::size_t>(n);
    std::vector<float> f(un), d(un), z(un + 1);
    std::vector<int> v(un);
    for (auto& x : f) x = (rng() % 3 == 0) ? std::numeric_limits<float>::infinity() : std::floor(u(rng));
    squaredDistanceTransform1d(f.data(), d.data(), n, v.data(), z.data());
    for (int q = 0; q < n; ++q) {
      float best = std::numeric_limits<float>::infinity();
      for (int p = 0; p < n; ++p) best = std::min(best, float((q - p) * (q - p)) + f[std::size_t(p)]);
      EXPECT_EQ(d[std::size_t(q)], best) << "n " << n << " q " << q;
    }
  }
}

TEST(EnvironmentDistanceField, WithinOneVoxelDiagonalAndExactNearest) {
  std::vector<Eigen::Vector3f> points;
  test::addBoxSurface(points, {0.0, 0.0, 0.0}, {0.6, 0.4, 0.3}, 0.01);
  test::addSheet(points, {-0.5, -0.5, -0.2}, {1.6, 0, 0}, {0, 1.4, 0}, 0.02);  // a floor
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> jitter(-0.004f, 0.004f);
  for (auto& p : points) p += Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng));
  const std::vector<Eigen::Vector3f> copy = points;
  DistanceFieldParams params;
  params.voxel_m = 0.02;
  params.truncation_m = 0.4;
  const EnvironmentDistanceField field(points, params);
  EXPECT_NEAR(field.maxError(), std::sqrt(3.0) * 0.02, 1e-12);
  std::uniform_real_distribution<double> ux(-0.4, 1.0), uy(-0.4, 0.8), uz(-0.15, 0.6);
  int near_margin = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d q(ux(rng), uy(rng), uz(rng));
    double brute = INFINITY;
    std::size_t arg = 0;
    for (std::size_t k = 0; k < copy.size(); ++k) {
      const double d = (copy[k].cast<double>() - q).norm();
      if (d < brute) brute = d, arg = k;
    }
    if (brute < params.truncation_m) {
      EXPECT_LE(std::abs(field.approximate(q) - brute), field.maxError() + 1e-6) << q.transpose();
    } else {
      EXPECT_GE(field.approximate(q), params.truncation_m - field.maxError());
    }
    const EnvironmentPoint n = field.nearest(q);
    ASSERT_TRUE(n.found);
    EXPECT_NEAR(n.distance, brute, 1e-6);  // exact (float points, double query)
    EXPECT_NEAR((n.point - copy[arg].cast<double>()).norm(), 0.0, 1e-6);
    if (brute < 0.1) ++near_margin;
    std::vector<std::uint32_t> within;
    field.pointsWithin(q, brute + 0.01, within);
    std::size_t expected = 0;
    for (const auto& p : copy) expected += (p.cast<double>() - q).norm() <= brute + 0.01 ? 1 : 0;
    EXPECT_GE(within.size(), expected);
  }
  EXPECT_GT(near_margin, 40);  // the queries do test the region near the surfaces
}

// With a region, points beyond region + truncation are left out of the grid; the field minus its
// error must still never exceed the exact distance: inside the grid box (near those points, and
// where the nearest grid point is farther than they are) and outside it.
TEST(EnvironmentDistanceField, LowerBoundHoldsWithPointsLeftOutOfTheGrid) {
  std::vector<Eigen::Vector3f> points;
  test::addSheet(points, {0.0, 0.0, 0.0}, {0.4, 0, 0}, {0, 0.4, 0}, 0.01);   // in the region
  test::addSheet(points, {0.75, 0.0, 0.0}, {0.0, 0.4, 0}, {0, 0, 0.4}, 0.01);  // beyond the padded region
  const std::vector<Eigen::Vector3f> copy = points;
  DistanceFieldParams params;
  params.voxel_m = 0.02;
  params.truncation_m = 0.2;
  params.region = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0.4, 0.3));
  const EnvironmentDistanceField field(points, params);
  ASSERT_LT(field.stats().grid_points, copy.size());  // the far sheet is left out
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.5, 2.0), uy(-0.3, 0.7), uz(-0.3, 0.7);
  int inside_near_far_sheet = 0;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3d q(ux(rng), uy(rng), uz(rng));
    double brute = INFINITY;
    for (const auto& p : copy) brute = std::min(brute, (p.cast<double>() - q).norm());
    const double a = field.approximate(q);
    EXPECT_LE(a - field.maxError(), brute + 1e-6) << q.transpose();
    if (params.region->contains(q) && brute < params.truncation_m) EXPECT_LE(std::abs(a - brute), field.maxError() + 1e-6);
    if (q.x() > 0.6 && q.x() < 0.7) ++inside_near_far_sheet;  // in the grid box, nearer the far sheet
  }
  EXPECT_GT(inside_near_far_sheet, 10);
}

TEST(EnvironmentDistanceField, EmptyEnvironmentIsFarAway) {
  const EnvironmentDistanceField field({});
  EXPECT_TRUE(field.empty());
  EXPECT_TRUE(std::isinf(field.approximate({0, 0, 0})));
  EXPECT_FALSE(field.nearest({0, 0, 0}).found);
}

}  // namespace
}  // namespace twin
