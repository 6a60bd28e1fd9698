// The generalized cylinder of a harness (harness-reconstruction-from-tls Sec. 5.2, Fig. 9c):
// circles of the smoothed radius swept along the refined centerline with rotation-minimizing
// frames (twin/core/mesh_primitives.h sweepTube), closed by flat end discs, so the mesh is
// watertight.
//
// Vertex count: around each ring, enough vertices that the polygon's sagitta r (1 - cos(pi/n))
// stays within max_sagitta_m (a thick harness gets more), more where the centerline bends (the
// outer wall of a bend is stretched by 1 + r kappa). Along the centerline, a ring per sample.
// No self-intersection: neighbouring rings of radius r whose planes meet closer than r to the
// centerline (a discrete curvature radius below the tube radius) fold the inner wall over itself,
// so samples are merged there until the rings' planes meet outside the tube, and where even that
// cannot help (a bend genuinely tighter than the tube) the radius is capped to the bend radius.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

struct GeneralizedCylinderParams {
  int min_segments = 12;
  int max_segments = 64;
  double max_sagitta_m = 0.0005;
  double clearance_factor = 1.2;  // rings' planes must meet beyond this x the radius
};

struct GeneralizedCylinder {
  Mesh mesh;
  int segments = 0;
  std::vector<Eigen::Vector3d> path;  // the samples swept (after merging)
  std::vector<double> radii;
  std::size_t merged = 0;  // samples removed to keep rings apart
  std::size_t capped = 0;  // samples whose radius was capped to the bend radius
};

// The ring vertex count for radius r and largest curvature kappa (1/m).
int ringSegments(double radius_m, double max_curvature, const GeneralizedCylinderParams& params = {});

// Sweeps the tube; centerline and radii of the same size (at least 2 distinct points), radii > 0.
// Throws std::invalid_argument otherwise.
GeneralizedCylinder sweepGeneralizedCylinder(const std::vector<Eigen::Vector3d>& centerline,
                                             const std::vector<double>& radii,
                                             const GeneralizedCylinderParams& params = {});

}  // namespace twin
