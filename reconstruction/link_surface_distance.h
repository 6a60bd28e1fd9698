// Exact distance from a point to a soup of posed link triangles: a bounding-volume hierarchy
// (median split along the longest axis of the triangle centroids) searched best-first with the
// current best distance as the pruning bound, so the answer equals brute force over every
// triangle (twin/core/closest_point.h) while testing only a few dozen triangles per point.
// Used by link-point removal (Sec. 3) and by the articulated fit for residuals.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

namespace twin {

struct SurfaceNearest {
  double distance = std::numeric_limits<double>::infinity();
  std::int32_t triangle = -1;  // -1: nothing within the search range
  std::int32_t tag = -1;       // the triangle's tag (link index), -1 with triangle
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

class TriangleDistanceTree {
 public:
  // `tags` has one entry per triangle (or is empty: all tags 0). Degenerate triangles are kept
  // (closestPointOnTriangle handles them). Throws InternalError on an index out of range.
  TriangleDistanceTree(std::vector<Eigen::Vector3d> vertices,
                       std::vector<Eigen::Vector3i> triangles, std::vector<std::int32_t> tags);

  // The nearest triangle within max_distance (inclusive); triangle == -1 if none. With
  // only_tag >= 0, the nearest among the triangles of that tag (one link of the soup).
  SurfaceNearest nearest(const Eigen::Vector3d& p, double max_distance = std::numeric_limits<double>::infinity(),
                         std::int32_t only_tag = -1) const;

  // Distance from p to one triangle (index as in SurfaceNearest::triangle), computed as nearest()
  // computes it.
  double distanceToTriangle(std::int32_t triangle, const Eigen::Vector3d& p) const;

  std::size_t triangleCount() const { return triangles_.size(); }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::int32_t first = 0;  // leaf: first index into order_; inner: left child (right = left + 1)
    std::int32_t count = 0;  // leaf: triangle count; 0 for inner nodes
  };
  void build(std::int32_t node, std::int32_t first, std::int32_t count);

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<std::int32_t> tags_;
  std::vector<std::int32_t> order_;  // triangle indices, grouped by leaf
  std::vector<Eigen::Vector3d> centroids_;
  std::vector<Node> nodes_;
};

}  // namespace twin
