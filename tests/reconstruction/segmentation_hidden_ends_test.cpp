// The hidden end of a dynamic harness seen out of one clamp (internal/segmentation_hidden_ends.cpp)
// on hand-made segmentations: the free clamp its open end points to, nearest pairs first, never a
// clamp behind the seen one or one that holds another harness.
#include "reconstruction/internal/segmentation_classes.h"

#include <gtest/gtest.h>

#include "test_clamps.h"

namespace twin::segmentation {
namespace {

ClampCuttingPlanes clampAt(const Eigen::Vector3d& at, int index) { return test::ringClampAt(at, 0.0, index); }

struct Scene {
  PointCloud cloud;
  SegmentationResult seg;
  // A dynamic segment of points along the straight line from `from` to `to`, held by `clamps`.
  void addDynamic(const Eigen::Vector3d& from, const Eigen::Vector3d& to, std::vector<int> clamps) {
    HarnessSegment s;
    s.id = std::int32_t(seg.segments.size());
    s.kind = HarnessSegment::Kind::kDynamic;
    s.clamps = std::move(clamps);
    s.unknown_ends = s.clamps.size() < 2;
    for (int k = 0; k <= 20; ++k) {
      cloud.positions.push_back((from + (to - from) * (k / 20.0)).cast<float>());
      seg.label.push_back(std::int32_t(PointLabel::kDynamicHarness));
      seg.instance.push_back(s.id);
    }
    s.points = 21;
    seg.segments.push_back(s);
  }
};

TEST(InferHiddenEnds, AOneClampHarnessRunsToTheFreeClampItsOpenEndPointsTo) {
  Scene sc;
  // c0 at the origin holds a harness seen from it up to x = 0.4; c1 at x = 0.8 holds nothing seen;
  // c2 behind c0 (x = -0.3) holds nothing either, but the seen part runs away from it.
  sc.seg.clamp_planes = {clampAt({0, 0, 0}, 0), clampAt({0.8, 0, 0}, 1), clampAt({-0.3, 0, 0}, 2)};
  sc.addDynamic({0.03, 0, 0}, {0.4, 0, -0.1}, {0});
  inferHiddenEnds(sc.cloud, sc.seg);
  const HarnessSegment& s = sc.seg.segments[0];
  EXPECT_EQ(s.clamps, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.inferred_clamps, (std::vector<int>{1}));
  EXPECT_TRUE(s.unknown_ends);  // the scan still did not show that end
}

TEST(InferHiddenEnds, NeverTheClampBehindNorOneThatHoldsAHarness) {
  Scene sc;
  sc.seg.clamp_planes = {clampAt({0, 0, 0}, 0), clampAt({0.8, 0, 0}, 1), clampAt({-0.3, 0, 0}, 2), clampAt({1.2, 0, 0}, 3)};
  sc.addDynamic({0.03, 0, 0}, {0.4, 0, -0.1}, {0});
  sc.addDynamic({0.83, 0, 0}, {1.17, 0, 0}, {1, 3});  // c1 and c3 hold another harness
  inferHiddenEnds(sc.cloud, sc.seg);
  EXPECT_EQ(sc.seg.segments[0].clamps, (std::vector<int>{0}));  // c2 lies behind c0: left open
  EXPECT_TRUE(sc.seg.segments[0].inferred_clamps.empty());
  EXPECT_EQ(sc.seg.segments[1].clamps, (std::vector<int>{1, 3}));
  EXPECT_TRUE(sc.seg.segments[1].inferred_clamps.empty());
}

TEST(InferHiddenEnds, TwoOpenHarnessesAndTwoFreeClampsPairNearestFirst) {
  Scene sc;
  // Harness A out of c0 ends 0.1 m from c3; harness B out of c1 ends nearer c3 (0.36 m) than c2
  // (0.73 m). A's pair is the nearest of all, so A takes c3 and B the clamp left, c2.
  sc.seg.clamp_planes = {clampAt({0, 0, 0}, 0), clampAt({0, 1, 0}, 1), clampAt({1, 1, 0}, 2), clampAt({1, 0, 0}, 3)};
  sc.addDynamic({0.03, 0, 0}, {0.9, 0, 0}, {0});
  sc.addDynamic({0.03, 1, 0}, {0.8, 0.3, 0}, {1});
  inferHiddenEnds(sc.cloud, sc.seg);
  EXPECT_EQ(sc.seg.segments[0].clamps, (std::vector<int>{0, 3}));
  EXPECT_EQ(sc.seg.segments[0].inferred_clamps, (std::vector<int>{3}));
  EXPECT_EQ(sc.seg.segments[1].clamps, (std::vector<int>{1, 2}));
  EXPECT_EQ(sc.seg.segments[1].inferred_clamps, (std::vector<int>{2}));
}

}  // namespace
}  // namespace twin::segmentation
