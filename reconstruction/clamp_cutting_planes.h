// Clamp cutting planes of dynamic harness segmentation (harness-reconstruction-from-tls, Sec. 4.3,
// Fig. 7b): each clamp has an upper and a lower mounting surface, and for dynamic harnesses these
// two surfaces are the cutting planes that bound the harness segment.
//
// Here the mounting surfaces are the clamp body's two faces across the harness axis: the planes
// x = body.min.x (lower) and x = body.max.x (upper) of the clamp frame, where the harness enters
// and leaves the clamp (not the face bolted to the link, which assets/clamps/README.md calls the
// mount face). Their normals point out of the clamp along -x and +x.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reconstruction/cutting_plane.h"
#include "reconstruction/harness_clamps.h"

namespace twin {

struct ClampCuttingPlanes {
  int clamp = -1;  // index into the caller's clamp list
  Eigen::Isometry3d T_world_clamp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_clamp_world = Eigen::Isometry3d::Identity();
  CuttingPlane lower;  // at body.min.x, normal -x (world)
  CuttingPlane upper;  // at body.max.x, normal +x (world)
  Eigen::AlignedBox3d body;  // clamp frame

  // -1: beyond the lower surface, +1: beyond the upper one, 0: between them (any lateral place).
  int side(const Eigen::Vector3d& p_world) const;
  // Within the clamp body's box grown by `tolerance` on every side.
  bool insideBody(const Eigen::Vector3d& p_world, double tolerance) const;
  // ... grown by `tolerance` across the harness axis and by `axial_tolerance` along it.
  bool insideBody(const Eigen::Vector3d& p_world, double tolerance, double axial_tolerance) const;
  // Across the harness axis (clamp y and z) within the body's box grown by `margin`: where the
  // harness passing through the clamp can be.
  bool withinCrossSection(const Eigen::Vector3d& p_world, double margin) const;
  // The segment from a to b crosses a mounting surface within the cross-section grown by
  // `margin`: a neighbour graph edge that the clamp's cutting planes cut.
  bool separates(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin) const;
  // p lies beyond one mounting surface by at most `reach`, within the cross-section grown by
  // `margin`: a harness point where the clamp holds the harness.
  bool atMountingSurface(const Eigen::Vector3d& p_world, double reach, double margin) const;
  // World-frame box of the body grown by `margin` (a cheap pre-test).
  Eigen::AlignedBox3d worldBounds(double margin) const;
};

// The planes of `clamp` with its link posed at T_world_link.
ClampCuttingPlanes clampCuttingPlanes(const HarnessClamp& clamp, const Eigen::Isometry3d& T_world_link,
                                      int clamp_index);

}  // namespace twin
