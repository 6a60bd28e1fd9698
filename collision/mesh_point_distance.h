// Exact distance from points to one triangle mesh (a link, a harness piece) in the mesh's frame:
// the triangles in a bounding-box hierarchy (median splits along the longest axis of their
// centroids), searched nearest box first, so that a query skips every box that cannot beat the
// best triangle found so far (closest points per triangle by Ericson's Voronoi regions,
// closest_point.h). The sign comes from the generalized winding number (Jacobson et al., "Robust
// Inside-Outside Segmentation using Generalized Winding Numbers", SIGGRAPH 2013): inside a closed
// mesh it is 1.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

struct MeshPointHit {
  double distance = 0.0;  // unsigned
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // closest point on the mesh
  int triangle = -1;
};

class MeshPointDistance {
 public:
  MeshPointDistance() = default;
  explicit MeshPointDistance(const Mesh& mesh);

  bool empty() const { return a_.empty(); }
  // The closest point; only triangles that could be nearer than `upper_bound` are visited (returns
  // triangle == -1 and distance = upper_bound when none is). On a tie the lowest triangle index.
  MeshPointHit closest(const Eigen::Vector3d& p,
                       double upper_bound = std::numeric_limits<double>::infinity()) const;
  // Generalized winding number of the mesh around p (1 inside a closed outward mesh, 0 outside).
  double windingNumber(const Eigen::Vector3d& p) const;
  // Largest distance of a vertex from the mesh frame's origin.
  double radius() const { return radius_; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::int32_t first = 0;  // leaf: first triangle (in a_/b_/c_ order); inner: left child (right = left + 1)
    std::int32_t count = 0;  // leaf: triangle count; 0 for inner nodes
  };
  // Triangles stored in leaf order; index_ maps back to the mesh's triangle index.
  std::vector<Eigen::Vector3d> a_, b_, c_;
  std::vector<std::int32_t> index_;
  std::vector<Node> nodes_;
  double radius_ = 0.0;
};

}  // namespace twin
