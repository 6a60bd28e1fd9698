// The Gauss-Newton loop that point-to-plane ICP and colored ICP share: move the source by the current
// estimate, pair every source point with its nearest target point within the correspondence
// distance, let the variant linearize its residuals there, weight them robustly, solve the 6x6
// normal equations for a twist (rotation vector, translation) and compose it onto the estimate.
// Internal to reconstruction/.
//
// Robust weights: the after scan of a before/after pair holds what the before scan lacks (the
// cables, connectors), whose residuals would pull the alignment towards them. Every iteration
// estimates the scale of the geometric residuals by their median absolute value (x 1.4826, the
// normal consistency factor) and weights each pairing - both its rows - by Tukey's biweight of its
// geometric residual with c = 4.685 scales (IRLS): early, when everything is misaligned, the scale
// is large and nothing is cut; as the alignment settles, new objects fall outside. The colour rows
// get no robust weight of their own: on a board whose texture is a few printed lines, the
// informative colour residuals are the minority and a median would call them outliers.
//
// The sums run over fixed blocks of correspondences in parallel and the block sums are added in
// block order, so the result has the same bits with any thread count (DESIGN.md).
#pragma once

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "reconstruction/neighbour_search.h"
#include "reconstruction/registration_cloud.h"
#include "reconstruction/registration_result.h"

