#include "reconstruction/voxel_subsample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "twin/core/error.h"

namespace twin {

std::vector<std::size_t> voxelSubsample(const std::vector<Eigen::Vector3f>& points, double voxel_m) {
  if (!(voxel_m > 0.0)) throw InternalError("voxelSubsample: voxel must be positive");
  // Key = the three voxel coordinates packed in 21 bits each (+-1e6 voxels per axis: at 1 mm
  // that is +-1 km, far beyond any cell).
  constexpr std::int64_t kBias = std::int64_t(1) << 20;
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
  keyed.reserve(points.size());
  const double inv = 1.0 / voxel_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    std::uint64_t key = 0;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t c = std::int64_t(std::floor(double(p[a]) * inv)) + kBias;
      if (c < 0 || c >= 2 * kBias) inside = false;
      key = (key << 21) | std::uint64_t(c & ((std::int64_t(1) << 21) - 1));
    }
    if (inside) keyed.emplace_back(key, i);
  }
  // Sorting by (key, index) makes the first of each run the lowest index: deterministic.
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < keyed.size(); ++k)
    if (k == 0 || keyed[k].first != keyed[k - 1].first) kept.push_back(keyed[k].second);
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace twin
