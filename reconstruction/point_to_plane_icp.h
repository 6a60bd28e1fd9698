// Plain point-to-plane ICP (Chen and Medioni 1992), coarse to fine: the geometric half of colored
// ICP alone, beside it for comparison. On a flat board it fixes the height and tilt but slides
// freely in the plane: nothing in the geometry says where along the board the scans belong.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "reconstruction/registration_result.h"
#include "twin/core/point_cloud.h"

namespace twin {

struct PointToPlaneIcpParams {
  std::vector<RegistrationScale> scales = coarseToFineSchedule();
  RegistrationConvergence convergence;
  std::size_t normal_neighbours = 30;  // normals from at most this many within 2 voxels
};

// Aligns `source` onto `target` (positions only) starting from `initial` (T_target_source).
// Throws std::invalid_argument for an empty schedule or a scale with a non-positive size.
RegistrationResult pointToPlaneIcp(const PointCloud& source, const PointCloud& target,
                                   const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(),
                                   const PointToPlaneIcpParams& params = {});

}  // namespace twin
