#include "collision/mesh_point_distance.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "twin/core/closest_point.h"

namespace twin {
namespace {

constexpr std::int32_t kLeafSize = 8;

}  // namespace

MeshPointDistance::MeshPointDistance(const Mesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  for (const auto& v : mesh.vertices) radius_ = std::max(radius_, v.norm());
  if (n == 0) return;
  std::vector<Eigen::Vector3d> centroid(n);
  std::vector<Eigen::AlignedBox3d> box(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(t[2])];
    centroid[i] = (a + b + c) / 3.0;
    box[i].extend(a);
    box[i].extend(b);
    box[i].extend(c);
  }
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Top-down median splits; a node's children are built right after it is given its range.
  nodes_.reserve(2 * (n / std::size_t(kLeafSize) + 1));
  nodes_.push_back({});
  struct Work {
    std::int32_t node, first, count;
  };
  std::vector<Work> stack = {{0, 0, std::int32_t(n)}};
  while (!stack.empty()) {
    const Work w = stack.back();
    stack.pop_back();
    Eigen::AlignedBox3d bounds, centres;
    for (std::int32_t k = w.first; k < w.first + w.count; ++k) {
      bounds.extend(box[std::size_t(order[std::size_t(k)])]);
      centres.extend(centroid[std::size_t(order[std::size_t(k)])]);
    }
    nodes_[std::size_t(w.node)].box = bounds;
    if (w.count <= kLeafSize) {
      nodes_[std::size_t(w.node)].first = w.first;
      nodes_[std::size_t(w.node)].count = w.count;
      continue;
    }
    int axis = 0;
    centres.sizes().maxCoeff(&axis);
    const std::int32_t half = w.count / 2;
    auto begin = order.begin() + w.first;
    // Ties broken by index so the tree does not depend on the sort's internals.
    std::nth_element(begin, begin + half, begin + w.count, [&](std::int32_t l, std::int32_t r) {
      const double cl = centroid[std::size_t(l)][axis], cr = centroid[std::size_t(r)][axis];
      return cl != cr ? cl < cr : l < r;
    });
    const auto left = std::int32_t(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[std::size_t(w.node)].first = left;
    nodes_[std::size_t(w.node)].count = 0;
    stack.push_back({left + 1, w.first + half, w.count - half});
    stack.push_back({left, w.first, half});
  }
  a_.reserve(n);
  b_.reserve(n);
  c_.reserve(n);
  index_.reserve(n);
  for (std::int32_t i : order) {
    const auto& t = mesh.triangles[std::size_t(i)];
    a_.push_back(mesh.vertices[std::size_t(t[0])]);
    b_.push_back(mesh.vertices[std::size_t(t[1])]);
    c_.push_back(mesh.vertices[std::size_t(t[2])]);
    index_.push_back(i);
  }
}

MeshPointHit MeshPointDistance::closest(const Eigen::Vector3d& p, double upper_bound) const {
  MeshPointHit best;
  best.distance = upper_bound;
  if (nodes_.empty()) return best;
  double best2 = std::isfinite(upper_bound) ? upper_bound * upper_bound : std::numeric_limits<double>::infinity();
  std::int32_t best_slot = -1;
  // Boxes at exactly best2 are still visited: a triangle there may tie with a lower index. Median
  // splits keep the depth at log2(n / 8) + 1, so the stack holds at most 33 nodes.
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[std::size_t(stack[--top])];
    if (node.box.squaredExteriorDistance(p) > best2) continue;
    if (node.count > 0) {
      for (std::int32_t k = node.first; k < node.first + node.count; ++k) {
        const Eigen::Vector3d q = closestPointOnTriangle(p, a_[std::size_t(k)], b_[std::size_t(k)], c_[std::size_t(k)]);
        const double d2 = (q - p).squaredNorm();
        if (d2 > best2) continue;
        if (d2 == best2 && best_slot >= 0 && index_[std::size_t(k)] > index_[std::size_t(best_slot)]) continue;
        best2 = d2;
        best_slot = k;
        best.point = q;
      }
      continue;
    }
    // The nearer child last, so it is searched first.
    const std::int32_t l = node.first, r = node.first + 1;
    const double dl = nodes_[std::size_t(l)].box.squaredExteriorDistance(p);
    const double dr = nodes_[std::size_t(r)].box.squaredExteriorDistance(p);
    if (dl <= dr) {
      stack[top++] = r;
      stack[top++] = l;
    } else {
      stack[top++] = l;
      stack[top++] = r;
    }
  }
  if (best_slot >= 0) {
    best.triangle = index_[std::size_t(best_slot)];
    best.distance = std::sqrt(best2);
  }
  return best;
}

double MeshPointDistance::windingNumber(const Eigen::Vector3d& p) const {
  // Solid angle of each triangle seen from p (Van Oosterom & Strackee 1983), summed over 4 pi.
  double total = 0.0;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const Eigen::Vector3d a = a_[i] - p, b = b_[i] - p, c = c_[i] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(det, den);
  }
  return total / (4.0 * M_PI);
}

}  // namespace twin
