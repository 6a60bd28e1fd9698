// The whole of harness_reconstruction.h on synthetic tubes of known centerline and radius, scanned
// from one side with 2 mm range noise (tube_scan_fixture.h): centerline and radius errors against
// the truth, the interpolated marking of a gap, clamp ends, the Table 5 thresholds varied by
// +-10 % (the paper's Sec. 7.4 claim: same topology), bad input and the static fallback.
#include "reconstruction/harness_reconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reconstruction/tube_scan_fixture.h"
#include "twin/core/error.h"
#include "twin/core/mesh_topology.h"

namespace twin {
namespace {

struct Errors {
  double centre_mean = 0.0, centre_max = 0.0;  // over the radius
  double radius_mean = 0.0, radius_min = 1e9, radius_max = -1e9;  // relative
};

// Centerline points within the truth's extent (clamp extensions excluded) against the truth.
Errors measure(const HarnessReconstruction& r, const test::TubeScan& scan) {
  Errors e;
  const HarnessBranch& b = r.branches.at(0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.centerline.size(); ++i) {
    const double d = test::distanceToPolyline(b.centerline[i], scan.centerline) / scan.radius;
    e.centre_mean += d;
    e.centre_max = std::max(e.centre_max, d);
    const double rel = b.radius_m[i] / scan.radius - 1.0;
    e.radius_mean += rel;
    e.radius_min = std::min(e.radius_min, rel);
    e.radius_max = std::max(e.radius_max, rel);
    ++n;
  }
  e.centre_mean /= double(n);
  e.radius_mean /= double(n);
  std::printf("centre/r mean %.3f max %.3f  radius rel mean %+.4f min %+.4f max %+.4f  sections %zu/%zu\n",
              e.centre_mean, e.centre_max, e.radius_mean, e.radius_min, e.radius_max,
              r.diagnostics.sections_fitted, r.diagnostics.sections);
  return e;
}

const Eigen::Vector3d kScanner(0.0, -3.0, 1.3);
constexpr double kStep = 0.07 * M_PI / 180.0;  // the demo cell's step: about 3.7 mm at 3 m

void expectAccurate(const test::TubeScan& scan, const HarnessReconstruction& r) {
  ASSERT_TRUE(r.reconstructed) << r.failure;
  ASSERT_EQ(r.branches.size(), 1u);
  EXPECT_FALSE(r.branched);
  EXPECT_TRUE(analyzeTopology(r.mesh).watertight());
  const Errors e = measure(r, scan);
  // Issue 6 acceptance: centre error mean <= 0.25 r and max <= r; radius [0, +3 %] on average,
  // never below -1 %.
  EXPECT_LE(e.centre_mean, 0.25);
  EXPECT_LE(e.centre_max, 1.0);
  EXPECT_GE(e.radius_mean, 0.0);
  EXPECT_LE(e.radius_mean, 0.03);
  EXPECT_GE(e.radius_min, -0.01);
}

TEST(HarnessReconstruction, StraightTube) {
  const auto scan = test::scanTube(test::straightCenterline(1.0), 0.025, kScanner, kStep, 0.002, 1);
  const HarnessReconstruction r = reconstructHarness(scan.cloud, scan.indices, {});
  expectAccurate(scan, r);
  EXPECT_NEAR(r.length_m, 1.0, 0.05);
}

TEST(HarnessReconstruction, CircularArc) {
  const auto scan = test::scanTube(test::arcCenterline(0.4, 120.0), 0.02, kScanner, kStep, 0.002, 2);
  expectAccurate(scan, reconstructHarness(scan.cloud, scan.indices, {}));
}

TEST(HarnessReconstruction, SaggingCatenary) {
  const auto scan = test::scanTube(test::catenaryCenterline(0.6, 0.5), 0.025, kScanner, kStep, 0.002, 3);
  expectAccurate(scan, reconstructHarness(scan.cloud, scan.indices, {}));
}

TEST(HarnessReconstruction, CloudWithoutGridUsesKnnWireframe) {
  const auto scan = test::scanTube(test::straightCenterline(0.8), 0.025, kScanner, kStep, 0.002, 4, false);
  ASSERT_FALSE(scan.cloud.hasGridIndex());
  const HarnessReconstruction r = reconstructHarness(scan.cloud, scan.indices, {});
  ASSERT_TRUE(r.reconstructed) << r.failure;
  const Errors e = measure(r, scan);
  EXPECT_LE(e.centre_mean, 0.25);
  EXPECT_LE(e.centre_max, 1.0);
  EXPECT_GE(e.radius_min, -0.05);
  EXPECT_LE(e.radius_mean, 0.10);
}

TEST(HarnessReconstruction, GapIsInterpolatedAndMarked) {
  auto scan = test::scanTube(test::straightCenterline(1.0), 0.025, kScanner, kStep, 0.002, 5);
  // Remove every point with -0.06 < x < 0.03: a 9 cm occlusion (shorter than D_th, so the
  // polyline bridges it).
  std::vector<std::size_t> kept;
  for (std::size_t i : scan.indices) {
    const double x = scan.cloud.positions[i].x();
    if (x <= -0.06 || x >= 0.03) kept.push_back(i);
  }
  const HarnessReconstruction r = reconstructHarness(scan.cloud, kept, {});
  ASSERT_TRUE(r.reconstructed) << r.failure;
  const HarnessBranch& b = r.branches[0];
  std::size_t inside = 0, inside_marked = 0, outside = 0, outside_marked = 0;
  for (std::size_t i = 0; i < b.centerline.size(); ++i) {
    const double x = b.centerline[i].x();
    if (x > -0.045 && x < 0.015) {
      ++inside;
      inside_marked += b.interpolated[i] ? 1 : 0;
      // The guess across the gap stays near the truth.
      EXPECT_NEAR(b.radius_m[i], scan.radius, 0.1 * scan.radius);
      EXPECT_LT(test::distanceToPolyline(b.centerline[i], scan.centerline), scan.radius);
    } else if (std::abs(x - (-0.015)) > 0.1 && std::abs(x) < 0.4) {
      ++outside;
      outside_marked += b.interpolated[i] ? 1 : 0;
    }
  }
  EXPECT_GE(inside, 5u);
  EXPECT_EQ(inside_marked, inside);
  EXPECT_GT(outside, 20u);
  EXPECT_LE(outside_marked * 10, outside);  // at most 10 % of the well-seen sections
}

TEST(HarnessReconstruction, ClampEndsBoundTheCenterline) {
  const auto truth = test::catenaryCenterline(0.6, 0.5);
  const auto scan = test::scanTube(truth, 0.025, kScanner, kStep, 0.002, 6);
  // Clamps hold the harness 3 cm beyond the scanned ends (the clamp hides that part).
  HarnessEnd a, b;
  a.point = truth.front() + 0.03 * (truth.front() - truth[1]).normalized();
  b.point = truth.back() + 0.03 * (truth.back() - truth[truth.size() - 2]).normalized();
  a.direction = (truth[1] - truth.front()).normalized();
  b.direction = (truth[truth.size() - 2] - truth.back()).normalized();
  // Given in the order b, a: the centerline must run from b to a.
  const HarnessReconstruction r = reconstructHarness(scan.cloud, scan.indices, {b, a});
  ASSERT_TRUE(r.reconstructed) << r.failure;
  const HarnessBranch& br = r.branches[0];
  EXPECT_LT((br.centerline.front() - b.point).norm(), 1e-9);
  EXPECT_LT((br.centerline.back() - a.point).norm(), 1e-9);
  ASSERT_EQ(r.ends.size(), 2u);
  for (std::size_t i = 1; i < br.arc_length_m.size(); ++i) {
    EXPECT_GT(br.arc_length_m[i], br.arc_length_m[i - 1]);
  }
  EXPECT_NEAR(r.length_m, br.arc_length_m.back(), 1e-12);
}

TEST(HarnessReconstruction, Table5ThresholdsVariedTenPercentKeepTopology) {
  const auto scan = test::scanTube(test::catenaryCenterline(0.6, 0.5), 0.025, kScanner, kStep, 0.002, 7);
  const HarnessReconstruction base = reconstructHarness(scan.cloud, scan.indices, {});
  ASSERT_TRUE(base.reconstructed);
  for (int k = 0; k < 16; ++k) {
    HarnessReconstructionParams p;
    const double f[2] = {0.9, 1.1};
    p.obb_min_points = int(std::lround(p.obb_min_points * f[k & 1]));
    p.obb_max_length_m *= f[(k >> 1) & 1];
    p.growth_distance_m *= f[(k >> 2) & 1];
    p.growth_angle_deg *= f[(k >> 3) & 1];
    const HarnessReconstruction r = reconstructHarness(scan.cloud, scan.indices, {}, p);
    ASSERT_TRUE(r.reconstructed) << k << ": " << r.failure;
    EXPECT_EQ(r.branches.size(), 1u);
    EXPECT_FALSE(r.branched);
    // The same two ends (either order) within a radius, and the same length within 3 %.
    ASSERT_EQ(r.ends.size(), 2u);
    const double same = (r.ends[0] - base.ends[0]).norm() + (r.ends[1] - base.ends[1]).norm();
    const double swapped = (r.ends[0] - base.ends[1]).norm() + (r.ends[1] - base.ends[0]).norm();
    EXPECT_LT(std::min(same, swapped), 2.0 * scan.radius) << k;
    EXPECT_NEAR(r.length_m, base.length_m, 0.03 * base.length_m) << k;
  }
}

TEST(HarnessReconstruction, DeterministicForASeed) {
  const auto scan = test::scanTube(test::arcCenterline(0.4, 90.0), 0.02, kScanner, kStep, 0.002, 8);
  const HarnessReconstruction a = reconstructHarness(scan.cloud, scan.indices, {});
  const HarnessReconstruction b = reconstructHarness(scan.cloud, scan.indices, {});
  ASSERT_TRUE(a.reconstructed);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) EXPECT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
}

TEST(HarnessReconstruction, TooFewPointsIsReportedNotThrown) {
  const auto scan = test::scanTube(test::straightCenterline(1.0), 0.025, kScanner, kStep, 0.002, 9);
  const std::vector<std::size_t> few(scan.indices.begin(), scan.indices.begin() + 20);
  const HarnessReconstruction r = reconstructHarness(scan.cloud, few, {});
  EXPECT_FALSE(r.reconstructed);
  EXPECT_NE(r.failure.find("too few points"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.mesh.empty());
}

TEST(HarnessReconstruction, BadIndexThrowsInternalError) {
  const auto scan = test::scanTube(test::straightCenterline(0.3), 0.025, kScanner, kStep, 0.002, 10);
  std::vector<std::size_t> bad = scan.indices;
  bad.push_back(scan.cloud.size());
  EXPECT_THROW(reconstructHarness(scan.cloud, bad, {}), InternalError);
  HarnessReconstructionParams p;
  p.section_step_m = std::nan("");
  EXPECT_THROW(reconstructHarness(scan.cloud, scan.indices, {}, p), InternalError);
}

TEST(HarnessReconstruction, StaticPieceAlongItsLink) {
  const auto scan = test::scanTube(test::straightCenterline(0.6), 0.025, kScanner, kStep, 0.002, 11);
  const HarnessReconstruction r = reconstructStaticHarness(scan.cloud, scan.indices);
  ASSERT_TRUE(r.reconstructed) << r.failure;
  EXPECT_EQ(r.branches.size(), 1u);
  EXPECT_TRUE(analyzeTopology(r.mesh).watertight());
}

TEST(HarnessReconstruction, StaticBlobFallsBackToConvexHull) {
  // 60 points on a 2 cm sphere: one OBB leaf, no polyline of two centres.
  PointCloud cloud;
  std::vector<std::size_t> idx;
  for (int i = 0; i < 60; ++i) {
    const double z = -1.0 + 2.0 * (i + 0.5) / 60.0, phi = i * 2.399963;
    const double s = std::sqrt(1.0 - z * z);
    cloud.positions.emplace_back(float(0.02 * s * std::cos(phi)), float(0.02 * s * std::sin(phi)), float(0.02 * z));
    idx.push_back(std::size_t(i));
  }
  const HarnessReconstruction r = reconstructStaticHarness(cloud, idx);
  ASSERT_TRUE(r.reconstructed);
  EXPECT_NE(r.failure.find("convex hull"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.branches.empty());
  EXPECT_TRUE(analyzeTopology(r.mesh).watertight());
  // Every point inside or on the hull: the hull's volume is close to the sphere's (an inscribed
  // polyhedron of 60 vertices holds about 90 % of it).
  const double sphere = 4.0 / 3.0 * M_PI * std::pow(0.02, 3);
  EXPECT_GT(r.mesh.signedVolume(), 0.8 * sphere);
  EXPECT_LT(r.mesh.signedVolume(), sphere);
}

}  // namespace
}  // namespace twin
