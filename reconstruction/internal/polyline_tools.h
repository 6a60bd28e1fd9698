// Small polyline helpers shared by the cable ordering, centerline and curve code. Internal to
// reconstruction/.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace twin::internal {

inline std::vector<double> arcLengths(const std::vector<Eigen::Vector3d>& line) {
  std::vector<double> arc(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i) arc[i] = arc[i - 1] + (line[i] - line[i - 1]).norm();
  return arc;
}

// The point at arc length s (clamped to the polyline), given the vertex arcs.
inline Eigen::Vector3d pointAtArc(const std::vector<Eigen::Vector3d>& line, const std::vector<double>& arc, double s) {
  if (line.size() == 1) return line.front();
  s = std::clamp(s, 0.0, arc.back());
  const std::size_t hi = std::size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
  const std::size_t i = std::min(hi == 0 ? 0 : hi - 1, line.size() - 2);
  const double len = arc[i + 1] - arc[i];
  const double t = len > 0 ? std::clamp((s - arc[i]) / len, 0.0, 1.0) : 0.0;
  return line[i] + t * (line[i + 1] - line[i]);
}

// Equal arc-length resampling at about `spacing`, then a moving average of half-width `half` that
// narrows towards the ends so that they stay where they are.
inline std::vector<Eigen::Vector3d> smoothPolyline(const std::vector<Eigen::Vector3d>& line, double spacing, double half) {
  const std::vector<double> arc = arcLengths(line);
  const double total = arc.back();
  const std::size_t n = std::max<std::size_t>(2, std::size_t(std::ceil(total / spacing)) + 1);
  std::vector<Eigen::Vector3d> even(n);
  for (std::size_t k = 0; k < n; ++k) even[k] = pointAtArc(line, arc, total * double(k) / double(n - 1));
  const std::size_t w = total > 0 ? std::size_t(std::round(half / (total / double(n - 1)))) : 0;
  std::vector<Eigen::Vector3d> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t h = std::min({w, k, n - 1 - k});
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t j = k - h; j <= k + h; ++j) sum += even[j];
    out[k] = sum / double(2 * h + 1);
  }
  return out;
}

}  // namespace twin::internal
