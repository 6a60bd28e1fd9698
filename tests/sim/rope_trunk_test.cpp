// The trunk of a branched harness (sim/rope_trunk.h) against trees whose thick and longest
// clamp-to-clamp paths are known by construction.
#include "sim/rope_trunk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace twin::sim {
namespace {

using V = Eigen::Vector3d;

// Points from a to b every `step` m (both ends included).
std::vector<V> line(const V& a, const V& b, double step = 0.01) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  std::vector<V> out;
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

TEST(RopeTrunk, BranchedHarnessTakesTheLongestClampToClampPath) {
  // A Y: clamps c0 at (-0.4,0,0), c1 at (0.6,0,0), c2 at (0,-0.1,0) near the junction J = origin.
  // Reconstruction order: each branch from its end to the junction. Trunk = c0 -> J -> c1 (1.0 m).
  const V j(0, 0, 0), e0(-0.4, 0, 0), e1(0.6, 0, 0), e2(0, -0.1, 0);
  std::vector<TrunkBranch> tree = {{line(e0, j), {0.02}, {}}, {line(e2, j), {0.01}, {}}, {line(e1, j), {0.03}, {}}};
  // The last branch was not seen between x = 0.2 and 0.3 (stored from its end, so reversed in the
  // trunk): its flags must follow its points.
  for (const V& p : tree[2].centerline) tree[2].interpolated.push_back(p.x() > 0.2 - 1e-9 && p.x() < 0.3 + 1e-9);
  // Clamps a few mm off the ends (the clamp holds the harness; the scan stops short of it).
  const std::vector<V> clamps = {e0 + V(-0.005, 0, 0), e2 + V(0, -0.004, 0), e1 + V(0.006, 0, 0)};
  const RopeTrunk t = ropeTrunk(tree, clamps);
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.clamp_a, 0u);
  EXPECT_EQ(t.clamp_b, 2u);
  EXPECT_EQ(t.branches, (std::vector<std::size_t>{0, 2}));
  EXPECT_NEAR(t.length_m, 1.0, 1e-9);
  ASSERT_EQ(t.centerline.size(), t.radius.size());
  ASSERT_EQ(t.centerline.size(), t.interpolated.size());
  std::size_t guessed = 0;
  for (std::size_t i = 0; i < t.centerline.size(); ++i) {
    const double x = t.centerline[i].x();
    EXPECT_EQ(t.interpolated[i], x > 0.2 - 1e-9 && x < 0.3 + 1e-9) << i << " at x " << x;
    guessed += t.interpolated[i];
  }
  EXPECT_EQ(guessed, 11u);
  EXPECT_EQ(t.centerline.front(), e0);
  EXPECT_EQ(t.centerline.back(), e1);
  // The junction appears once, and the radius follows the branch each point came from.
  int at_junction = 0;
  for (std::size_t i = 0; i < t.centerline.size(); ++i) {
    if (t.centerline[i] == j) ++at_junction;
    if (t.centerline[i].x() < -1e-9) {
      EXPECT_EQ(t.radius[i], 0.02) << i;
    } else if (t.centerline[i].x() > 1e-9) {
      EXPECT_EQ(t.radius[i], 0.03) << i;
    }
  }
  EXPECT_EQ(at_junction, 1);
  // Monotone in x: no branch runs backwards.
  for (std::size_t i = 1; i < t.centerline.size(); ++i) EXPECT_GT(t.centerline[i].x(), t.centerline[i - 1].x()) << i;
}

// The demo's forearm tree: a 16 mm trunk from c0 over the junction to c1 and a long 12 mm branch
// to c2. The longest path (c1 - J - c2, 1.88 m) runs out along the branch; the trunk is the thick
// path c0 - J - c1 (1.6 m).
std::vector<TrunkBranch> forearmTree(double branch_radius) {
  const V j(0, 0, 0), e0(-0.72, 0, 0), e1(0.88, 0, 0), e2(0, -1.0, 0);
  return {{line(e0, j), {0.016}, {}}, {line(e1, j), {0.0165}, {}}, {line(e2, j), {branch_radius}, {}}};
}
const std::vector<V> kForearmClamps = {V(-0.725, 0, 0), V(0.886, 0, 0), V(0, -1.004, 0)};

