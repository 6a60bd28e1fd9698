#include "reconstruction/internal/piece_ends.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace twin::segmentation {

PieceEnds pieceEnds(const PointCloud& cloud, const std::vector<std::size_t>& points, double window) {
  PieceEnds out;
  if (points.size() < 3) return out;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : points) mean += cloud.positions[i].cast<double>();
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : points) {
    const Eigen::Vector3d d = cloud.positions[i].cast<double>() - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / double(points.size()));
  const Eigen::Vector3d e1 = eig.eigenvectors().col(2);
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i : points) {
    const double t = (cloud.positions[i].cast<double>() - mean).dot(e1);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  // Longer than a few windows and clearly longer than wide (variance across at most half the
  // variance along): a direction to continue along.
  if (hi - lo < 4.0 * window || eig.eigenvalues()(1) > 0.5 * eig.eigenvalues()(2)) return out;
  out.elongated = true;
  for (int side = 0; side < 2; ++side) {
    const double end = side == 0 ? lo : hi;
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
    std::size_t tips = 0;
    for (std::size_t i : points) {
      const Eigen::Vector3d p = cloud.positions[i].cast<double>();
      if (std::abs((p - mean).dot(e1) - end) <= window) tip += p, ++tips;
    }
    out.point[side] = tip / double(std::max<std::size_t>(tips, 1));
    out.outward[side] = side == 0 ? Eigen::Vector3d(-e1) : e1;
  }
  return out;
}

bool piecesContinue(const PieceEnds& a, const PieceEnds& b, double max_gap) {
  if (!a.elongated || !b.elongated) return false;
  const double cos_max = std::cos(M_PI / 4.0);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector3d gap = b.point[j] - a.point[i];
      const double length = gap.norm();
      if (!(length > 0.0) || length > max_gap) continue;
      if (a.outward[i].dot(gap) >= cos_max * length && b.outward[j].dot(-gap) >= cos_max * length) return true;
    }
  }
  return false;
}


}  // namespace twin::segmentation
