#include "reconstruction/neighbour_search.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace twin {
namespace {

struct Adaptor {
  const std::vector<Eigen::Vector3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3,
                                                 std::uint32_t>;

bool before(const Neighbour& a, const Neighbour& b) {
  return a.squared_distance < b.squared_distance ||
         (a.squared_distance == b.squared_distance && a.index < b.index);
}

// nanoflann only offers points strictly nearer than worstDist(); reporting the bound one float
// step further keeps points at exactly the bound, so ties are settled by index here, not by the
// order in which the tree happens to visit them.
float inclusive(float d2) { return std::nextafter(d2, std::numeric_limits<float>::infinity()); }

// The k best by (distance, index), kept sorted by insertion.
class KBest {
 public:
  KBest(std::size_t k, float max_d2, std::vector<Neighbour>& out) : k_(k), max_d2_(max_d2), out_(out) {
    out_.clear();
  }
  std::size_t size() const { return out_.size(); }
  bool full() const { return out_.size() == k_; }
  bool addPoint(float d2, std::uint32_t index) {
    if (d2 > max_d2_) return true;
    const Neighbour n{index, d2};
    if (full() && !before(n, out_.back())) return true;
    if (full()) out_.pop_back();
    out_.insert(std::upper_bound(out_.begin(), out_.end(), n, before), n);
    return true;
  }
  float worstDist() const { return inclusive(full() ? out_.back().squared_distance : max_d2_); }

 private:
  std::size_t k_;
  float max_d2_;
  std::vector<Neighbour>& out_;
};

class OneBest {
 public:
  explicit OneBest(float max_d2) : best_{0, max_d2} {}
  std::size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(float d2, std::uint32_t index) {
    const Neighbour n{index, d2};
    if (d2 <= best_.squared_distance && (!found_ || before(n, best_))) {
      best_ = n;
      found_ = true;
    }
    return true;
  }
  float worstDist() const { return inclusive(best_.squared_distance); }
  bool found() const { return found_; }
  const Neighbour& best() const { return best_; }

 private:
  Neighbour best_;
  bool found_ = false;
};

class WithinRadius {
 public:
  WithinRadius(float r2, std::vector<Neighbour>& out) : r2_(r2), out_(out) { out_.clear(); }
  std::size_t size() const { return out_.size(); }
  bool full() const { return true; }
  bool addPoint(float d2, std::uint32_t index) {
    if (d2 <= r2_) out_.push_back({index, d2});
    return true;
  }
  float worstDist() const { return inclusive(r2_); }

 private:
  float r2_;
  std::vector<Neighbour>& out_;
};

}  // namespace

struct NeighbourSearch::Index {
  Adaptor adaptor;
  Tree tree;
  explicit Index(const std::vector<Eigen::Vector3f>* p)
      : adaptor{p},
        tree(3, adaptor,
             nanoflann::KDTreeSingleIndexAdaptorParams(16, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)) {
    tree.buildIndex();
  }
};

NeighbourSearch::NeighbourSearch(std::vector<Eigen::Vector3f> points) : points_(std::move(points)) {
  if (points_.size() >= std::size_t(std::numeric_limits<std::uint32_t>::max())) {
    throw std::invalid_argument("NeighbourSearch: more than 2^32 - 1 points");
  }
  index_ = std::make_unique<Index>(&points_);
}

NeighbourSearch::~NeighbourSearch() = default;

bool NeighbourSearch::nearest(const Eigen::Vector3f& q, Neighbour& out, float max_squared_distance) const {
  if (points_.empty()) return false;
  OneBest result(max_squared_distance);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (!result.found()) return false;
  out = result.best();
  return true;
}

void NeighbourSearch::knn(const Eigen::Vector3f& q, std::size_t k, std::vector<Neighbour>& out) const {
  out.clear();
  if (points_.empty() || k == 0) return;
  out.reserve(k);
  KBest result(k, std::numeric_limits<float>::max(), out);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
}

void NeighbourSearch::radius(const Eigen::Vector3f& q, float radius, std::vector<Neighbour>& out) const {
  out.clear();
  if (points_.empty()) return;
  WithinRadius result(radius * radius, out);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  std::sort(out.begin(), out.end(), before);
}

}  // namespace twin