TEST(RopeTrunk, TheThickPathWinsOverALongerOneThroughAThinBranch) {
  const RopeTrunk t = ropeTrunk(forearmTree(0.012), kForearmClamps);
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.clamp_a, 0u);
  EXPECT_EQ(t.clamp_b, 1u);
  EXPECT_EQ(t.branches, (std::vector<std::size_t>{0, 1}));
  EXPECT_NEAR(t.length_m, 1.6, 1e-9);
  for (double r : t.radius) EXPECT_GE(r, 0.016);
}

TEST(RopeTrunk, RadiiAlikeWithinTheFractionLeaveTheLongestPath) {
  // The branch 6 % thinner than the trunk: within the scatter of fitted radii, so the longest path.
  const RopeTrunk t = ropeTrunk(forearmTree(0.015), kForearmClamps);
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.clamp_a, 1u);
  EXPECT_EQ(t.clamp_b, 2u);
  EXPECT_NEAR(t.length_m, 1.88, 1e-9);
  // ... and a stricter fraction calls the branch thinner.
  const RopeTrunk strict = ropeTrunk(forearmTree(0.015), kForearmClamps, 1e-4, 0.95);
  EXPECT_EQ(strict.clamp_a, 0u);
  EXPECT_EQ(strict.clamp_b, 1u);
}

TEST(RopeTrunk, UnbranchedHarnessIsItsOneBranchWhicheverWayItRuns) {
  const V a(0, 0, 1), b(0.5, 0.2, 0.8);
  const RopeTrunk t = ropeTrunk({{line(b, a), {0.015}, {}}}, {a, b});
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.clamp_a, 0u);
  EXPECT_EQ(t.clamp_b, 1u);
  EXPECT_EQ(t.centerline.front(), a);  // turned round to run from clamp a
  EXPECT_EQ(t.centerline.back(), b);
  EXPECT_NEAR(t.length_m, (b - a).norm(), 1e-12);
}

TEST(RopeTrunk, ChainOfBranchesThroughTwoJunctions) {
  // c0 - J1 - J2 - c1 with a short side branch at each junction (to c2, c3); stored in mixed
  // directions. The longest clamp pair is c0 - c1 (0.3 + 0.4 + 0.5).
  const V c0(0, 0, 0), j1(0.3, 0, 0), j2(0.7, 0, 0), c1(1.2, 0, 0), c2(0.3, 0.1, 0), c3(0.7, -0.1, 0);
  std::vector<TrunkBranch> tree = {{line(j1, c0), {}, {}}, {line(c2, j1), {}, {}}, {line(j1, j2), {}, {}},
                                   {line(c1, j2), {}, {}}, {line(j2, c3), {}, {}}};
  const RopeTrunk t = ropeTrunk(tree, {c2, c0, c3, c1});
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.clamp_a, 1u);
  EXPECT_EQ(t.clamp_b, 3u);
  EXPECT_EQ(t.branches, (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_NEAR(t.length_m, 1.2, 1e-9);
  EXPECT_EQ(t.centerline.front(), c0);
  EXPECT_EQ(t.centerline.back(), c1);
  for (double r : t.radius) EXPECT_EQ(r, 0.0);
}

TEST(RopeTrunk, ClampsOnOneEndFindNoTrunk) {
  const V a(0, 0, 0), b(1, 0, 0);
  EXPECT_FALSE(ropeTrunk({{line(a, b), {0.01}, {}}}, {a, a + V(0, 0, 0.001)}).found);
  EXPECT_FALSE(ropeTrunk({}, {a, b}).found);
  EXPECT_FALSE(ropeTrunk({{line(a, b), {0.01}, {}}}, {a}).found);
}

}  // namespace
}  // namespace twin::sim
