#include "reconstruction/cable_curve_metrics.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "reconstruction/internal/polyline_tools.h"
#include "reconstruction/neighbour_search.h"

namespace twin {
namespace {

double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Distance from each query to a densely sampled polyline: the nearest vertex, refined on the two
// segments that meet there.
std::vector<double> distancesToPolyline(const std::vector<Eigen::Vector3d>& queries,
                                        const std::vector<Eigen::Vector3d>& line) {
  std::vector<Eigen::Vector3f> vertices(line.size());
  for (std::size_t i = 0; i < line.size(); ++i) vertices[i] = line[i].cast<float>();
  const NeighbourSearch search(std::move(vertices));
  std::vector<double> out(queries.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 1024), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      Neighbour nb;
      search.nearest(queries[i].cast<float>(), nb);
      const std::size_t j = nb.index;
      double d = (line[j] - queries[i]).norm();
      if (j > 0) d = std::min(d, segmentDistance(queries[i], line[j - 1], line[j]));
      if (j + 1 < line.size()) d = std::min(d, segmentDistance(queries[i], line[j], line[j + 1]));
      out[i] = d;
    }
  });
  return out;
}

}  // namespace

double curveSmoothnessPerMm(const std::vector<Eigen::Vector3d>& samples, double step_m) {
  if (samples.size() < 2) return 0.0;
  const std::vector<double> arc = internal::arcLengths(samples);
  const double length = arc.back();
  const std::size_t n = std::size_t(std::floor(length / step_m)) + 1;
  if (n < 3) return 0.0;
  const double h = length / double(n - 1);
  std::vector<Eigen::Vector3d> even(n);
  for (std::size_t k = 0; k < n; ++k) even[k] = internal::pointAtArc(samples, arc, h * double(k));
  const double h_mm = h * 1e3;
  double sum = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Eigen::Vector3d second = (even[k + 1] - 2.0 * even[k] + even[k - 1]) * 1e3 / (h_mm * h_mm);  // 1/mm
    sum += second.cwiseAbs().sum() * h_mm;
  }
  return sum / (length * 1e3);
}

double curveLengthMm(const std::vector<Eigen::Vector3d>& samples) {
  double s = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) s += (samples[i] - samples[i - 1]).norm();
  return s * 1e3;
}

double chamferDistanceMm(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3d>& samples,
                         double radius_m) {
  if (points.empty() || samples.empty()) return 0.0;
  std::vector<Eigen::Vector3d> q(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) q[i] = points[i].cast<double>();
  const std::vector<double> d = distancesToPolyline(q, samples);
  double sum = 0.0;
  for (double v : d) sum += std::pow((v - radius_m) * 1e3, 2);
  return sum / double(d.size());
}

CurveTruthDistance curveTruthDistance(const std::vector<Eigen::Vector3d>& samples,
                                      const std::vector<Eigen::Vector3d>& truth) {
  CurveTruthDistance out;
  if (samples.empty() || truth.empty()) return out;
  const std::vector<double> d = distancesToPolyline(samples, truth);
  double sum = 0.0;
  for (double v : d) {
    sum += v;
    out.max_mm = std::max(out.max_mm, v * 1e3);
  }
  out.mean_mm = sum / double(d.size()) * 1e3;
  return out;
}

}  // namespace twin
