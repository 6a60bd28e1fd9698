#include "reconstruction/internal/scan_normals.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include "reconstruction/neighbour_search.h"

namespace twin::fit {

namespace {
std::vector<Eigen::Vector3f> asFloat(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3f> pf;
  pf.reserve(points.size());
  for (const Eigen::Vector3d& p : points) pf.push_back(p.cast<float>());
  return pf;
}
}  // namespace

ScanNormalEstimator::ScanNormalEstimator(const std::vector<Eigen::Vector3d>& points, std::size_t k,
                                         double max_variance_ratio)
    : points_(points), k_(k), max_variance_ratio_(max_variance_ratio),
      search_(std::make_unique<NeighbourSearch>(asFloat(points))) {}

ScanNormalEstimator::~ScanNormalEstimator() = default;

Eigen::Vector3d ScanNormalEstimator::at(std::size_t i) const {
  std::vector<Neighbour> nb;
  search_->knn(search_->points()[i], k_, nb);
  if (nb.size() < 3) return Eigen::Vector3d::Zero();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Neighbour& n : nb) c += points_[n.index];
  c /= double(nb.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Neighbour& n : nb) cov += (points_[n.index] - c) * (points_[n.index] - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  if (!(ev[1] > 0.0) || ev[0] > max_variance_ratio_ * ev[1]) return Eigen::Vector3d::Zero();
  return eig.eigenvectors().col(0);
}

std::vector<Eigen::Vector3d> scanNormals(const std::vector<Eigen::Vector3d>& points, std::size_t k,
                                         double max_variance_ratio) {
  std::vector<Eigen::Vector3d> out(points.size(), Eigen::Vector3d::Zero());
  if (points.empty()) return out;
  const ScanNormalEstimator estimator(points, k, max_variance_ratio);
  // Each normal from its own neighbours only: the same with any thread count.
  tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t i) { out[i] = estimator.at(i); });
  return out;
}

}  // namespace twin::fit
