// The OBB tree of Algorithm 1 step 2 (harness-reconstruction-from-tls, Sec. 5.1): a subset of the
// harness points is enclosed by a box oriented along the eigenvectors of its covariance (a PCA
// box, as the paper; not CGAL's minimal box, which is randomised - LIBRARY_NOTES); a subset with
// fewer than N_min points, or whose box is shorter than L_max along e1, is a leaf and records its
// centre; otherwise it is split by the plane through its mean perpendicular to e1.
// The boxes are kept whole (centre, axes, half extents, point indices) so that the SAT adjacency
// of the branched method (Sec. 6.2, issue 7) can reuse them.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace twin {

// A box with orthonormal axes (columns e1, e2, e3 by decreasing variance, right-handed).
struct OrientedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the middle of the box (not the mean)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // along e1, e2, e3
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();          // of the points
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();   // of the covariance, decreasing
  std::vector<std::size_t> point_indices;                  // into the caller's point array
  int depth = 0;                                           // 0 = the root

  double length() const { return 2.0 * half_extents.x(); }  // along e1 (Algorithm 1 line 11)
  Eigen::Vector3d axis(int k) const { return axes.col(k); }
  // A point in box coordinates is inside when |(p - centre) . e_k| <= half_extents[k] for all k.
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const;
};

// The PCA box of points[indices] (at least one index). Axis signs are fixed (the largest
// component of each of e1, e2 positive, e3 = e1 x e2) so that the box does not depend on the
// eigen solver's sign choice. A single point gives a zero-size box.
OrientedBox fitOrientedBox(const std::vector<Eigen::Vector3d>& points, std::vector<std::size_t> indices);

struct ObbTreeParams {
  int min_points = 128;        // N_min (paper Table 5)
  double max_length_m = 0.10;  // L_max (paper Table 5)
  int max_depth = 48;          // a guard only; the L_max rule ends recursion long before
  // N_min is the paper's count for its scan density (thousands of points per metre of harness).
  // On a sparser scan (one far station, occlusion) a box of L_max holds fewer than N_min points,
  // so the count rule, not L_max, would end the splitting and leave a few long boxes whose centres
  // cut the harness's bends. With this set, N_min is lowered to half the points an L_max-long box
  // holds at the segment's density (points per metre along the root box's e1, which is at most
  // the harness length, so the density is never underestimated), never below min_points_floor.
  bool adapt_min_points_to_density = true;
  int min_points_floor = 16;  // a covariance of fewer points is not a stable box
};

struct ObbTree {
  std::vector<OrientedBox> leaves;  // in a deterministic order (breadth-first, lower half first)
  std::size_t boxes = 0;            // all boxes made, inner ones included
  int depth = 0;                    // of the deepest leaf
  int min_points_used = 0;          // N_min after adapt_min_points_to_density
};

// Algorithm 1 step 2 on points[indices]. A split that leaves one side empty (all points on the
// plane) ends in a leaf. Empty indices give an empty tree.
ObbTree buildObbTree(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices,
                     const ObbTreeParams& params = {});

}  // namespace twin
