// The branched pipeline (branched_harness.h) on synthetic branched tubes scanned from one side with
// 2 mm range noise (branched_tube_fixture.h): Y and T shapes, 2 to 5 ends, branches at any angle
// to the trunk (also along the PCA planes). Oracles: the truth shape's ends and junctions (exact
// counts, positions within a radius), per-branch centerline distance to the truth segments and
// radius error, the merged mesh closed (edge topology) and free of self-intersection (CGAL PMP).
#include "reconstruction/branched_harness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reconstruction/branched_tube_fixture.h"
#include "reconstruction/internal/mesh_union.h"
#include "twin/core/error.h"
#include "twin/core/mesh_topology.h"

namespace twin {
namespace {

const Eigen::Vector3d kScanner(0.05, -1.4, 2.3);  // above and in front: the top and front of the tubes
constexpr double kStep = 0.1 * M_PI / 180.0;      // about 3 mm at 1.7 m

struct Outcome {
  HarnessReconstruction r;
  BranchedHarnessDiagnostics d;
};

Outcome run(const test::BranchedScan& scan, const std::vector<HarnessEnd>& ends = {},
            const BranchedParams& bp = {}) {
  Outcome o;
  o.r = reconstructBranchedHarness(scan.cloud, scan.indices, ends, HarnessReconstructionParams{}, bp, &o.d);
  std::printf("points %zu nodes %zu edges %zu boxes %zu endpoint boxes %zu spurs %zu bridges %zu  ends %zu "
              "junctions %zu branches %zu  sections %zu/%zu  union failed %zu closed %d\n",
              o.d.points, o.d.reeb_nodes, o.d.reeb_edges, o.d.boxes, o.d.endpoint_boxes, o.d.pruned_spurs,
              o.d.bridges, o.r.ends.size(), o.r.junctions.size(), o.r.branches.size(), o.d.sections_fitted,
              o.d.sections, o.d.failed_unions, int(o.d.mesh_closed));
  return o;
}

// Every truth end and junction matched within the radius; every centerline sample near the truth;
// radii near the truth's where sections were fitted.
// worst_radii: the largest centerline error allowed, in radii (1 r; more only where stated).
void expectShape(const Outcome& o, const test::BranchedShape& shape, bool check_mesh = true,
                 double worst_radii = 1.0) {
  const HarnessReconstruction& r = o.r;
  ASSERT_TRUE(r.reconstructed) << r.failure;
  EXPECT_TRUE(r.branched);
  ASSERT_EQ(r.ends.size(), shape.ends.size());
  ASSERT_EQ(r.junctions.size(), shape.junctions.size());
  const double radius = shape.branches.front().radius;
  const double end_err = test::matchPoints(shape.ends, r.ends);
  const double junction_err = shape.junctions.empty() ? 0.0 : test::matchPoints(shape.junctions, r.junctions);
  EXPECT_LT(end_err, radius);
  EXPECT_LT(junction_err, radius);
  EXPECT_EQ(r.branches.size(), shape.ends.size() + shape.junctions.size() - 1);  // a tree
  double mean = 0.0, worst = 0.0, rel_sum = 0.0, rel_worst = 0.0;
  std::size_t n = 0, m = 0;
  for (const HarnessBranch& b : r.branches) {
    for (std::size_t i = 0; i < b.centerline.size(); ++i) {
      std::size_t which = 0;
      const double d = test::distanceToShape(b.centerline[i], shape, &which);
      mean += d, worst = std::max(worst, d), ++n;
      if (b.interpolated[i]) continue;
      const double rel = b.radius_m[i] / shape.branches[which].radius - 1.0;
      rel_sum += rel, rel_worst = std::max(rel_worst, std::abs(rel)), ++m;
    }
  }
  mean /= double(std::max<std::size_t>(1, n));
  std::printf("end err %.4f junction err %.4f  centerline mean %.4f max %.4f  radius rel mean %+.3f worst %.3f (%zu)\n",
              end_err, junction_err, mean, worst, m ? rel_sum / double(m) : 0.0, rel_worst, m);
  EXPECT_LT(mean, 0.25 * radius);
  EXPECT_LT(worst, worst_radii * radius);
  ASSERT_GT(m, 0u);
  EXPECT_LT(std::abs(rel_sum / double(m)), 0.10);
  if (!check_mesh) return;
  EXPECT_TRUE(analyzeTopology(r.mesh).watertight());
  EXPECT_EQ(o.d.failed_unions, 0u);
  EXPECT_FALSE(internal::meshSelfIntersects(r.mesh));
  EXPECT_GT(r.mesh.signedVolume(), 0.0);
}

TEST(BranchedHarness, YShapeThreeEnds) {
  const auto shape = test::yShape(70.0);
  const auto scan = test::scanBranched(shape, kScanner, kStep, 0.002, 11);
  const Outcome o = run(scan);
  expectShape(o, shape);
}

TEST(BranchedHarness, TShapeBranchParallelToPcaPlanes) {
  // The side branch runs along y, perpendicular to the trunk: inside the paper's PCA planes.
  const auto shape = test::trunkWithBranches(0.45, {0.0}, {90.0}, {0.3});
  const auto scan = test::scanBranched(shape, kScanner, kStep, 0.002, 12);
  const Outcome o = run(scan);
  expectShape(o, shape);
}

TEST(BranchedHarness, SideBranchAtAnyAngleToTheTrunk) {
  // From a shallow 30 degree crotch to 150 degrees (pointing back), and out of the plane. In a
  // 30 degree crotch the two surfaces stay within a section's reach for about 3 r / sin 30 = 6 r
  // from the junction: the centerline bridges that stretch straight, and its worst error there is
  // allowed 1.5 r (ends, junctions and the mean keep their bounds).
  std::uint64_t seed = 30;
  for (double angle : {30.0, 60.0, 90.0, 135.0, 150.0, -60.0, -120.0}) {
    SCOPED_TRACE(angle);
    const auto shape = test::trunkWithBranches(0.45, {0.0}, {angle}, {0.3});
    const auto scan = test::scanBranched(shape, kScanner, kStep, 0.002, ++seed);
    const bool shallow = std::abs(angle) < 45.0 || std::abs(angle) > 135.0;
    expectShape(run(scan), shape, false, shallow ? 1.5 : 1.0);
  }
  test::BranchedShape up = test::trunkWithBranches(0.45, {0.05}, {0.0}, {0.3});
  up.branches.back().to = test::inPlane(0.05, 0.0) + 0.3 * Eigen::Vector3d(0.0, -0.5, 0.866);  // rising
  up.ends.back() = up.branches.back().to;
  const auto scan = test::scanBranched(up, kScanner, kStep, 0.002, 40);
  expectShape(run(scan), up);
}

TEST(BranchedHarness, FourEndsAtSteepAndShallowAngles) {
  const auto shape = test::trunkWithBranches(0.5, {-0.15, 0.2}, {120.0, -45.0}, {0.3, 0.3});
  const auto scan = test::scanBranched(shape, kScanner, kStep, 0.002, 13);
  const Outcome o = run(scan);
  expectShape(o, shape);
}

TEST(BranchedHarness, FiveEndsThreeJunctions) {
  const auto shape = test::trunkWithBranches(0.55, {-0.3, 0.0, 0.3}, {100.0, -70.0, 60.0}, {0.25, 0.25, 0.25});
  const auto scan = test::scanBranched(shape, kScanner, kStep, 0.002, 14);
  const Outcome o = run(scan);
  expectShape(o, shape);
}

TEST(BranchedHarness, ClampsTakeOverTheirEnds) {
  const auto shape = test::yShape(60.0);
  const auto scan = test::scanBranched(shape, kScanner, kStep, 0.002, 15);
  std::vector<HarnessEnd> clamps;
  for (const auto& e : shape.ends) clamps.push_back({e, Eigen::Vector3d::Zero(), "c"});
  const Outcome o = run(scan, clamps);
  expectShape(o, shape);
  for (const auto& e : shape.ends) {
    double best = 1e9;
    for (const auto& f : o.r.ends) best = std::min(best, (e - f).norm());
    EXPECT_LT(best, 1e-9);  // exactly the clamp's bore centre
  }
}

TEST(BranchedHarness, LooksBranchedDecidesByTheGraph) {
  const auto y = test::scanBranched(test::yShape(80.0), kScanner, kStep, 0.002, 16);
  std::size_t count = 0;
  EXPECT_TRUE(looksBranched(y.cloud, y.indices, {}, {}, &count));
  EXPECT_EQ(count, 3u);
  test::BranchedShape straight;
  straight.branches.push_back({test::inPlane(-0.4, 0.0), test::inPlane(0.4, 0.05), 0.02});
  const auto s = test::scanBranched(straight, kScanner, kStep, 0.002, 17);
  EXPECT_FALSE(looksBranched(s.cloud, s.indices, {}, {}, &count));
  EXPECT_EQ(count, 2u);
}

TEST(BranchedHarness, IndexOutOfRangeThrows) {
  const auto scan = test::scanBranched(test::yShape(60.0), kScanner, kStep, 0.002, 18);
  std::vector<std::size_t> bad = scan.indices;
  bad.push_back(scan.cloud.size());
  EXPECT_THROW(reconstructBranchedHarness(scan.cloud, bad, {}, {}), InternalError);
}

TEST(BranchedHarness, TooFewPointsIsNotReconstructed) {
  const auto scan = test::scanBranched(test::yShape(60.0), kScanner, kStep, 0.002, 19);
  const std::vector<std::size_t> few(scan.indices.begin(), scan.indices.begin() + 10);
  const HarnessReconstruction r = reconstructBranchedHarness(scan.cloud, few, {}, {});
  EXPECT_FALSE(r.reconstructed);
  EXPECT_FALSE(r.failure.empty());
}

}  // namespace
}  // namespace twin
