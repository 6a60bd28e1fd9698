// Exact distance from points and segments to one triangle mesh (a link, a harness piece) in the
// mesh's frame: the triangles in a bounding-box hierarchy (median splits along the longest axis of
// their centroids), searched nearest box first, so that a query skips every box that cannot beat
// the best triangle found so far (closest points per triangle by Ericson's Voronoi regions,
// closest_point.h; segments: segment_distance.h). Inside or outside: the signed count of ray
// crossings through the same boxes, which for a closed mesh is its winding number; where three
// rays disagree (an open mesh), the generalized winding number (Jacobson et al., "Robust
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

struct MeshSegmentHit {
  double distance = 0.0;  // unsigned, 0 where the segment crosses a triangle
  Eigen::Vector3d on_segment = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_mesh = Eigen::Vector3d::Zero();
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
  // The closest points of segment [p0, p1] and the mesh, searched like closest() (a box is
  // skipped when the segment's own bounding box, or its midpoint's ball of half its length, is
  // farther from it than the best so far): a rope's capsule axis against a link.
  MeshSegmentHit closestToSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                  double upper_bound = std::numeric_limits<double>::infinity()) const;
  // Generalized winding number of the mesh around p (1 inside a closed outward mesh, 0 outside).
  // A pass over every triangle.
  double windingNumber(const Eigen::Vector3d& p) const;
  // The signed count of triangles the ray p + s d (s > 0) crosses, +1 where it leaves through a
  // triangle facing along d: for a closed mesh, its winding number around p. Through the boxes.
  int rayCrossings(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const;
  // Whether p is inside (winding number > 1/2), for p off the surface: the crossing count along
  // three rays when they agree (exact for a closed mesh: the winding number is the same integer
  // along every ray), windingNumber(p) when they do not (an open mesh, a ray through an edge).
  bool inside(const Eigen::Vector3d& p) const;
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
