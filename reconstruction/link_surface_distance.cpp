#include "reconstruction/link_surface_distance.h"

#include <algorithm>
#include <cmath>

#include "twin/core/closest_point.h"
#include "twin/core/error.h"

namespace twin {
namespace {
constexpr std::int32_t kLeafSize = 4;
constexpr int kMaxDepth = 64;  // median splits: depth ~ log2(n / kLeafSize)
}  // namespace

TriangleDistanceTree::TriangleDistanceTree(std::vector<Eigen::Vector3d> vertices,
                                           std::vector<Eigen::Vector3i> triangles,
                                           std::vector<std::int32_t> tags)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)), tags_(std::move(tags)) {
  if (tags_.empty()) tags_.assign(triangles_.size(), 0);
  if (tags_.size() != triangles_.size())
    throw InternalError("TriangleDistanceTree: one tag per triangle expected");
  const auto nv = std::int64_t(vertices_.size());
  for (const Eigen::Vector3i& t : triangles_)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw InternalError("TriangleDistanceTree: vertex index out of range");
  const auto nt = std::int32_t(triangles_.size());
  order_.resize(std::size_t(nt));
  centroids_.resize(std::size_t(nt));
  for (std::int32_t i = 0; i < nt; ++i) {
    order_[std::size_t(i)] = i;
    const Eigen::Vector3i& t = triangles_[std::size_t(i)];
    centroids_[std::size_t(i)] = (vertices_[std::size_t(t[0])] + vertices_[std::size_t(t[1])] +
                                  vertices_[std::size_t(t[2])]) /
                                 3.0;
  }
  if (nt == 0) return;
  nodes_.reserve(std::size_t(2 * nt / kLeafSize + 2));
  nodes_.emplace_back();
  build(0, 0, nt);
  centroids_.clear();
  centroids_.shrink_to_fit();
}

// Fills nodes_[node] for order_[first, first + count); children are appended as a pair so that
// right = left + 1.
void TriangleDistanceTree::build(std::int32_t node, std::int32_t first, std::int32_t count) {
  Eigen::AlignedBox3d box;
  Eigen::AlignedBox3d centroid_box;
  for (std::int32_t i = first; i < first + count; ++i) {
    const std::int32_t t = order_[std::size_t(i)];
    for (int k = 0; k < 3; ++k) box.extend(vertices_[std::size_t(triangles_[std::size_t(t)][k])]);
    centroid_box.extend(centroids_[std::size_t(t)]);
  }
  nodes_[std::size_t(node)].box = box;
  if (count <= kLeafSize) {
    nodes_[std::size_t(node)].first = first;
    nodes_[std::size_t(node)].count = count;
    return;
  }
  int axis = 0;
  centroid_box.sizes().maxCoeff(&axis);
  const std::int32_t half = count / 2;
  // Median split; ties broken by triangle index, so the tree is the same on every library.
  std::nth_element(order_.begin() + first, order_.begin() + first + half,
                   order_.begin() + first + count, [&](std::int32_t a, std::int32_t b) {
                     const double ca = centroids_[std::size_t(a)][axis];
                     const double cb = centroids_[std::size_t(b)][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  const auto left = std::int32_t(nodes_.size());
  nodes_[std::size_t(node)].first = left;
  nodes_[std::size_t(node)].count = 0;
  nodes_.emplace_back();
  nodes_.emplace_back();
  build(left, first, half);
  build(left + 1, first + half, count - half);
}

double TriangleDistanceTree::distanceToTriangle(std::int32_t triangle, const Eigen::Vector3d& p) const {
  const Eigen::Vector3i& tri = triangles_.at(std::size_t(triangle));
  return (closestPointOnTriangle(p, vertices_[std::size_t(tri[0])], vertices_[std::size_t(tri[1])],
                                 vertices_[std::size_t(tri[2])]) - p).norm();
}

SurfaceNearest TriangleDistanceTree::nearest(const Eigen::Vector3d& p, double max_distance,
                                             std::int32_t only_tag) const {
  SurfaceNearest best;
  if (nodes_.empty() || !(max_distance >= 0.0)) return best;
  // Squared bound; a triangle at exactly max_distance is still found (<=).
  double bound2 = std::isfinite(max_distance) ? max_distance * max_distance
                                              : std::numeric_limits<double>::infinity();
  double best2 = std::numeric_limits<double>::infinity();
  if (nodes_[0].box.squaredExteriorDistance(p) > bound2) return best;

  struct Entry {
    std::int32_t node;
    double d2;
  };
  Entry stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = {0, 0.0};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > bound2) continue;
    const Node& n = nodes_[std::size_t(e.node)];
    if (n.count > 0) {
      for (std::int32_t i = n.first; i < n.first + n.count; ++i) {
        const std::int32_t t = order_[std::size_t(i)];
        if (only_tag >= 0 && tags_[std::size_t(t)] != only_tag) continue;
        const Eigen::Vector3i& tri = triangles_[std::size_t(t)];
        const Eigen::Vector3d c =
            closestPointOnTriangle(p, vertices_[std::size_t(tri[0])],
                                   vertices_[std::size_t(tri[1])], vertices_[std::size_t(tri[2])]);
        const double d2 = (c - p).squaredNorm();
        // Strictly smaller, or equal with a lower triangle index: the same triangle as a brute
        // force scan in index order, whatever the traversal.
        if (d2 <= bound2 && (d2 < best2 || (d2 == best2 && t < best.triangle))) {
          best2 = d2;
          bound2 = d2;
          best.triangle = t;
          best.point = c;
        }
      }
      continue;
    }
    const std::int32_t a = n.first;
    const std::int32_t b = n.first + 1;
    const double da = nodes_[std::size_t(a)].box.squaredExteriorDistance(p);
    const double db = nodes_[std::size_t(b)].box.squaredExteriorDistance(p);
    // Push the farther child first so the nearer one is searched first and tightens the bound.
    if (da <= db) {
      if (db <= bound2) stack[top++] = {b, db};
      if (da <= bound2) stack[top++] = {a, da};
    } else {
      if (da <= bound2) stack[top++] = {a, da};
      if (db <= bound2) stack[top++] = {b, db};
    }
  }
  if (best.triangle >= 0) {
    best.distance = std::sqrt(best2);
    best.tag = tags_[std::size_t(best.triangle)];
  }
  return best;
}

}  // namespace twin
