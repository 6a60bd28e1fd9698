// Surface samples against brute force: every point of the surface (random barycentric points,
// sliver and obtuse triangles included) is within the reported gap of a sample, and a sliver costs
// samples in proportion to its length, not to its length squared.
#include "collision/internal/surface_samples.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

double nearestSample(const SurfaceSamples& s, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const auto& x : s.points) best = std::min(best, (x - p).norm());
  return best;
}

// Uniform random points on every triangle, each checked against every sample (brute force).
void expectCovered(const Mesh& mesh, const SurfaceSamples& s, int per_triangle, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[std::size_t(t[0])], b = mesh.vertices[std::size_t(t[1])],
                          c = mesh.vertices[std::size_t(t[2])];
    for (int k = 0; k < per_triangle; ++k) {
      double r1 = u(rng), r2 = u(rng);
      if (r1 + r2 > 1.0) r1 = 1.0 - r1, r2 = 1.0 - r2;
      const Eigen::Vector3d p = a + r1 * (b - a) + r2 * (c - a);
      ASSERT_LE(nearestSample(s, p), s.gap + 1e-12) << "point " << p.transpose();
    }
  }
}

TEST(SurfaceSamples, EveryPointOfRandomTrianglesIsWithinTheGap) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 0.05);
  Mesh mesh;
  for (int k = 0; k < 60; ++k) {
    const auto base = int(mesh.vertices.size());
    const Eigen::Vector3d a(n(rng), n(rng), n(rng));
    // Every third triangle a sliver: two corners far apart, the third close to their segment.
    const Eigen::Vector3d b = a + Eigen::Vector3d(n(rng), n(rng), n(rng)) * (k % 3 == 0 ? 4.0 : 1.0);
    const Eigen::Vector3d c = k % 3 == 0 ? Eigen::Vector3d(a + 0.3 * (b - a) + Eigen::Vector3d::Constant(1e-3))
                                         : Eigen::Vector3d(a + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
    mesh.triangles.emplace_back(base, base + 1, base + 2);
  }
  for (double spacing : {0.015, 0.04}) {
    const SurfaceSamples s = surfaceSamples(mesh, spacing);
    EXPECT_GT(s.gap, 0.0);
    EXPECT_LE(s.gap, spacing / std::sqrt(3.0) + 1e-15);
    expectCovered(mesh, s, 200, rng);
  }
}

TEST(SurfaceSamples, ASliverGetsSamplesAlongItsLengthOnly) {
  Mesh sliver;
  sliver.vertices = {{0, 0, 0}, {1.0, 0, 0}, {0.5, 0.001, 0}};
  sliver.triangles = {{0, 1, 2}};
  const SurfaceSamples s = surfaceSamples(sliver, 0.015);
  // A sample covers at most 2 gap of the long edge, so at least 1 m / (2 gap) are needed; a
  // barycentric grid of 67 steps would hold 2346.
  const double needed = 1.0 / (2.0 * s.gap);
  EXPECT_GE(double(s.points.size()), needed);
  EXPECT_LT(double(s.points.size()), 1.2 * needed + 3.0);
  std::mt19937 rng(3);
  expectCovered(sliver, s, 2000, rng);
}

TEST(SurfaceSamples, ACylinderMeshIsCoveredWithoutDuplicates) {
  const Mesh cyl = makeCylinder(0.08, 0.6, 32);
  const SurfaceSamples s = surfaceSamples(cyl, 0.015);
  for (std::size_t i = 1; i < s.points.size(); ++i) EXPECT_NE(s.points[i - 1], s.points[i]);
  // Side area 0.30 m^2 and caps 0.04 m^2 at a spacing of 15 mm: of the order of area / spacing^2.
  EXPECT_LT(s.points.size(), std::size_t(4.0 * cyl.area() / (0.015 * 0.015)));
  std::mt19937 rng(5);
  expectCovered(cyl, s, 40, rng);
}

TEST(SurfaceSamples, SpacingMustBePositive) {
  const Mesh box = makeBox({0.1, 0.1, 0.1});
  EXPECT_THROW(surfaceSamples(box, 0.0), std::invalid_argument);
  EXPECT_THROW(surfaceSamples(box, -1.0), std::invalid_argument);
  EXPECT_THROW(surfaceSamples(box, std::nan("")), std::invalid_argument);
}

// Against brute force: the clusters partition the samples (same points, contiguous ranges in
// order), each holds exactly the samples of one grid cell, and every sample lies within its
// cluster's radius of the centre.
TEST(SampleClusters, PartitionTheSamplesByGridCellWithinTheirRadius) {
  const Mesh cyl = makeCylinder(0.08, 0.6, 32);
  const std::vector<Eigen::Vector3d> original = surfaceSamples(cyl, 0.015).points;
  std::vector<Eigen::Vector3d> points = original;
  const double cell = 0.05;
  const std::vector<SampleCluster> clusters = clusterSamples(points, cell);
  ASSERT_EQ(points.size(), original.size());
  std::vector<Eigen::Vector3d> a = points, b = original;
  auto lex = [](const Eigen::Vector3d& l, const Eigen::Vector3d& r) {
    return std::lexicographical_compare(l.data(), l.data() + 3, r.data(), r.data() + 3);
  };
  std::sort(a.begin(), a.end(), lex);
  std::sort(b.begin(), b.end(), lex);
  EXPECT_EQ(a, b);
  Eigen::Vector3d lo = original.front();
  for (const auto& p : original) lo = lo.cwiseMin(p);
  auto cellOf = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d u = (p - lo) / cell;
    return std::array<long, 3>{long(std::floor(u.x())), long(std::floor(u.y())), long(std::floor(u.z()))};
  };
  ASSERT_FALSE(clusters.empty());
  EXPECT_EQ(clusters.front().begin, 0u);
  EXPECT_EQ(clusters.back().end, points.size());
  std::set<std::array<long, 3>> seen;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    const SampleCluster& c = clusters[k];
    ASSERT_LT(c.begin, c.end);
    if (k > 0) EXPECT_EQ(c.begin, clusters[k - 1].end);
    const auto key = cellOf(points[c.begin]);
    EXPECT_TRUE(seen.insert(key).second) << "cell split over two clusters";
    double farthest = 0.0;
    for (std::uint32_t i = c.begin; i < c.end; ++i) {
      EXPECT_EQ(cellOf(points[i]), key);
      farthest = std::max(farthest, (points[i] - c.centre).norm());
    }
    EXPECT_NEAR(c.radius, farthest, 1e-12);
    EXPECT_LE(c.radius, 0.5 * std::sqrt(3.0) * cell + 1e-12);  // half the cell's diagonal
  }
  EXPECT_GT(clusters.size(), 10u);
  EXPECT_THROW(clusterSamples(points, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace twin
