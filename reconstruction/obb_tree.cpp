#include "reconstruction/obb_tree.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

namespace twin {

bool OrientedBox::contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d local = axes.transpose() * (p - centre);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(local[k]) > half_extents[k] + margin) return false;
  }
  return true;
}

namespace {

// Makes the sign of an eigenvector reproducible: its component of largest magnitude positive.
Eigen::Vector3d canonicalSign(const Eigen::Vector3d& v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v[k] < 0.0 ? Eigen::Vector3d(-v) : v;
}

}  // namespace

OrientedBox fitOrientedBox(const std::vector<Eigen::Vector3d>& points, std::vector<std::size_t> indices) {
  OrientedBox box;
  box.point_indices = std::move(indices);
  if (box.point_indices.empty()) return box;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : box.point_indices) mean += points[i];
  mean /= double(box.point_indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : box.point_indices) {
    const Eigen::Vector3d d = points[i] - mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= double(box.point_indices.size());
  // Eigen returns eigenvalues in increasing order: e1 is the last column.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d e1 = canonicalSign(solver.eigenvectors().col(2));
  Eigen::Vector3d e2 = solver.eigenvectors().col(1);
  e2 = canonicalSign((e2 - e2.dot(e1) * e1).normalized());
  const Eigen::Vector3d e3 = e1.cross(e2);
  box.axes.col(0) = e1;
  box.axes.col(1) = e2;
  box.axes.col(2) = e3;
  box.eigenvalues = Eigen::Vector3d(solver.eigenvalues()[2], solver.eigenvalues()[1], solver.eigenvalues()[0]);
  box.mean = mean;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i : box.point_indices) {
    const Eigen::Vector3d local = box.axes.transpose() * (points[i] - mean);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  box.half_extents = 0.5 * (hi - lo);
  box.centre = mean + box.axes * (0.5 * (hi + lo));
  return box;
}

ObbTree buildObbTree(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices,
                     const ObbTreeParams& params) {
  ObbTree tree;
  if (indices.empty()) return tree;
  int min_points = std::max(params.min_points, 1);
  if (params.adapt_min_points_to_density) {
    const OrientedBox root = fitOrientedBox(points, indices);
    const double per_box = double(indices.size()) * params.max_length_m / std::max(root.length(), params.max_length_m);
    min_points = std::min(min_points, std::max(params.min_points_floor, int(0.5 * per_box)));
  }
  tree.min_points_used = min_points;
  // Algorithm 1 lines 5-17: a queue of subsets, breadth first.
  std::deque<std::pair<std::vector<std::size_t>, int>> queue;
  queue.emplace_back(indices, 0);
  while (!queue.empty()) {
    auto [subset, depth] = std::move(queue.front());
    queue.pop_front();
    OrientedBox box = fitOrientedBox(points, std::move(subset));
    box.depth = depth;
    ++tree.boxes;
    const bool leaf = box.point_indices.size() < std::size_t(min_points) ||
                      box.length() < params.max_length_m || depth >= params.max_depth;
    if (!leaf) {
      // Line 14: the plane through the mean perpendicular to e1.
      std::vector<std::size_t> lower, upper;
      const Eigen::Vector3d e1 = box.axis(0);
      for (std::size_t i : box.point_indices) {
        ((points[i] - box.mean).dot(e1) < 0.0 ? lower : upper).push_back(i);
      }
      if (!lower.empty() && !upper.empty()) {
        queue.emplace_back(std::move(lower), depth + 1);
        queue.emplace_back(std::move(upper), depth + 1);
        continue;
      }
    }
    tree.depth = std::max(tree.depth, depth);
    tree.leaves.push_back(std::move(box));
  }
  return tree;
}

}  // namespace twin
