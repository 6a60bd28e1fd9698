#include "reconstruction/statistical_outlier_removal.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

#include "reconstruction/neighbour_search.h"

namespace twin {

StatisticalOutlierResult statisticalOutlierRemoval(const std::vector<Eigen::Vector3f>& points,
                                                   const std::vector<std::size_t>& subset,
                                                   const StatisticalOutlierParams& params) {
  if (params.neighbours == 0 || !(params.std_ratio >= 0)) {
    throw std::invalid_argument("statisticalOutlierRemoval: neighbours must be > 0 and std_ratio >= 0");
  }
  StatisticalOutlierResult out;
  if (subset.size() <= params.neighbours) {
    out.inliers = subset;
    return out;
  }
  std::vector<Eigen::Vector3f> local(subset.size());
  for (std::size_t i = 0; i < subset.size(); ++i) local[i] = points[subset[i]];
  const NeighbourSearch search(local);
  std::vector<double> mean_distance(subset.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, subset.size(), 1024), [&](const auto& range) {
    std::vector<Neighbour> nb;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      search.knn(local[i], params.neighbours + 1, nb);  // the point itself comes first
      double sum = 0.0;
      std::size_t used = 0;
      for (const Neighbour& n : nb) {
        if (n.index == i) continue;
        sum += std::sqrt(double(n.squared_distance));
        ++used;
      }
      mean_distance[i] = used ? sum / double(used) : 0.0;
    }
  });
  double mean = 0.0;
  for (double d : mean_distance) mean += d;
  mean /= double(mean_distance.size());
  double var = 0.0;
  for (double d : mean_distance) var += (d - mean) * (d - mean);
  const double sd = std::sqrt(var / double(mean_distance.size() - 1));
  out.mean_distance_m = mean;
  out.threshold_m = mean + params.std_ratio * sd;
  for (std::size_t i = 0; i < subset.size(); ++i) {
    if (mean_distance[i] <= out.threshold_m) out.inliers.push_back(subset[i]);
  }
  return out;
}

}  // namespace twin
