// How deep the scan reaches into a rigid object (collision_scene.h): of the scan points inside its
// closed mesh, the one farthest from the surface, exactly (ties to the lower point index). Every
// inside point lies in a block of the object's InteriorGrid (internal/interior_grid.h), within the
// block's depth bound of the surface, and the grid bounds each point's distance to the surface
// from above. Blocks go deepest bound first, until the bound falls below the deepest point
// found. A block is searched only where the distance field leaves a scan point within its radius
// (its region's first); a point found counts in the block that holds it (each point once) and
// outside the exterior voxels, and is measured when its upper bound reaches the deepest so far:
// first only whether the surface lies nearer than that (MeshPointDistance::closest within that
// reach, a few boxes), then exactly, then inside() unless its voxel is interior. So no point
// deeper than the answer is left unmeasured.
#include <algorithm>
#include <cmath>

#include "collision/internal/collision_scene_impl.h"
#include "twin/core/closest_point.h"

namespace twin {

bool CollisionScene::Impl::deepestPointInside(int object, const InteriorGrid& grid, PairClearance& out) const {
  const RigidGeometry& g = geometry[std::size_t(object)];
  const EnvironmentDistanceField& field = *env;
  const Eigen::Isometry3d& T = T_world[std::size_t(object)];
  const Eigen::Isometry3d T_inv = T.inverse();
  const double err = field.maxError();
  // Per region: 0 not looked at, 1 near the scan, 2 clear of it.
  std::vector<std::uint8_t> region_state(grid.regions().size(), 0);
  std::vector<std::uint32_t> hits;
  bool found = false;
  double deepest = 0.0;
  std::uint32_t deepest_index = 0;
  Eigen::Vector3d on_mesh = Eigen::Vector3d::Zero();
  // The triangle that last showed a point to be shallower than the deepest: neighbouring points
  // mostly have it within reach too, for the cost of one triangle.
  int near_triangle = -1;
  auto within = [&](const Eigen::Vector3d& p, int t, double reach) {
    const Eigen::Vector3i& f = g.mesh.triangles[std::size_t(t)];
    const auto& v = g.mesh.vertices;
    return (closestPointOnTriangle(p, v[std::size_t(f[0])], v[std::size_t(f[1])], v[std::size_t(f[2])]) - p).norm() < reach;
  };
  for (const InteriorGrid::Block& block : grid.blocks()) {
    if (found && block.depth_bound < deepest) break;
    std::uint8_t& near = region_state[std::size_t(block.region)];
    if (near == 0) {
      const InteriorGrid::Region& region = grid.regions()[std::size_t(block.region)];
      near = field.approximate(T * region.centre) - err > region.radius ? 2 : 1;
    }
    if (near == 2) continue;
    const Eigen::Vector3d centre = T * block.centre;
    if (field.approximate(centre) - err > block.radius) continue;
    hits.clear();
    field.pointsWithin(centre, block.radius, hits);
    for (const std::uint32_t h : hits) {
      const Eigen::Vector3d local = T_inv * field.points()[h].cast<double>();
      const std::int64_t v = grid.voxelInBlock(local, block);
      if (v < 0) continue;
      const double upper = grid.distanceBound(v, local);
      if (found && upper < deepest) continue;
      // Shallower than the deepest so far: a triangle lies nearer than that.
      if (found && near_triangle >= 0 && within(local, near_triangle, deepest)) continue;
      if (found) {
        const MeshPointHit nearer = g.points.closest(local, deepest);
        if (nearer.triangle >= 0 && nearer.distance < deepest) {
          near_triangle = nearer.triangle;
          continue;
        }
      }
      // The surface is within the upper bound: the search skips every box farther than that.
      MeshPointHit hit = g.points.closest(local, upper + 1e-6);
      if (hit.triangle < 0) hit = g.points.closest(local);
      if (hit.triangle < 0 || !(hit.distance > 0.0)) continue;
      if (found && (hit.distance < deepest || (hit.distance == deepest && h > deepest_index))) continue;
      if (!grid.interior(v) && !g.points.inside(local)) continue;
      found = true;
      deepest = hit.distance;
      deepest_index = h;
      on_mesh = hit.point;
    }
  }
  if (!found) return false;
  out = PairClearance{};
  out.clearance = -deepest;
  out.witness_a = T * on_mesh;
  out.witness_b = field.points()[deepest_index].cast<double>();
  out.lower_bound = out.clearance;
  out.exact = true;
  return true;
}

}  // namespace twin
