// The closed convex hull of points as a triangle mesh (CGAL convex_hull_3 behind the .cpp): the
// fallback description of a static harness piece too short or blobby for a centerline.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::internal {

// Empty mesh when the points span no volume (fewer than 4, or all coplanar). Outward CCW faces.
Mesh convexHullMesh(const std::vector<Eigen::Vector3d>& points);

}  // namespace twin::internal