namespace twin::internal {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The linearized residuals of one correspondence (already multiplied by the square roots of the
// variant's term weights). Rows are for the update applied on the left: T <- exp(x) T.
struct IcpTerms {
  Vector6d J_geometric = Vector6d::Zero();
  double r_geometric = 0.0;  // weighted
  double raw_geometric = 0.0;  // unweighted, m (for the report)
  bool has_color = false;
  Vector6d J_color = Vector6d::Zero();
  double r_color = 0.0;
  double raw_color = 0.0;
  bool valid = true;  // the variant may refuse a pairing (colored ICP: a colour the target lacks there)
};

// The twist x = (omega, t) as a rigid motion: rotation by the angle-axis vector omega, then t.
inline Eigen::Isometry3d twistToIsometry(const Vector6d& x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = x.head<3>();
  const double angle = w.norm();
  if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  T.translation() = x.tail<3>();
  return T;
}

inline double tukeyWeight(double r, double c) {
  const double u = r / c;
  return std::abs(u) >= 1.0 ? 0.0 : (1.0 - u * u) * (1.0 - u * u);
}

// 1.4826 x the median of |r| over the valid terms (0 when there are none).
template <class Get>
double robustScale(const std::vector<IcpTerms>& terms, Get get) {
  std::vector<double> a;
  a.reserve(terms.size());
  for (const IcpTerms& t : terms) {
    if (t.valid) a.push_back(std::abs(get(t)));
  }
  if (a.empty()) return 0.0;
  const auto mid = a.begin() + std::ptrdiff_t(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  return 1.4826 * *mid;
}

// One scale of ICP. `linearize(source_index, target_index, moved_source_point)` returns the
// variant's IcpTerms (valid set by the loop).
template <class Linearize>
RegistrationScaleReport runIcpScale(const RegistrationCloud& source, const NeighbourSearch& target_search,
                                    Eigen::Isometry3d& T, const RegistrationScale& scale,
                                    const RegistrationConvergence& convergence, Linearize linearize) {
  constexpr std::size_t kBlock = 2048;
  constexpr double kTukey = 4.685;
  RegistrationScaleReport report;
  report.voxel_m = scale.voxel_m;
  report.max_correspondence_m = scale.max_correspondence_m;
  report.source_points = source.points.size();
  report.target_points = target_search.size();
  const float max_d2 = float(scale.max_correspondence_m * scale.max_correspondence_m);
  const std::size_t n = source.points.size();
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<IcpTerms> terms(n);
  struct Block {
    Matrix6d JtJ = Matrix6d::Zero();
    Vector6d Jtr = Vector6d::Zero();
  };
  std::vector<Block> partial(blocks);
  double last_fitness = -1.0, last_rmse = -1.0;
  // Where the source is (at the current estimate) and how far it reaches, for the motion test.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double extent = 0.0;
  for (const Eigen::Vector3d& p : source.points) centroid += p;
  if (n) centroid /= double(n);
  for (const Eigen::Vector3d& p : source.points) extent = std::max(extent, (p - centroid).norm());
  centroid = T * centroid;

  // Correspondences and residuals at the current estimate; fills the report's figures.
  auto linearizeAll = [&]() {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kBlock), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const Eigen::Vector3d q = T * source.points[i];
        Neighbour nb;
        if (!target_search.nearest(q.cast<float>(), nb, max_d2)) {
          terms[i].valid = false;
          continue;
        }
        terms[i] = linearize(i, std::size_t(nb.index), q);
      }
    });
    std::size_t pairs = 0;
    double g2 = 0.0, c2 = 0.0;
    for (const IcpTerms& t : terms) {
      if (!t.valid) continue;
      ++pairs;
      g2 += t.raw_geometric * t.raw_geometric;
      c2 += t.raw_color * t.raw_color;
    }
    report.fitness = n ? double(pairs) / double(n) : 0.0;
    report.inlier_rmse_m = pairs ? std::sqrt(g2 / double(pairs)) : 0.0;
    report.color_rmse = pairs ? std::sqrt(c2 / double(pairs)) : 0.0;
    return pairs;
  };

  for (int it = 0; it < scale.max_iterations; ++it) {
    if (linearizeAll() < 6) break;
    const double fitness = report.fitness, rmse = report.inlier_rmse_m;
    if (last_fitness >= 0 && std::abs(last_fitness - fitness) <= convergence.relative_fitness * std::max(fitness, 1e-12) &&
        std::abs(last_rmse - rmse) <= convergence.relative_rmse * std::max(rmse, 1e-12)) {
      report.converged = true;
      break;
    }
    last_fitness = fitness;
    last_rmse = rmse;
    const double cg = kTukey * std::max(robustScale(terms, [](const IcpTerms& t) { return t.r_geometric; }), 1e-12);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& range) {
      for (std::size_t b = range.begin(); b != range.end(); ++b) {
        Block acc;
        const std::size_t end = std::min(n, (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < end; ++i) {
          const IcpTerms& t = terms[i];
          if (!t.valid) continue;
          const double wg = tukeyWeight(t.r_geometric, cg);
          acc.JtJ.template selfadjointView<Eigen::Upper>().rankUpdate(t.J_geometric, wg);
          acc.Jtr += wg * t.r_geometric * t.J_geometric;
          if (t.has_color) {
            acc.JtJ.template selfadjointView<Eigen::Upper>().rankUpdate(t.J_color, wg);
            acc.Jtr += wg * t.r_color * t.J_color;
          }
        }
        partial[b] = acc;
      }
    });
    Block total;
    for (const Block& p : partial) {
      total.JtJ += p.JtJ;
      total.Jtr += p.Jtr;
    }
    Matrix6d A = total.JtJ.template selfadjointView<Eigen::Upper>();
    // A small ridge keeps directions the residuals hardly constrain (sliding on a plane for
    // point-to-plane ICP) where they are instead of letting rounding noise turn them.
    A.diagonal().array() += 1e-6 * std::max(A.trace(), 1e-300);
    Vector6d x = A.ldlt().solve(-total.Jtr);
    if (!x.allFinite()) break;
    // How far the update moves the source: its centroid's displacement plus the turn times its reach.
    auto motionOf = [&](const Vector6d& step) {
      return (twistToIsometry(step) * centroid - centroid).norm() + step.head<3>().norm() * extent;
    };
    const double max_motion = convergence.max_motion_voxels * scale.voxel_m;
    double motion = motionOf(x);
    if (max_motion > 0 && motion > max_motion) {
      x *= max_motion / motion;
      motion = motionOf(x);
    }
    T = twistToIsometry(x) * T;
    centroid = twistToIsometry(x) * centroid;
    ++report.iterations;
    if (motion < convergence.min_motion_voxels * scale.voxel_m) {
      report.converged = true;
      break;
    }
  }
  linearizeAll();  // the figures at the final estimate
  return report;
}

}  // namespace twin::internal
