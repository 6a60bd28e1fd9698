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

constexpr double kR = 0.016, kPackR = 0.025, kSigma = 0.0005;

// Points tagged 0 (the tracked harness, radius kR) or 1 (a thicker untracked pack, kPackR).
struct Scene {
  PointCloud cloud;
  std::vector<int> tag;
  std::mt19937_64 rng{5};
  std::normal_distribution<double> noise{0.0, kSigma};
  // A ring of 40 surface points round `centre` in the plane spanned by u and v, of radius r; kept
  // where `seen` says.
  template <class Seen>
  void ring(const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double r, int id, Seen seen) {
    for (int k = 0; k < 40; ++k) {
      const double a = 2 * std::numbers::pi * k / 40.0;
      const Eigen::Vector3d p = centre + (r + noise(rng)) * std::cos(a) * u + (r + noise(rng)) * std::sin(a) * v;
      if (!seen(p)) continue;
      cloud.positions.push_back(p.cast<float>());
      tag.push_back(id);
    }
  }
};

struct Outcome {
  std::size_t ropes = 0, harness = 0, harness_in_rope = 0, pack = 0, pack_in_rope = 0, pack_left = 0;
};

// splitByRopes with one clamp at the origin (bore kR, along x) on every point of the scene.
Outcome split(const Scene& s) {
  HarnessClamp clamp;
  clamp.name = "c0";
  clamp.body = Eigen::AlignedBox3d(Eigen::Vector3d(-0.018, -0.045, -0.045), Eigen::Vector3d(0.018, 0.045, 0.045));
  clamp.bore_radius_m = kR;
  const std::vector<ClampCuttingPlanes> planes = {clampCuttingPlanes(clamp, Eigen::Isometry3d::Identity(), 0)};
  std::vector<std::size_t> points(s.cloud.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = i;
  DerivedThresholds th;
  th.sigma = kSigma;
  th.spacing = 0.004;
  th.noise_min_points = 10;
  const std::vector<float> distance(s.cloud.size(), 0.05f);
  const RopeSplit split = splitByRopes(s.cloud, points, distance, planes, {clamp}, th, 0.008);
  Outcome o;
  o.ropes = split.ropes.size();
  for (std::size_t i = 0; i < s.cloud.size(); ++i) (s.tag[i] == 1 ? o.pack : o.harness) += 1;
  for (const std::vector<std::size_t>& rope : split.ropes) {
    for (std::size_t i : rope) (s.tag[i] == 1 ? o.pack_in_rope : o.harness_in_rope) += 1;
  }
  for (const std::vector<std::size_t>& left : split.leftovers) {
    for (std::size_t i : left) o.pack_left += s.tag[i] == 1;
  }
  return o;
}

// A tracked harness (seen from above) leaves a clamp along x and rests at x = 0.2 on a thicker
// pack running along y below it. The pack is hidden but for a sliver beside the harness (the rest
// of it in the harness's shadow or out of view): a piece no track claims, every point of it close
// to the harness's claimed points, yet on the pack's surface, 34 mm and more from the harness's
// axis. It is left over (to be judged against its link), not the harness's.
TEST(SplitByRopes, APieceOfAnotherTubeBesideATrackedHarnessIsLeftOver) {
  Scene s;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  for (double at = 0.02; at <= 0.40; at += 0.004)
    s.ring(at * x, y, z, kR, 0, [](const Eigen::Vector3d& p) { return p.z() >= -0.3 * kR; });  // not its underside
  const Eigen::Vector3d pack_axis(0.2, 0.0, -(kR + kPackR));
  for (double at = 0.028; at <= 0.040; at += 0.003)
    s.ring(pack_axis + at * y, x, z, kPackR, 1, [&](const Eigen::Vector3d& p) { return p.z() >= pack_axis.z() + 0.5 * kPackR; });
  const Outcome o = split(s);
  ASSERT_GT(o.pack, 30u);
  ASSERT_EQ(o.ropes, 1u);
  EXPECT_GE(double(o.harness_in_rope), 0.95 * double(o.harness)) << o.harness_in_rope << " of " << o.harness;
  EXPECT_EQ(o.pack_in_rope, 0u);
  EXPECT_EQ(o.pack_left, o.pack);
}

// The harness rests along the top of the pack and goes out of sight at x = 0.35; the pack runs on
// to x = 0.9. Its track follows the pack's top (a harness radius below the harness's axis, in the
// claim band) until it loses that too. The pack's points it took there go back to what is left;
// the harness's own, to the last seen one, stay the harness's.
TEST(SplitByRopes, ThePackALostTrackRodeOnIsLeftOver) {
  Scene s;
  s.rng.seed(11);
  const double vanish = 0.35;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  for (double at = 0.02; at <= vanish; at += 0.004)
    s.ring(at * x, y, z, kR, 0, [](const Eigen::Vector3d& p) { return p.z() >= -0.3 * kR; });
  for (double at = 0.15; at <= 0.9; at += 0.004) {
    // Its upper side only, and not where it lies under the harness.
    s.ring(Eigen::Vector3d(at, 0, -(kR + kPackR)), y, z, kPackR, 1, [&](const Eigen::Vector3d& p) {
      return p.z() >= -(kR + kPackR) && !(at < vanish + 0.02 && std::abs(p.y()) < kR);
    });
  }
  const Outcome o = split(s);
  ASSERT_EQ(o.ropes, 1u);
  EXPECT_GE(double(o.harness_in_rope), 0.97 * double(o.harness)) << o.harness_in_rope << " of " << o.harness;
  EXPECT_LT(double(o.pack_in_rope), 0.01 * double(o.pack)) << o.pack_in_rope << " of " << o.pack;
}

}  // namespace
}  // namespace twin::segmentation
