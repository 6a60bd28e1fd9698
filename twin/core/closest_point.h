// Closest points on triangles and meshes (Ericson, Real-Time Collision Detection, 5.1.5: Voronoi
// regions of the triangle). Exact, for the few thousand triangles of a link; big queries belong to
// an accelerated structure.
#pragma once

#include <Eigen/Core>

#include "twin/core/mesh.h"

namespace twin {

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct MeshClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double distance = 0.0;
  int triangle = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit normal of that triangle
};

// Brute force over every triangle; triangle == -1 for an empty mesh.
MeshClosestPoint closestPointOnMesh(const Eigen::Vector3d& p, const Mesh& mesh);

}  // namespace twin
