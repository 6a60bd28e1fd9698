#include "reconstruction/point_kd_tree.h"

#include <nanoflann.hpp>

namespace twin {
namespace {

struct Adaptor {
  const std::vector<Eigen::Vector3d>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, 3,
                                                 std::size_t>;

// Keeps the single best, breaking distance ties by the lower index so that the answer does not
// depend on the tree's traversal order.
class BestOne {
 public:
  explicit BestOne(double max_d2) : worst_(max_d2) {}
  std::size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(double d2, std::size_t index) {
    if (d2 < worst_ || (d2 == worst_ && found_ && index < index_) || (d2 == worst_ && !found_)) {
      worst_ = d2;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  double worstDist() const { return worst_; }
  bool found() const { return found_; }
  std::size_t index() const { return index_; }

 private:
  double worst_;
  std::size_t index_ = 0;
  bool found_ = false;
};

}  // namespace

struct PointKdTree::Index {
  Adaptor adaptor;
  Tree tree;
  explicit Index(const std::vector<Eigen::Vector3d>* p)
      : adaptor{p}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

PointKdTree::PointKdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  index_ = std::make_unique<Index>(&points_);
}

PointKdTree::~PointKdTree() = default;

PointNearest PointKdTree::nearest(const Eigen::Vector3d& q, double max_distance) const {
  PointNearest out;
  if (points_.empty() || !q.allFinite()) return out;
  const double max_d2 = std::isfinite(max_distance) ? max_distance * max_distance
                                                    : std::numeric_limits<double>::max();
  BestOne best(max_d2);
  const double query[3] = {q.x(), q.y(), q.z()};
  index_->tree.findNeighbors(best, query, nanoflann::SearchParams());
  if (best.found()) {
    out.index = std::int64_t(best.index());
    out.distance = (points_[best.index()] - q).norm();
  }
  return out;
}

}  // namespace twin
