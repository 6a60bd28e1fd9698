// The OBB tree of Algorithm 1 step 2: the PCA box of known point sets, and the leaf rules
// (fewer than N_min points or shorter than L_max; inner boxes split by the plane through the mean
// perpendicular to e1), checked by brute force on the leaves.
#include "reconstruction/obb_tree.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace twin {
namespace {

TEST(OrientedBox, PcaBoxOfARotatedGridBox) {
  // A 0.4 x 0.1 x 0.02 grid of points, rotated and moved.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::Vector3d t(1.0, -2.0, 0.5);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 2; ++k) points.push_back(R * Eigen::Vector3d(-0.2 + 0.01 * i, -0.05 + 0.01 * j, -0.01 + 0.01 * k) + t);
  std::vector<std::size_t> idx(points.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const OrientedBox box = fitOrientedBox(points, idx);
  EXPECT_NEAR(box.half_extents.x(), 0.2, 1e-9);
  EXPECT_NEAR(box.half_extents.y(), 0.05, 1e-9);
  EXPECT_NEAR(box.half_extents.z(), 0.01, 1e-9);
  EXPECT_LT((box.centre - t).norm(), 1e-9);
  EXPECT_NEAR(std::abs(box.axis(0).dot(R.col(0))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(box.axis(1).dot(R.col(1))), 1.0, 1e-9);
  EXPECT_LT((box.axes.transpose() * box.axes - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(box.axes.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(box.length(), 0.4, 1e-9);
  for (const auto& p : points) EXPECT_TRUE(box.contains(p, 1e-9));
  EXPECT_FALSE(box.contains(t + R.col(2) * 0.02));
}

TEST(OrientedBox, SinglePointIsAZeroBox) {
  const std::vector<Eigen::Vector3d> points = {Eigen::Vector3d(1, 2, 3)};
  const OrientedBox box = fitOrientedBox(points, {0});
  EXPECT_EQ(box.half_extents, Eigen::Vector3d::Zero());
  EXPECT_EQ(box.centre, Eigen::Vector3d(1, 2, 3));
}

TEST(ObbTree, LeavesFollowTheRulesAndPartitionThePoints) {
  // A noisy helix-like tube of 6000 points, 1.2 m long.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 6000; ++i) {
    const double s = 1.2 * u(rng), a = 2.0 * M_PI * u(rng);
    const Eigen::Vector3d c(s, 0.2 * std::sin(3.0 * s), 0.1 * std::cos(2.0 * s));
    points.push_back(c + 0.02 * Eigen::Vector3d(0.0, std::cos(a), std::sin(a)));
  }
  std::vector<std::size_t> idx(points.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  ObbTreeParams params;  // Table 5: N_min 128, L_max 0.1 m
  const ObbTree tree = buildObbTree(points, idx, params);
  ASSERT_GT(tree.leaves.size(), 10u);
  EXPECT_EQ(tree.boxes, 2 * tree.leaves.size() - 1);  // a binary tree
  std::vector<int> seen(points.size(), 0);
  for (const OrientedBox& leaf : tree.leaves) {
    EXPECT_TRUE(leaf.point_indices.size() < 128 || leaf.length() < 0.1);
    // Each leaf's box encloses its points (brute force in box coordinates).
    for (std::size_t i : leaf.point_indices) {
      EXPECT_TRUE(leaf.contains(points[i], 1e-9));
      ++seen[i];
    }
    // Its parent was longer than L_max with enough points, so halving cannot make it tiny: a
    // leaf on this tube is at least a few centimetres long.
    EXPECT_GT(leaf.length(), 0.02);
  }
  for (int s : seen) EXPECT_EQ(s, 1);
}

TEST(ObbTree, SmallOrShortSubsetsAreLeaves) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i) points.emplace_back(0.01 * i, 0.0, 0.0);  // 0.99 m, 100 points
  std::vector<std::size_t> idx(points.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  // The paper's rule as it stands: fewer than N_min = 128 points, the root is the only leaf,
  // however long.
  ObbTreeParams paper;
  paper.adapt_min_points_to_density = false;
  EXPECT_EQ(buildObbTree(points, idx, paper).leaves.size(), 1u);
  // N_min 8 and L_max 0.1: halving 0.99 m gives leaves between 0.05 and 0.1 m (or < 8 points).
  ObbTreeParams p;
  p.adapt_min_points_to_density = false;
  p.min_points = 8;
  const ObbTree tree = buildObbTree(points, idx, p);
  EXPECT_GE(tree.leaves.size(), 10u);
  EXPECT_LE(tree.leaves.size(), 20u);
  for (const OrientedBox& leaf : tree.leaves) {
    EXPECT_TRUE(leaf.length() < 0.1 || leaf.point_indices.size() < 8);
    // Split by the plane through the mean perpendicular to e1: a leaf is a contiguous run.
    const auto [lo, hi] = std::minmax_element(leaf.point_indices.begin(), leaf.point_indices.end());
    EXPECT_EQ(*hi - *lo + 1, leaf.point_indices.size());
  }
  EXPECT_TRUE(buildObbTree(points, {}).leaves.empty());
}

TEST(ObbTree, SparseScansLowerNMinSoThatLMaxEndsTheSplitting) {
  // 40 points per metre along a 1.5 m arc (a far, occluded station): an L_max box holds about 4
  // points, so N_min drops to its floor and L_max, not the count, shapes the leaves.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 60; ++i) {
    const double s = 1.5 * i / 59.0;
    points.emplace_back(std::sin(s), 1.0 - std::cos(s), 0.0);
  }
  std::vector<std::size_t> idx(points.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  ObbTreeParams p;
  p.min_points_floor = 4;
  const ObbTree tree = buildObbTree(points, idx, p);
  EXPECT_EQ(tree.min_points_used, 4);
  EXPECT_GE(tree.leaves.size(), 8u);
  for (const OrientedBox& leaf : tree.leaves) EXPECT_TRUE(leaf.length() < 0.1 || leaf.point_indices.size() < 4);
  // Dense (the 6000-point tube above has 5000 points per metre): the paper's N_min stays.
  std::vector<Eigen::Vector3d> dense;
  for (int i = 0; i < 6000; ++i) dense.emplace_back(1.2 * i / 5999.0, 0.0, 0.0);
  std::vector<std::size_t> all(dense.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  EXPECT_EQ(buildObbTree(dense, all).min_points_used, 128);
}

}  // namespace
}  // namespace twin
