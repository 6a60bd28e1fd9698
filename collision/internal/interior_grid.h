// Which parts of a rigid object's own frame are inside its closed mesh, on a voxel grid, so that
// the scan points inside a link (a penetration) are found without asking every point near it:
// - a voxel is `surface` when its centre lies within half a voxel diagonal r of a triangle, which
//   every voxel the surface passes through does (a surface point in the closed cube is within r of
//   its centre);
// - the other voxels are `exterior` when a face-connected path of non-surface voxels joins them to
//   the grid's border (padded beyond the mesh, so outside), else `interior`: two face-adjacent
//   non-surface voxels share no surface point, so such a path never crosses the surface;
// - each voxel holds the distance from its centre to the nearest surface voxel's centre (the exact
//   Euclidean distance transform, environment_distance_field.h), so a point p in voxel v lies at
//   most edt(v) + r + |p - centre(v)| from the surface.
// A mesh that is not closed leaks the flood into its inside; such a grid is not valid (checked
// with MeshPointDistance::inside at the exterior voxels next to the surface), and the caller falls
// back to asking every candidate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "collision/mesh_point_distance.h"
#include "twin/core/mesh.h"

namespace twin {

struct InteriorGridParams {
  double min_voxel_m = 0.003;
  std::size_t max_voxels = 300'000;  // the voxel grows beyond min_voxel_m to stay below this
  int block_voxels = 4;                // voxels per block edge; regions are 4 x 4 x 4 blocks
  std::size_t leak_checks = 1024;      // exterior voxels next to the surface asked inside()
};

class InteriorGrid {
 public:
  // A cube of voxels holding some voxel that is not exterior: every point of the object's inside
  // lies in one. Centre and radius in the object's frame; regions group 4 x 4 x 4 blocks, so that
  // one look at the distance field can rule out all of them.
  struct Block {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;
    double depth_bound = 0.0;  // no point of the block lies farther than this from the surface
    std::int32_t id = 0;
    std::int32_t region = 0;  // index into regions()
    Eigen::Vector3i first_voxel = Eigen::Vector3i::Zero();  // its voxels: first_voxel + [0, block_voxels)^3
  };
  struct Region {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };

  InteriorGrid(const Mesh& mesh, const MeshPointDistance& distance, const InteriorGridParams& params = {});

  bool valid() const { return valid_; }
  double voxel() const { return voxel_; }
  const std::vector<Region>& regions() const { return regions_; }
  // The blocks, deepest depth_bound first (ties by id).
  const std::vector<Block>& blocks() const { return blocks_; }
  // The voxel holding p (object frame), -1 outside the grid (then p is outside the mesh).
  std::int64_t voxelOf(const Eigen::Vector3d& p) const;
  std::int32_t blockOf(std::int64_t voxel) const;
  // The voxel holding p when it lies in `block` and is not exterior, else -1: the test a scan point
  // found near a block passes to count there.
  std::int64_t voxelInBlock(const Eigen::Vector3d& p, const Block& block) const;
  bool exterior(std::int64_t voxel) const { return state_[std::size_t(voxel)] == kExterior; }
  bool interior(std::int64_t voxel) const { return state_[std::size_t(voxel)] == kInterior; }
  // An upper bound on the distance from p (in `voxel`) to the mesh's surface: edt + r + |p - c|.
  // It is within 2 r + 2 |p - c| of the truth (every surface point lies in a surface voxel,
  // within r of its centre, so the distance is at least edt - r - |p - c|).
  double distanceBound(std::int64_t voxel, const Eigen::Vector3d& p) const;

 private:
  enum : std::uint8_t { kExterior = 0, kSurface = 1, kInterior = 2 };
  Eigen::Vector3i coordsOf(std::int64_t voxel) const;
  Eigen::Vector3d centreOf(std::int64_t voxel) const;

  bool valid_ = false;
  double voxel_ = 0.0, inverse_voxel_ = 0.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  int block_voxels_ = 4;
  Eigen::Vector3i block_dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> state_;
  std::vector<float> edt_;  // metres
  std::vector<Region> regions_;
  std::vector<Block> blocks_;
};

// An InteriorGrid built on first use and shared by the copies of a scene (each worker of the
// clearance sampling holds one): objects that never come near the scan never pay for it.
class LazyInteriorGrid {
 public:
  // The grid, or nullptr when the mesh gives no valid one.
  const InteriorGrid* get(const Mesh& mesh, const MeshPointDistance& distance);

 private:
  std::once_flag once_;
  std::unique_ptr<InteriorGrid> grid_;
};

}  // namespace twin
