// Cross-section points of a harness (harness-reconstruction-from-tls Sec. 5.2, Fig. 9a): cutting
// planes at equal steps along the centerline, each with the centerline's B-spline tangent as its
// normal, intersected with the wireframe's edges. An edge counts for a plane only when it lies near
// that part of the centerline (its nearest centerline sample is within a few steps of the plane's)
// and its crossing is within max_radius_m of the plane's centre, so that a harness passing near
// itself, or a far piece of the same segment, does not leak into a section.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reconstruction/harness_wireframe.h"

namespace twin {

struct CuttingPlaneAt {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // on the centerline
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit tangent
  double arc_length_m = 0.0;
};

struct CrossSection {
  CuttingPlaneAt plane;
  std::vector<Eigen::Vector3d> points;  // edge crossings, in the plane
  // Per point, t (1 - t) |c|^2 for the crossing at t along its edge, c the edge projected into
  // the plane: a crossing lies on a chord of the surface, inside a circle of radius R by about
  // t (1 - t) |c|^2 / (2 R) (the chord's sagitta at t). ransac_circle.h corrects for it.
  std::vector<double> chord_terms;
};

struct CrossSectionParams {
  double max_radius_m = 0.1;  // crossings farther from the plane's centre are ignored
  // An edge is tested against the planes whose index is within this many of the edge's nearest
  // plane (plus as many as the edge is long in steps).
  int index_window = 3;
};

// Planes at the given centerline samples (points and unit tangents, ordered along the curve).
std::vector<CuttingPlaneAt> cuttingPlanes(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<Eigen::Vector3d>& tangents,
                                          const std::vector<double>& arc_length_m);

// One section per plane, crossings in edge order (deterministic).
std::vector<CrossSection> crossSections(const Wireframe& wireframe, const std::vector<CuttingPlaneAt>& planes,
                                        const CrossSectionParams& params = {});

}  // namespace twin
