// The interior grid of a closed mesh (collision/internal/interior_grid.h) against independent
// answers: analytic distances to a box's faces, exact ones to a sphere's, MeshPointDistance::inside at random
// points, and meshes that are not closed (a face missing, a hollow part with a sealed cavity),
// which must not give a valid grid.
#include "collision/internal/interior_grid.h"

#include <gtest/gtest.h>

#include <random>

#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

// Distance from p to the surface of the axis-aligned box [-h, h] (inside or out).
double boxSurfaceDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  if ((q.array() <= 0.0).all()) return -q.maxCoeff();
  return q.cwiseMax(0.0).norm();
}

TEST(InteriorGrid, BoxBoundsBracketTheDistanceAndEveryInsidePointIsInABlock) {
  const Eigen::Vector3d size(0.3, 0.12, 0.5);
  const Mesh box = makeBox(size);
  const MeshPointDistance distance(box);
  const InteriorGrid grid(box, distance);
  ASSERT_TRUE(grid.valid());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  int inside = 0, outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng) * 0.5, u(rng) * 1.5);
    const bool in = distance.inside(p);
    const double d = boxSurfaceDistance(p, 0.5 * size);
    const std::int64_t v = grid.voxelOf(p);
    outside += !in;
    if (v < 0 || grid.exterior(v)) {
      ASSERT_FALSE(in) << p.transpose();
      continue;
    }
    if (grid.interior(v)) {
      ASSERT_TRUE(in) << p.transpose();
    }
    const double upper = grid.distanceBound(v, p);
    ASSERT_GE(upper, d - 1e-12) << p.transpose();
    ASSERT_LE(upper, d + 2.0 * std::sqrt(3.0) * grid.voxel() + 1e-9) << p.transpose();
    inside += in;
    // The point's block is listed, its depth bound holds, and the block's ball holds the point.
    const std::int32_t b = grid.blockOf(v);
    bool listed = false;
    for (const InteriorGrid::Block& block : grid.blocks()) {
      if (block.id != b) continue;
      listed = true;
      ASSERT_EQ(grid.voxelInBlock(p, block), v);
      if (in) {
        ASSERT_GE(block.depth_bound, d);
      }
      ASSERT_LE((p - block.centre).norm(), block.radius + 1e-12);
      const InteriorGrid::Region& region = grid.regions()[std::size_t(block.region)];
      ASSERT_LE((p - region.centre).norm(), region.radius + 1e-12);
    }
    ASSERT_TRUE(listed) << p.transpose();
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  // Deepest bound first.
  for (std::size_t k = 1; k < grid.blocks().size(); ++k) ASSERT_GE(grid.blocks()[k - 1].depth_bound, grid.blocks()[k].depth_bound);
}

TEST(InteriorGrid, SphereBoundIsWithinTwoVoxelDiagonalsOfTheTruth) {
  const double radius = 0.2;
  const Mesh sphere = makeSphere(radius, 48, 24);
  const MeshPointDistance distance(sphere);
  const InteriorGrid grid(sphere, distance);
  ASSERT_TRUE(grid.valid());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.19, 0.19);
  double worst_gap = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (p.norm() > 0.17) continue;  // well inside the faceted sphere
    const std::int64_t v = grid.voxelOf(p);
    ASSERT_GE(v, 0);
    ASSERT_FALSE(grid.exterior(v));
    const double d = distance.closest(p).distance;
    const double upper = grid.distanceBound(v, p);
    ASSERT_GE(upper, d - 1e-12);
    worst_gap = std::max(worst_gap, upper - d);
  }
  // The bound is off by at most 2 r + 2 |p - centre| <= 2 sqrt(3) voxel.
  EXPECT_LE(worst_gap, 2.0 * std::sqrt(3.0) * grid.voxel() + 1e-9);
}

TEST(InteriorGrid, AMeshThatIsNotClosedGivesNoGrid) {
  Mesh open = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  open.triangles.pop_back();  // half of one face gone: the flood leaks in
  open.triangles.pop_back();
  EXPECT_FALSE(InteriorGrid(open, MeshPointDistance(open)).valid());
  // A hollow part (a cube with a cube-shaped cavity facing inward): the cavity is outside by the
  // winding number but sealed from the flood: not valid. The solid cube is.
  Mesh hollow = makeBox(Eigen::Vector3d(0.3, 0.3, 0.3));
  const Mesh cavity = makeBox(Eigen::Vector3d(0.1, 0.1, 0.1));
  const int base = int(hollow.vertices.size());
  for (const auto& v : cavity.vertices) hollow.vertices.push_back(v);
  for (const auto& t : cavity.triangles) hollow.triangles.emplace_back(t[0] + base, t[2] + base, t[1] + base);
  EXPECT_FALSE(InteriorGrid(hollow, MeshPointDistance(hollow)).valid());
  EXPECT_TRUE(InteriorGrid(makeBox(Eigen::Vector3d(0.3, 0.3, 0.3)), MeshPointDistance(makeBox(Eigen::Vector3d(0.3, 0.3, 0.3)))).valid());
}

}  // namespace
}  // namespace twin
