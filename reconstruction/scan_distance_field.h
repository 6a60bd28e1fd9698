// A voxel grid holding, at every voxel centre, the Euclidean distance to the nearest occupied voxel
// (a voxel containing a scan point), truncated. The coarse stage of the articulated fit scores
// thousands of candidate link poses per joint; a trilinear lookup here costs a few nanoseconds
// where a k-d tree query costs a microsecond.
//
// Exact Euclidean distance transform by separable 1-D lower envelopes of parabolas
// (Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", 2012, Algorithm 1),
// one pass per axis over squared distances.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace twin {

struct DistanceFieldParams {
  double voxel_m = 0.02;
  double truncation_m = 0.10;  // distances beyond this (and outside the grid) read as this
  // When the box would need more voxels, the voxel grows until it fits (memory: 4 bytes each).
  std::size_t max_voxels = 40'000'000;
};

class ScanDistanceField {
 public:
  // Points outside `box` are ignored. Throws InternalError on an empty or non-finite box or
  // non-positive parameters.
  ScanDistanceField(const std::vector<Eigen::Vector3f>& points, const Eigen::AlignedBox3d& box,
                    const DistanceFieldParams& params = {});

  // Trilinear interpolation of the distance at the voxel centres; truncation outside the grid.
  double distance(const Eigen::Vector3d& p) const;

  double voxel() const { return voxel_; }
  double truncation() const { return truncation_; }
  Eigen::Vector3i dims() const { return dims_; }

 private:
  double at(int x, int y, int z) const;
  Eigen::Vector3d origin_;  // centre of voxel (0, 0, 0)
  double voxel_ = 0.0;
  double truncation_ = 0.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<float> distance_;  // x fastest
};

}  // namespace twin
