// The scanned environment (points segmentation labelled environment, often millions) as a few
// hundred static boxes for the rope simulation. Bullet's soft contact sees convex shapes only
// (LIBRARY_NOTES, "Bullet soft-body ropes"), and a box per point would drown the broadphase, so
// the points are binned into a voxel grid (voxels with fewer than min_points are scan noise and
// dropped), and the occupied voxels are merged greedily into axis-aligned boxes: runs along x,
// then equal runs of consecutive y rows, then equal rectangles of consecutive z layers. The
// union of the boxes is exactly the union of the occupied voxels (no volume added or lost).
// Only points inside one of the given regions count: the ropes can reach at most half their
// length (plus radius) from a clamp, so the caller passes the boxes the clamps sweep, grown by that.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::sim {

struct EnvironmentBoxesParams {
  double voxel_m = 0.04;    // edge of the voxels (and the resolution of the boxes)
  int min_points = 3;       // points a voxel needs to count as occupied
  std::size_t max_boxes = 20000;  // more: InputError (raise voxel_m or shrink the regions)
};

struct EnvironmentBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // edge lengths, m (axis-aligned)
};

struct EnvironmentBoxesResult {
  std::vector<EnvironmentBox> boxes;  // sorted (z, y, x of the lower corner): deterministic
  std::size_t points_used = 0;        // inside a region
  std::size_t voxels = 0;             // occupied
  std::size_t noise_voxels = 0;       // with fewer than min_points
};

// Empty `regions` = everything. Throws InputError for voxel_m <= 0, min_points < 1, or too many
// boxes; non-finite points are skipped.
EnvironmentBoxesResult environmentBoxes(const std::vector<Eigen::Vector3f>& points,
                                        const std::vector<Eigen::AlignedBox3d>& regions,
                                        const EnvironmentBoxesParams& params = {});

// The closed box mesh of one box in the world frame (for RopeWorld::addCollider as a convex piece).
Mesh environmentBoxMesh(const EnvironmentBox& box);

}  // namespace twin::sim
