// Surface normals of the articulated fit's scan points, for its normal-agreement test
// (chain_refinement.h): a floor or table point beside a link's foot lies within the trim of the
// foot's side faces, and only its normal (up, against the faces' horizontal ones) tells that it is
// not the foot. Each normal is the least-variance axis of the point's k nearest neighbours
// (principal component analysis); zero where they span no surface (a line, a blob: smallest
// variance above max_variance_ratio of the middle one), so that such points keep every match.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace twin {
class NeighbourSearch;
}

namespace twin::fit {

// One point's normal at a time, for callers that need only some (the refinement reads the normals
// of the points it matches, a third of the demo's): the same value scanNormals gives it.
class ScanNormalEstimator {
 public:
  // Keeps a reference to `points`, which must outlive the estimator.
  explicit ScanNormalEstimator(const std::vector<Eigen::Vector3d>& points, std::size_t k = 12,
                               double max_variance_ratio = 0.3);
  ~ScanNormalEstimator();
  Eigen::Vector3d at(std::size_t i) const;  // thread-safe

 private:
  const std::vector<Eigen::Vector3d>& points_;
  std::size_t k_;
  double max_variance_ratio_;
  std::unique_ptr<NeighbourSearch> search_;
};

std::vector<Eigen::Vector3d> scanNormals(const std::vector<Eigen::Vector3d>& points, std::size_t k = 12,
                                         double max_variance_ratio = 0.3);

}  // namespace twin::fit
