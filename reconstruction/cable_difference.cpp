#include "reconstruction/cable_difference.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <stdexcept>

#include "reconstruction/neighbour_search.h"

namespace twin {

CableDifferenceResult cableDifference(const std::vector<Eigen::Vector3f>& before,
                                      const std::vector<Eigen::Vector3f>& after_in_before,
                                      const CableDifferenceParams& params) {
  if (!(params.theta_m > 0) || !(params.coverage_m == 0 || params.coverage_m > params.theta_m)) {
    throw std::invalid_argument("cableDifference: theta must be positive and coverage (if set) above it");
  }
  const auto t0 = std::chrono::steady_clock::now();
  CableDifferenceResult out;
  out.theta_m = params.theta_m;
  out.after_points = after_in_before.size();
  const NeighbourSearch search(before);
  const float theta2 = float(params.theta_m * params.theta_m);
  const float coverage2 = params.coverage_m > 0 ? float(params.coverage_m * params.coverage_m) : 3.4e38f;
  // 0: explained by the before scan, 1: a candidate, 2: outside the before scan's coverage.
  std::vector<char> candidate(after_in_before.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, after_in_before.size(), 4096), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      Neighbour nb;
      // Eq. 2: no before point within theta.
      if (!search.nearest(after_in_before[i], nb, coverage2)) {
        candidate[i] = 2;
      } else {
        candidate[i] = nb.squared_distance > theta2;
      }
    }
  });
  for (std::size_t i = 0; i < candidate.size(); ++i) {
    if (candidate[i] == 1) out.candidates.push_back(i);
    out.uncovered += candidate[i] == 2;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace twin
