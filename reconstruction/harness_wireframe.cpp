#include "reconstruction/harness_wireframe.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "reconstruction/neighbour_search.h"

namespace twin {

namespace {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

void finish(Wireframe& w) {
  std::sort(w.edges.begin(), w.edges.end());
  w.edges.erase(std::unique(w.edges.begin(), w.edges.end()), w.edges.end());
  std::vector<double> lengths;
  lengths.reserve(w.edges.size());
  for (const auto& e : w.edges) lengths.push_back((w.vertices[e[0]] - w.vertices[e[1]]).norm());
  w.median_edge_m = median(std::move(lengths));
}

std::array<std::uint32_t, 2> edge(std::uint32_t a, std::uint32_t b) {
  return a < b ? std::array<std::uint32_t, 2>{a, b} : std::array<std::uint32_t, 2>{b, a};
}

}  // namespace

Wireframe gridWireframe(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                        const WireframeParams& params) {
  Wireframe w;
  w.from_grid = true;
  w.vertices.reserve(indices.size());
  for (std::size_t i : indices) w.vertices.push_back(cloud.positions[i].cast<double>());
  if (!cloud.hasGridIndex()) return w;
  // (scan, row, col) -> vertex, for the selected points only: edges stay inside the harness.
  auto key = [](std::int64_t scan, std::int64_t row, std::int64_t col) {
    return (scan << 42) ^ ((row & 0x1fffff) << 21) ^ (col & 0x1fffff);
  };
  std::unordered_map<std::int64_t, std::uint32_t> cell;
  cell.reserve(indices.size() * 2);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::size_t i = indices[k];
    cell.emplace(key(cloud.scan_index[i], cloud.row[i], cloud.col[i]), std::uint32_t(k));
  }
  static constexpr int kOffsets[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
  std::vector<std::array<std::uint32_t, 2>> candidates;
  std::vector<double> straight;  // lengths of the right/up edges, for the median spacing
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::size_t i = indices[k];
    for (int o = 0; o < 4; ++o) {
      const auto it = cell.find(key(cloud.scan_index[i], cloud.row[i] + kOffsets[o][0], cloud.col[i] + kOffsets[o][1]));
      if (it == cell.end()) continue;
      candidates.push_back(edge(std::uint32_t(k), it->second));
      if (o < 2) straight.push_back((w.vertices[k] - w.vertices[it->second]).norm());
    }
  }
  const double max_length = std::max(params.depth_jump_factor * median(straight), params.min_jump_m);
  for (const auto& e : candidates) {
    const Eigen::Vector3d& a = w.vertices[e[0]];
    const Eigen::Vector3d& b = w.vertices[e[1]];
    const std::int32_t scan = cloud.scan_index[indices[e[0]]];
    bool keep = (a - b).norm() <= max_length;
    if (keep && scan >= 0 && std::size_t(scan) < cloud.scans.size()) {
      const Eigen::Vector3d origin = cloud.scans[std::size_t(scan)].T_world_scanner.translation();
      keep = std::abs((a - origin).norm() - (b - origin).norm()) <= params.max_range_jump_m;
    }
    if (keep) {
      w.edges.push_back(e);
    } else {
      ++w.cut_edges;
    }
  }
  finish(w);
  return w;
}

Wireframe knnWireframe(const std::vector<Eigen::Vector3d>& points, const WireframeParams& params) {
  Wireframe w;
  w.vertices = points;
  if (points.size() < 2) return w;
  std::vector<Eigen::Vector3f> fp;
  fp.reserve(points.size());
  for (const auto& p : points) fp.push_back(p.cast<float>());
  const NeighbourSearch search(std::move(fp));
  std::vector<Neighbour> found;
  std::vector<double> nearest;
  std::vector<std::vector<Neighbour>> all(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    search.knn(search.points()[i], std::size_t(params.knn) + 1, all[i]);
    if (all[i].size() > 1) nearest.push_back(std::sqrt(double(all[i][1].squared_distance)));
  }
  const double max_length = params.knn_max_factor * median(std::move(nearest));
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (const Neighbour& n : all[i]) {
      if (n.index == i) continue;
      if (std::sqrt(double(n.squared_distance)) > max_length) continue;
      w.edges.push_back(edge(std::uint32_t(i), n.index));
    }
  }
  finish(w);
  return w;
}

Wireframe harnessWireframe(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                           const WireframeParams& params) {
  if (cloud.hasGridIndex()) {
    Wireframe grid = gridWireframe(cloud, indices, params);
    // A grid wireframe has about two to four edges per point; far fewer means the grid indices do
    // not describe these points (a resampled cloud): fall back.
    if (grid.edges.size() >= indices.size()) return grid;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(indices.size());
  for (std::size_t i : indices) points.push_back(cloud.positions[i].cast<double>());
  return knnWireframe(points, params);
}

}  // namespace twin
