// Wireframes of harness points for cutting (harness-reconstruction-from-tls Sec. 5.2): a TLS scan
// from one station lies on a grid of azimuth x elevation, so joining grid neighbours gives a
// surface-like wireframe whose edges a cutting plane crosses even where the points are sparse.
// Neighbours across a depth discontinuity (the harness passing in front of itself) are not
// joined. Clouds without a grid get a k-nearest-neighbour wireframe instead.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin {

struct Wireframe {
  std::vector<Eigen::Vector3d> vertices;           // the harness points, in the order given
  std::vector<std::array<std::uint32_t, 2>> edges;  // vertex pairs, first < second, sorted
  bool from_grid = false;
  double median_edge_m = 0.0;
  std::size_t cut_edges = 0;  // grid neighbours not joined (depth discontinuities)
};

struct WireframeParams {
  // Grid: neighbours (right, up and the two diagonals) are joined unless the edge is longer than
  // max(depth_jump_factor x the median grid edge, min_jump_m) or the ranges differ by more than
  // max_range_jump_m: a depth jump makes an edge long compared to the angular spacing.
  double depth_jump_factor = 8.0;
  double min_jump_m = 0.01;
  double max_range_jump_m = 0.03;
  // k-NN: each point joined to its k nearest, up to knn_max_factor x the median nearest distance.
  int knn = 8;
  double knn_max_factor = 3.0;
};

// The scan-grid wireframe of cloud's points `indices` (vertex k = cloud point indices[k]).
// Points without grid indices join nothing. Needs cloud.scans for the ranges.
Wireframe gridWireframe(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                        const WireframeParams& params = {});

// The k-nearest-neighbour wireframe of the points.
Wireframe knnWireframe(const std::vector<Eigen::Vector3d>& points, const WireframeParams& params = {});

// The grid wireframe when the cloud has grid indices and it joins most points, else the k-NN one.
Wireframe harnessWireframe(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                           const WireframeParams& params = {});

}  // namespace twin
