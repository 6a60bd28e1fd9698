// The harnesses tracked out of their clamps and what is left of their components
// (internal/segmentation_ropes.cpp), on analytic tubes: a piece of another harness seen beside a
// tracked one is not its silhouette, nor is the surface a lost track rode on.
#include "reconstruction/internal/segmentation_classes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace twin::segmentation {
namespace {

// A tracked harness (radius 16 mm, seen from above) leaves a clamp along x and rests at x = 0.2 on
// a thicker pack (25 mm) running along y below it. The pack is hidden but for a sliver beside the
// harness (the rest of it in the harness's shadow or out of view): a piece no track claims, every
// point of it close to the harness's claimed points, yet on the pack's surface, 34 mm and more
// from the harness's axis. It is left over (to be judged against its link), not the harness's.
TEST(SplitByRopes, APieceOfAnotherTubeBesideATrackedHarnessIsLeftOver) {
  const double r = 0.016, R = 0.025, sigma = 0.0005;
  HarnessClamp clamp;
  clamp.name = "c0";
  clamp.body = Eigen::AlignedBox3d(Eigen::Vector3d(-0.018, -0.045, -0.045), Eigen::Vector3d(0.018, 0.045, 0.045));
  clamp.bore_radius_m = r;
  const std::vector<ClampCuttingPlanes> planes = {clampCuttingPlanes(clamp, Eigen::Isometry3d::Identity(), 0)};

  PointCloud cloud;
  std::vector<int> tag;  // 0 harness, 1 pack
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double x = 0.02; x <= 0.40; x += 0.004) {
    for (int k = 0; k < 40; ++k) {
      const double a = 2 * std::numbers::pi * k / 40.0;
      const Eigen::Vector3d p(x, (r + noise(rng)) * std::cos(a), (r + noise(rng)) * std::sin(a));
      if (p.z() < -0.3 * r) continue;  // its underside is not seen
      cloud.positions.push_back(p.cast<float>());
      tag.push_back(0);
    }
  }
  const Eigen::Vector3d pack_axis(0.2, 0.0, -(r + R));
  for (double y = 0.028; y <= 0.040; y += 0.003) {
    for (int k = 0; k < 40; ++k) {
      const double a = 2 * std::numbers::pi * k / 40.0;
      const Eigen::Vector3d p = pack_axis + Eigen::Vector3d((R + noise(rng)) * std::cos(a), y, (R + noise(rng)) * std::sin(a));
      if (p.z() < pack_axis.z() + 0.5 * R) continue;  // its upper side only
      cloud.positions.push_back(p.cast<float>());
      tag.push_back(1);
    }
  }
  std::vector<std::size_t> points(cloud.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = i;
  DerivedThresholds th;
  th.sigma = sigma;
  th.spacing = 0.004;
  th.noise_min_points = 10;
  const std::vector<float> distance(cloud.size(), 0.05f);
  const RopeSplit split = splitByRopes(cloud, points, distance, planes, {clamp}, th, 0.008);

  std::size_t pack = 0, pack_in_rope = 0, pack_left = 0, harness = 0, harness_in_rope = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) (tag[i] == 1 ? pack : harness) += 1;
  ASSERT_GT(pack, 30u);
  for (const std::vector<std::size_t>& rope : split.ropes) {
    for (std::size_t i : rope) (tag[i] == 1 ? pack_in_rope : harness_in_rope) += 1;
  }
  for (const std::vector<std::size_t>& left : split.leftovers) {
    for (std::size_t i : left) pack_left += tag[i] == 1;
  }
  ASSERT_EQ(split.ropes.size(), 1u);
  EXPECT_GE(double(harness_in_rope), 0.95 * double(harness)) << harness_in_rope << " of " << harness;
  EXPECT_EQ(pack_in_rope, 0u);
  EXPECT_EQ(pack_left, pack);
}

// The harness rests along the top of the pack and goes out of sight at x = 0.35; the pack runs on
// to x = 0.9. Its track follows the pack's top (a harness radius below the harness's axis, in the
// claim band) until it loses that too. The pack's points it took there go back to what is left;
// the harness's own, to the last seen one, stay the harness's.
TEST(SplitByRopes, ThePackALostTrackRodeOnIsLeftOver) {
  const double r = 0.016, R = 0.025, sigma = 0.0005, vanish = 0.35;
  HarnessClamp clamp;
  clamp.name = "c0";
  clamp.body = Eigen::AlignedBox3d(Eigen::Vector3d(-0.018, -0.045, -0.045), Eigen::Vector3d(0.018, 0.045, 0.045));
  clamp.bore_radius_m = r;
  const std::vector<ClampCuttingPlanes> planes = {clampCuttingPlanes(clamp, Eigen::Isometry3d::Identity(), 0)};

  PointCloud cloud;
  std::vector<int> tag;  // 0 harness, 1 pack
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double x = 0.02; x <= vanish; x += 0.004) {
    for (int k = 0; k < 40; ++k) {
      const double a = 2 * std::numbers::pi * k / 40.0;
      const Eigen::Vector3d p(x, (r + noise(rng)) * std::cos(a), (r + noise(rng)) * std::sin(a));
      if (p.z() < -0.3 * r) continue;  // its underside is not seen
      cloud.positions.push_back(p.cast<float>());
      tag.push_back(0);
    }
  }
  for (double x = 0.15; x <= 0.9; x += 0.004) {
    for (int k = 0; k < 40; ++k) {
      const double a = 2 * std::numbers::pi * k / 40.0;
      const Eigen::Vector3d p(x, (R + noise(rng)) * std::cos(a), -(r + R) + (R + noise(rng)) * std::sin(a));
      if (p.z() < -(r + R)) continue;                          // its upper side only,
      if (x < vanish + 0.02 && std::abs(p.y()) < r) continue;  // and not under the harness
      cloud.positions.push_back(p.cast<float>());
      tag.push_back(1);
    }
  }
  std::vector<std::size_t> points(cloud.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = i;
  DerivedThresholds th;
  th.sigma = sigma;
  th.spacing = 0.004;
  th.noise_min_points = 10;
  const std::vector<float> distance(cloud.size(), 0.05f);
  const RopeSplit split = splitByRopes(cloud, points, distance, planes, {clamp}, th, 0.008);

  std::size_t pack = 0, pack_in_rope = 0, harness = 0, harness_in_rope = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) (tag[i] == 1 ? pack : harness) += 1;
  for (const std::vector<std::size_t>& rope : split.ropes) {
    for (std::size_t i : rope) (tag[i] == 1 ? pack_in_rope : harness_in_rope) += 1;
  }
  ASSERT_EQ(split.ropes.size(), 1u);
  EXPECT_GE(double(harness_in_rope), 0.97 * double(harness)) << harness_in_rope << " of " << harness;
  EXPECT_LT(double(pack_in_rope), 0.01 * double(pack)) << pack_in_rope << " of " << pack;
}

}  // namespace
}  // namespace twin::segmentation
