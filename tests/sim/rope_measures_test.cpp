// Bend radius and strain against analytic cases: nodes on circles of known radius, a straight
// line, a uniformly stretched polyline; the bend radius rule of 10 diameters.
#include "sim/rope_measures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace twin::sim {
namespace {

TEST(RopeMeasures, BendRadiusOfNodesOnACircleIsTheCircleRadius) {
  for (double R : {0.05, 0.3, 2.0}) {
    std::vector<Eigen::Vector3d> nodes;
    for (int i = 0; i <= 20; ++i) {
      const double a = 0.07 * i;  // 4 degrees apart
      nodes.emplace_back(1.0 + R * std::cos(a), R * std::sin(a), 0.5);
    }
    const std::vector<double> r = bendRadii(nodes);
    EXPECT_TRUE(std::isinf(r.front()));
    EXPECT_TRUE(std::isinf(r.back()));
    for (std::size_t i = 1; i + 1 < r.size(); ++i) EXPECT_NEAR(r[i], R, 1e-9 * R) << i;
  }
}

TEST(RopeMeasures, StraightRopeHasInfiniteBendRadius) {
  std::vector<Eigen::Vector3d> nodes;
  for (int i = 0; i < 5; ++i) nodes.emplace_back(0.1 * i, 0.2 * i, 0.0);
  for (double r : bendRadii(nodes)) EXPECT_TRUE(std::isinf(r));
}

TEST(RopeMeasures, StrainOfAStretchedPolyline) {
  std::vector<Eigen::Vector3d> nodes;
  for (int i = 0; i < 6; ++i) nodes.emplace_back(0.0, 0.0, -0.0202 * i);
  for (double s : linkStrains(nodes, 0.02)) EXPECT_NEAR(s, 0.01, 1e-12);
}

TEST(RopeMeasures, BendRadiusLimitIsTenDiametersUnlessGiven) {
  EXPECT_DOUBLE_EQ(bendRadiusLimit(0.015, 0.0), 0.3);
  EXPECT_DOUBLE_EQ(bendRadiusLimit(0.015, 0.12), 0.12);
  EXPECT_DOUBLE_EQ(bendRadiusLimit(0.015, 0.0, 6.0), 0.18);
}

}  // namespace
}  // namespace twin::sim
