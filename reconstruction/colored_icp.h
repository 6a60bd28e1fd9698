// Colored point cloud registration (Park, Zhou, Koltun, "Colored Point Cloud Registration
// Revisited", ICCV 2017), the registration step of cable-description-before-after Sec. 4: the
// objective
//   E(T) = (1 - lambda) E_C(T) + lambda E_G(T),   lambda = 0.968,
// where E_G is point-to-plane ICP and E_C compares each source point's intensity with the
// target's intensity continued along the tangent plane of its corresponding point:
//   C_p(u) = C(p) + d_p . (u - p),  d_p the intensity gradient in the tangent plane of p,
// fitted by least squares over the neighbours of p projected onto that plane, with the
// constraint d_p . n_p = 0 (Park et al. eq. 9-10). Coarse to fine over voxel sizes. Where the
// geometry is flat, the colour term is what holds the scans in place.
//
// Beyond the paper, for before/after pairs and sharp printed textures (internal/icp_iterations.h):
// Tukey weights on the geometric residual (the after scan holds new objects), a trust region of
// half a voxel per step (the linear colour model holds only that far across a texture edge), and
// the colour term only where its model holds - a planar neighbourhood inside what the target saw,
// a source colour the target shows there.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "reconstruction/registration_result.h"
#include "twin/core/point_cloud.h"

namespace twin {

struct ColoredIcpParams {
  double lambda_geometric = 0.968;  // Park et al.: weight of the point-to-plane term
  std::vector<RegistrationScale> scales = coarseToFineSchedule();
  RegistrationConvergence convergence;
  std::size_t neighbours = 30;  // for normals and colour gradients, within 2 voxels
  // A source point whose intensity lies farther than this outside the range of intensities around
  // its corresponding target point is not on the same surface (in a before/after pair: something
  // new, a cable): it is left out of both terms.
  double color_gate = 0.05;
  // A pairing whose source point lies farther than this (in voxels) from its target point along
  // the tangent plane reaches past the edge of what the target saw: the linear colour model is
  // extrapolated there and pulls the scans apart.
  double max_tangent_offset_voxels = 1.0;
  // The colour model lives on the tangent plane: where the target is not locally planar (edges
  // and corners of holders, receptors - surface variation above this) the colour seen depends on
  // the viewpoint and on what hid what, so only the geometric term is used there.
  double max_color_surface_variation = 0.02;
  // Nor at the edge of what the target saw (neighbourhood centroid farther than this share of the
  // radius from the point): the gradient fitted from one side extrapolates a line or a patch that
  // the target saw only in part.
  double max_color_edge_offset = 0.2;
};

// Aligns `source` onto `target` starting from `initial` (T_target_source). Both clouds need
// colours. Throws std::invalid_argument for a cloud without colours, an empty schedule, a
// non-positive scale or lambda outside [0, 1].
RegistrationResult coloredIcp(const PointCloud& source, const PointCloud& target,
                              const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(),
                              const ColoredIcpParams& params = {});

}  // namespace twin
