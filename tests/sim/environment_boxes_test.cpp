// Environment boxes against a brute-force voxel oracle: every occupied voxel lies in exactly one
// box, nothing else is covered (total volume = voxel count x voxel volume), noise voxels and
// points outside the regions are dropped, and a solid slab becomes one box.
#include "sim/environment_boxes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "twin/core/error.h"

namespace twin::sim {
namespace {

bool inside(const EnvironmentBox& b, const Eigen::Vector3d& p) {
  return ((p - b.centre).cwiseAbs() - 0.5 * b.size).maxCoeff() < 0.0;
}

TEST(EnvironmentBoxes, BoxesCoverExactlyTheOccupiedVoxels) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(0, 9);
  std::uniform_real_distribution<double> frac(0.05, 0.95);
  const double v = 0.05;
  std::set<std::tuple<int, int, int>> truth;
  std::vector<Eigen::Vector3f> points;
  for (int k = 0; k < 300; ++k) {
    const int i = cell(rng), j = cell(rng), l = cell(rng);
    truth.insert({i, j, l});
    for (int m = 0; m < 3; ++m)
      points.emplace_back(Eigen::Vector3d((i + frac(rng)) * v, (j + frac(rng)) * v, (l + frac(rng)) * v).cast<float>());
  }
  // One lonely point: noise (min_points 3).
  points.emplace_back(Eigen::Vector3f(0.52f * 1.0f + 0.0f, 0.0f, 0.0f) + Eigen::Vector3f(0.0f, 0.6f, 0.6f));
  EnvironmentBoxesParams p;
  p.voxel_m = v;
  const EnvironmentBoxesResult res = environmentBoxes(points, {}, p);
  EXPECT_EQ(res.voxels, truth.size());
  EXPECT_EQ(res.noise_voxels, 1u);
  double volume = 0.0;
  for (const EnvironmentBox& b : res.boxes) volume += b.size.prod();
  EXPECT_NEAR(volume, truth.size() * v * v * v, 1e-9);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int l = 0; l < 10; ++l) {
        const Eigen::Vector3d c((i + 0.5) * v, (j + 0.5) * v, (l + 0.5) * v);
        int count = 0;
        for (const EnvironmentBox& b : res.boxes) count += inside(b, c) ? 1 : 0;
        EXPECT_EQ(count, truth.count({i, j, l}) ? 1 : 0) << i << " " << j << " " << l;
      }
  EXPECT_LT(res.boxes.size(), truth.size());  // merging happened
}

TEST(EnvironmentBoxes, SolidSlabIsOneBoxAndRegionsFilter) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 3; ++k) points.emplace_back(0.01f + 0.025f * i, 0.01f + 0.025f * j, -0.09f + 0.03f * k);
  points.emplace_back(5.0f, 5.0f, 5.0f);
  points.emplace_back(5.01f, 5.0f, 5.0f);
  points.emplace_back(5.02f, 5.0f, 5.0f);
  EnvironmentBoxesParams p;
  p.voxel_m = 0.05;
  p.min_points = 1;
  const Eigen::AlignedBox3d region(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(2, 2, 1));
  const EnvironmentBoxesResult res = environmentBoxes(points, {region}, p);
  ASSERT_EQ(res.boxes.size(), 1u);
  EXPECT_NEAR(res.boxes[0].size.x(), 1.0, 1e-9);
  EXPECT_NEAR(res.boxes[0].size.y(), 0.5, 1e-9);
  EXPECT_NEAR(res.boxes[0].size.z(), 0.1, 1e-9);
  EXPECT_EQ(res.points_used, 2400u);
  EXPECT_THROW(environmentBoxes(points, {}, EnvironmentBoxesParams{0.0, 1, 10}), InputError);
  EXPECT_THROW(environmentBoxes(points, {}, EnvironmentBoxesParams{0.05, 1, 1}), InputError);
}

}  // namespace
}  // namespace twin::sim
