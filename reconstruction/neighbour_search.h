// k-nearest and radius neighbours among float points (a k-d tree, nanoflann behind the .cpp), for
// the before/after cable method: colour gradients and normals of colored ICP, correspondences, the
// before/after difference, statistical outlier removal. Queries are thread-safe and exact; results
// come sorted by distance, ties by index, so they never depend on the tree's internal order.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace twin {

struct Neighbour {
  std::uint32_t index = 0;
  float squared_distance = 0.0f;
};

class NeighbourSearch {
 public:
  // Holds a copy of the points. Throws std::invalid_argument for more than 2^32 - 1 points.
  explicit NeighbourSearch(std::vector<Eigen::Vector3f> points);
  ~NeighbourSearch();
  NeighbourSearch(const NeighbourSearch&) = delete;
  NeighbourSearch& operator=(const NeighbourSearch&) = delete;

  // The nearest point; false when the cloud is empty or none lies within max_squared_distance.
  bool nearest(const Eigen::Vector3f& q, Neighbour& out, float max_squared_distance = 3.4e38f) const;
  // Up to k nearest, sorted (fewer when the cloud is smaller). Replaces `out`.
  void knn(const Eigen::Vector3f& q, std::size_t k, std::vector<Neighbour>& out) const;
  // All within `radius` (inclusive), sorted. Replaces `out`.
  void radius(const Eigen::Vector3f& q, float radius, std::vector<Neighbour>& out) const;

  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  std::size_t size() const { return points_.size(); }

 private:
  struct Index;
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<Index> index_;
};

}  // namespace twin
