// Nearest scan point of a query, exact (a k-d tree, nanoflann), for the model-to-scan terms of the
// articulated fit. nanoflann stays inside the .cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace twin {

struct PointNearest {
  std::int64_t index = -1;  // -1: no point within the range
  double distance = std::numeric_limits<double>::infinity();
};

class PointKdTree {
 public:
  explicit PointKdTree(std::vector<Eigen::Vector3d> points);
  ~PointKdTree();
  PointKdTree(const PointKdTree&) = delete;
  PointKdTree& operator=(const PointKdTree&) = delete;

  // The nearest point within max_distance (inclusive); ties go to the lower index.
  PointNearest nearest(const Eigen::Vector3d& q,
                       double max_distance = std::numeric_limits<double>::infinity()) const;

  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  std::size_t size() const { return points_.size(); }

 private:
  struct Index;
  std::vector<Eigen::Vector3d> points_;
  std::unique_ptr<Index> index_;
};

}  // namespace twin
