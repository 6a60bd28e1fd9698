#include "collision/mesh_point_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "collision/segment_distance.h"
#include "twin/core/closest_point.h"

namespace twin {
namespace {

constexpr std::int32_t kLeafSize = 8;

// Pushes the children `left` and left + 1 of an inner node with their bounds, the nearer last so
// that it is searched first (ties: the left child first).
void pushNearerLast(std::int32_t left, double bound_left, double bound_right, std::int32_t* stack, int& top) {
  const bool left_first = bound_left <= bound_right;
  stack[top++] = left_first ? left + 1 : left;
  stack[top++] = left_first ? left : left + 1;
}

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
    pushNearerLast(node.first, nodes_[std::size_t(node.first)].box.squaredExteriorDistance(p),
                   nodes_[std::size_t(node.first) + 1].box.squaredExteriorDistance(p), stack, top);
  }
  if (best_slot >= 0) {
    best.triangle = index_[std::size_t(best_slot)];
    best.distance = std::sqrt(best2);
  }
  return best;
}

MeshSegmentHit MeshPointDistance::closestToSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                   double upper_bound) const {
  MeshSegmentHit best;
  best.distance = upper_bound;
  if (nodes_.empty()) return best;
  Eigen::AlignedBox3d seg_box(p0);
  seg_box.extend(p1);
  const Eigen::Vector3d mid = 0.5 * (p0 + p1);
  const double half = 0.5 * (p1 - p0).norm();
  // A lower bound of the segment's distance to a box, squared.
  auto bound2 = [&](const Eigen::AlignedBox3d& box) {
    const double via_mid = std::max(0.0, std::sqrt(box.squaredExteriorDistance(mid)) - half);
    return std::max(box.squaredExteriorDistance(seg_box), via_mid * via_mid);
  };
  double best_d = upper_bound;
  std::int32_t best_slot = -1;
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[std::size_t(stack[--top])];
    if (bound2(node.box) > best_d * best_d) continue;
    if (node.count > 0) {
      for (std::int32_t k = node.first; k < node.first + node.count; ++k) {
        const SegmentClosest s = segmentTriangleClosest(p0, p1, a_[std::size_t(k)], b_[std::size_t(k)], c_[std::size_t(k)]);
        if (s.distance > best_d) continue;
        if (s.distance == best_d && best_slot >= 0 && index_[std::size_t(k)] > index_[std::size_t(best_slot)]) continue;
        best_d = s.distance;
        best_slot = k;
        best.on_segment = s.on_first;
        best.on_mesh = s.on_second;
      }
      continue;
    }
    pushNearerLast(node.first, bound2(nodes_[std::size_t(node.first)].box), bound2(nodes_[std::size_t(node.first) + 1].box),
                   stack, top);
  }
  if (best_slot >= 0) {
    best.triangle = index_[std::size_t(best_slot)];
    best.distance = best_d;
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

int MeshPointDistance::rayCrossings(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
  if (nodes_.empty()) return 0;
  const Eigen::Vector3d inv = d.cwiseInverse();
  // Slab test: does the ray meet the box at some s >= 0?
  auto meets = [&](const Eigen::AlignedBox3d& box) {
    double lo = 0.0, hi = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        if (p[a] < box.min()[a] || p[a] > box.max()[a]) return false;
        continue;
      }
      double t0 = (box.min()[a] - p[a]) * inv[a], t1 = (box.max()[a] - p[a]) * inv[a];
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
      if (lo > hi) return false;
    }
    return true;
  };
  int count = 0;
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[std::size_t(stack[--top])];
    if (!meets(node.box)) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
      continue;
    }
    for (std::int32_t k = node.first; k < node.first + node.count; ++k) {
      // Moller-Trumbore: p + s d = a + u (b - a) + v (c - a), with s > 0 inside the triangle.
      const Eigen::Vector3d& a = a_[std::size_t(k)];
      const Eigen::Vector3d e1 = b_[std::size_t(k)] - a, e2 = c_[std::size_t(k)] - a;
      const Eigen::Vector3d h = d.cross(e2);
      const double det = e1.dot(h);
      if (det == 0.0) continue;
      const Eigen::Vector3d w = p - a;
      const double u = w.dot(h) / det;
      if (u < 0.0 || u > 1.0) continue;
      const Eigen::Vector3d q = w.cross(e1);
      const double v = d.dot(q) / det;
      if (v < 0.0 || u + v > 1.0) continue;
      if (e2.dot(q) / det <= 0.0) continue;
      // det = e1 . (d x e2) = -d . (e1 x e2): negative where the ray leaves through the front.
      count += det < 0.0 ? 1 : -1;
    }
  }
  return count;
}

bool MeshPointDistance::inside(const Eigen::Vector3d& p) const {
  // Three directions off the axes and off each other, so that no grid-aligned edge lies on them.
  static const Eigen::Vector3d kRays[3] = {Eigen::Vector3d(0.5377, 0.8193, 0.1987).normalized(),
                                           Eigen::Vector3d(-0.7071, 0.2843, -0.6476).normalized(),
                                           Eigen::Vector3d(0.1372, -0.6634, 0.7355).normalized()};
  const int c0 = rayCrossings(p, kRays[0]);
  if (rayCrossings(p, kRays[1]) == c0 && rayCrossings(p, kRays[2]) == c0) return c0 >= 1;
  return windingNumber(p) > 0.5;
}

}  // namespace twin
