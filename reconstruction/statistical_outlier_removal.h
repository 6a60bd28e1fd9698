// Statistical outlier removal (Rusu et al. 2008, as PCL's StatisticalOutlierRemoval): every point's
// mean distance to its k nearest neighbours; points whose mean lies more than std_ratio standard
// deviations above the mean of all of them are noise. Both parameters are always set: PCL's
// defaults (meanK 1, stddev 0) remove about half of any cloud (LIBRARY_NOTES).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin {

struct StatisticalOutlierParams {
  std::size_t neighbours = 16;  // k, not counting the point itself
  double std_ratio = 3.0;  // 2 already trims the ends of a cable, where points have neighbours on one side only
};

struct StatisticalOutlierResult {
  std::vector<std::size_t> inliers;  // the kept entries of `subset`, in its order
  double mean_distance_m = 0.0;      // mean over all points of their mean neighbour distance
  double threshold_m = 0.0;
};

// Among points[subset[...]] only. Fewer than neighbours + 1 points: all kept. Throws
// std::invalid_argument for neighbours == 0 or a negative std_ratio.
StatisticalOutlierResult statisticalOutlierRemoval(const std::vector<Eigen::Vector3f>& points,
                                                   const std::vector<std::size_t>& subset,
                                                   const StatisticalOutlierParams& params = {});

}  // namespace twin
