// Algorithm 1: step 1 keeps the big components and drops specks; step 3 grows along the harness
// without turning sharper than theta_th or jumping farther than D_th; the whole estimate on a
// one-sided scan of an arc stays within a radius of the truth axis (the OBB centres sit off the
// axis where the backside is unseen; Sec. 5.2 refines them); arc-length resampling.
#include "reconstruction/harness_centerline.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <random>

#include "reconstruction/tube_scan_fixture.h"

namespace twin {
namespace {

TEST(HarnessCenterline, ComponentsKeepTheBigPiecesOnly) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(0.005 * i, 0.0, 0.0);        // 200: kept
  for (int i = 0; i < 100; ++i) pts.emplace_back(0.005 * i, 0.5, 0.0);        // 100: >= 5 % kept
  for (int i = 0; i < 5; ++i) pts.emplace_back(2.0 + 0.005 * i, 0.0, 0.0);    // 5: noise
  pts.emplace_back(-1.0, -1.0, -1.0);                                         // 1: noise
  const ComponentFilterResult r = keepLargestComponents(pts, 0.006, 0.05);
  EXPECT_EQ(r.components, 4u);
  EXPECT_EQ(r.largest, 200u);
  ASSERT_EQ(r.kept.size(), 300u);
  for (std::size_t i = 0; i < 300; ++i) EXPECT_EQ(r.kept[i], i);
  EXPECT_NEAR(medianPointSpacing(pts), 0.005, 1e-7);  // float search
}

TEST(HarnessCenterline, PolylineRespectsDistanceAndAngle) {
  // Centres along x every 5 cm, then a right-angle turn, and a stray centre 30 cm off.
  std::vector<Eigen::Vector3d> c, t;
  for (int i = 0; i < 10; ++i) c.emplace_back(0.05 * i, 0.0, 0.0);
  for (int i = 1; i <= 4; ++i) c.emplace_back(0.45, 0.05 * i, 0.0);
  c.emplace_back(0.2, 0.3, 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) t.emplace_back(i >= 10 && i < 14 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX());
  PolylineGrowthParams p;  // D_th 0.15, theta_th 45
  p.bridge_distance_m = 0.0;  // no gap crossing here (the next test)
  const auto line = growLongestPolyline(c, t, p);
  // The 90-degree turn stops the growth: the 10 centres along x.
  ASSERT_EQ(line.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(std::min(line[i], 9 - line[i]), std::min(i, 9 - i));
  // With theta_th 95 degrees the turn is followed.
  p.angle_deg = 95.0;
  EXPECT_EQ(growLongestPolyline(c, t, p).size(), 14u);
  // With D_th 4 cm nothing links.
  p.distance_m = 0.04;
  EXPECT_EQ(growLongestPolyline(c, t, p).size(), 1u);
}

// An occlusion gap of 25 cm between two runs of centres along x: D_th (15 cm) stops the growth,
// the bridge (30 cm, within theta_th) carries it across, in whichever run it started. A stray
// centre 20 cm off at a right angle to the end stays out (theta_th), as does a run beyond 30 cm.
TEST(HarnessCenterline, OcclusionGapsAreBridgedWithinTheAngle) {
  std::vector<Eigen::Vector3d> c, t;
  for (int i = 0; i < 6; ++i) c.emplace_back(0.05 * i, 0.0, 0.0);          // 0..5: x 0 .. 0.25
  for (int i = 0; i < 4; ++i) c.emplace_back(0.50 + 0.05 * i, 0.0, 0.0);   // 6..9: x 0.50 .. 0.65
  c.emplace_back(0.65, 0.20, 0.0);                                           // 10: at a right angle
  for (int i = 0; i < 3; ++i) c.emplace_back(1.00 + 0.05 * i, 0.0, 0.0);   // 11..13: 35 cm on
  for (std::size_t i = 0; i < c.size(); ++i) t.emplace_back(Eigen::Vector3d::UnitX());
  PolylineGrowthParams p;
  p.bridge_distance_m = 0.0;
  EXPECT_EQ(growLongestPolyline(c, t, p).size(), 6u);  // the longer run alone
  p.bridge_distance_m = 0.30;
  const auto line = growLongestPolyline(c, t, p);
  ASSERT_EQ(line.size(), 10u);
  std::vector<std::size_t> sorted(line.begin(), line.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(sorted[i], i);
  // Ordered along x (either way round).
  const double sign = c[line.back()].x() > c[line.front()].x() ? 1.0 : -1.0;
  for (std::size_t i = 1; i < line.size(); ++i) EXPECT_GT(sign * (c[line[i]].x() - c[line[i - 1]].x()), 0.0) << i;
  // A bridge no longer than D_th is no bridge.
  p.bridge_distance_m = 0.15;
  EXPECT_EQ(growLongestPolyline(c, t, p).size(), 6u);
}

TEST(HarnessCenterline, OneSidedArcScanStaysNearTheAxis) {
  const auto scan = test::scanTube(test::arcCenterline(0.4, 120.0), 0.025, Eigen::Vector3d(0, -3.0, 1.3),
                                   0.07 * M_PI / 180.0, 0.002, 21);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : scan.cloud.positions) pts.push_back(p.cast<double>());
  const CenterlineEstimate e = estimateCenterline(pts, {}, CenterlineParams{});
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_EQ(e.component.size(), pts.size());
  EXPECT_GE(e.polyline_centres, 6u);
  EXPECT_EQ(e.polyline_centres + 2, e.polyline.size());  // both free ends extended to the last points
  const CurveSamples s = sampleByArcLength(e.curve, 0.01);
  const double truth_length = 0.4 * 120.0 * M_PI / 180.0;
  EXPECT_GT(s.length_m, 0.8 * truth_length);
  EXPECT_LT(s.length_m, 1.05 * truth_length);
  for (const auto& p : s.points) EXPECT_LT(test::distanceToPolyline(p, scan.centerline), 0.025 * 1.2);
  EXPECT_NEAR(e.rough_radius_m, 0.025, 0.008);
}

TEST(HarnessCenterline, ClampEndsBecomeTheCurveEnds) {
  const auto scan = test::scanTube(test::straightCenterline(0.8), 0.025, Eigen::Vector3d(0, -3.0, 1.3),
                                   0.07 * M_PI / 180.0, 0.002, 22);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : scan.cloud.positions) pts.push_back(p.cast<double>());
  CenterlineEnd a{Eigen::Vector3d(0.45, 0, 1), Eigen::Vector3d(-1, 0, 0)};
  CenterlineEnd b{Eigen::Vector3d(-0.45, 0, 1), Eigen::Vector3d(1, 0, 0)};
  const CenterlineEstimate e = estimateCenterline(pts, {a, b}, CenterlineParams{});
  ASSERT_TRUE(e.ok);
  EXPECT_LT((e.polyline.front() - a.point).norm(), 1e-12);
  EXPECT_LT((e.polyline.back() - b.point).norm(), 1e-12);
  // The spline runs from a to b (least squares: near, not through).
  EXPECT_LT((e.curve.evaluate(0.0) - a.point).norm(), 0.03);
  EXPECT_LT((e.curve.evaluate(1.0) - b.point).norm(), 0.03);
}

TEST(HarnessCenterline, ArcLengthSamplesAreEquallySpaced) {
  const BSplineCurve line(3, BSplineCurve::clampedUniformKnots(3, 1),
                          {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.2, 0, 0),
                           Eigen::Vector3d(0.305, 0, 0)});
  const CurveSamples s = sampleByArcLength(line, 0.01);
  ASSERT_EQ(s.points.size(), 32u);  // 0, 0.01, ..., 0.30, 0.305
  for (std::size_t i = 0; i + 1 < s.points.size(); ++i) {
    EXPECT_NEAR(s.points[i].x(), s.arc_length_m[i], 1e-5);
    EXPECT_NEAR(s.tangents[i].x(), 1.0, 1e-9);
  }
  EXPECT_NEAR(s.length_m, 0.305, 1e-9);
  EXPECT_NEAR(s.arc_length_m.back(), 0.305, 1e-9);
}

}  // namespace
}  // namespace twin
