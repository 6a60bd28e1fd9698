// What the ICP variants of the before/after cable method share: the coarse-to-fine schedule
// (Park, Zhou, Koltun 2017 Sec. 4; LIBRARY_NOTES: voxels 4, 2, 1 cm with 50, 30, 14 iterations,
// scaled to the sensor) and the result with its residuals per scale.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace twin {

struct RegistrationScale {
  double voxel_m = 0.01;
  double max_correspondence_m = 0.01;  // Open3D's tutorial uses the voxel size
  int max_iterations = 30;
};

// The tutorial's schedule (4, 2, 1 cm; 50, 30, 14 iterations) times `factor` in length.
std::vector<RegistrationScale> coarseToFineSchedule(double factor = 1.0);

struct RegistrationConvergence {
  // Stop a scale when fitness and inlier RMSE change by less than these (relative), as Open3D's
  // ICPConvergenceCriteria.
  double relative_fitness = 1e-6;
  double relative_rmse = 1e-6;
  // ... or when an update moves no source point by more than this share of the voxel size (the
  // pairings of two noisy samplings keep changing, so the figures above may never settle).
  double min_motion_voxels = 0.002;
  // Trust region: an update that would move a source point by more than this share of the voxel
  // size is shortened to it. The colour term's linear model holds only within about a voxel of a
  // texture edge; longer Gauss-Newton steps jump across edges and oscillate.
  double max_motion_voxels = 0.5;
};

struct RegistrationScaleReport {
  double voxel_m = 0.0;
  double max_correspondence_m = 0.0;
  std::size_t source_points = 0;
  std::size_t target_points = 0;
  int iterations = 0;
  bool converged = false;     // by the criteria, before max_iterations
  double fitness = 0.0;       // share of source points with a correspondence
  double inlier_rmse_m = 0.0; // point-to-plane residual over the correspondences
  double color_rmse = 0.0;    // colored ICP only: intensity residual (0..1)
};

struct RegistrationResult {
  // Maps source coordinates into the target frame (after -> before in the cable method).
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  std::vector<RegistrationScaleReport> scales;
  int iterations = 0;  // over all scales
  double seconds = 0.0;
};

}  // namespace twin
