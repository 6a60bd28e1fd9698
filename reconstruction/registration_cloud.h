// A cloud prepared for one scale of ICP: voxel centroids with their mean colour as an intensity,
// and (for a target) surface normals from the neighbours within a radius (principal component
// analysis) and the tangent-plane intensity gradients of colored ICP (Park, Zhou, Koltun 2017,
// eq. 10). Colored ICP needs the intensity (R+G+B)/3 in [0, 1] with coordinates in metres, or its
// lambda of 0.968 weighs the two terms differently from the paper (LIBRARY_NOTES).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin {

struct RegistrationCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> intensity;  // (R+G+B)/3/255; 0 for clouds without colour
  // With normals (the target of ICP); empty otherwise:
  std::vector<Eigen::Vector3d> normals;  // unit; +z half-space (the sign plays no part in ICP)
  // Surface variation lambda_0 / (lambda_0 + lambda_1 + lambda_2) of the neighbourhood's
  // covariance (Pauly et al. 2002): about 0 on a plane, up to 1/3 at corners.
  std::vector<double> surface_variation;
  // Distance from the point to the centroid of its neighbourhood over the neighbourhood radius:
  // about 0 inside a surface, about 0.4 at the edge of what the scan saw.
  std::vector<double> edge_offset;
  // With gradients: d_p, the intensity's gradient in the tangent plane, least squares over the
  // neighbours projected onto the plane with the constraint d_p . n_p = 0 (Park et al. eq. 10),
  // and the range of intensities among the neighbours.
  std::vector<Eigen::Vector3d> gradient;
  std::vector<double> intensity_low, intensity_high;
};

struct RegistrationCloudParams {
  double voxel_m = 0.01;             // <= 0: every point kept
  double normal_radius_m = 0.02;     // the tutorial's 2 voxels
  std::size_t normal_neighbours = 30;
  bool normals = true;    // ICP needs them on the target only
  bool gradients = false; // colored ICP's target (needs normals)
};

// Voxel centroids in a deterministic order (by voxel index). With normals, points whose
// neighbourhood is too small or degenerate for a plane (fewer than 3 neighbours) are dropped.
RegistrationCloud prepareRegistrationCloud(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<Rgb8>& colors, const RegistrationCloudParams& params);

}  // namespace twin
