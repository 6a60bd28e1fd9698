// Sec. 6.2 of harness-reconstruction-from-tls: OBB tree of the Reeb nodes, SAT adjacency, endpoint
// boxes; see obb_box_adjacency.h.
#include "reconstruction/obb_box_adjacency.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace twin {

namespace {

// Half the box's extent projected on the (not necessarily unit) axis.
double projectedRadius(const OrientedBox& box, const Eigen::Vector3d& axis) {
  double r = 0.0;
  for (int k = 0; k < 3; ++k) r += box.half_extents[k] * std::abs(axis.dot(box.axes.col(k)));
  return r;
}

// The box with the given axes enclosing the points (plus margin).
OrientedBox enclose(const Eigen::Matrix3d& axes, const std::vector<Eigen::Vector3d>& points, double margin) {
  OrientedBox box;
  box.axes = axes;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  box.centre = axes * (0.5 * (lo + hi));
  box.half_extents = (0.5 * (hi - lo)).array() + margin;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  box.mean = mean / double(std::max<std::size_t>(1, points.size()));
  return box;
}

}  // namespace

bool boxesOverlapSat(const OrientedBox& a, const OrientedBox& b) {
  const Eigen::Vector3d t = b.centre - a.centre;
  auto separates = [&](const Eigen::Vector3d& axis) {
    return std::abs(t.dot(axis)) > projectedRadius(a, axis) + projectedRadius(b, axis);
  };
  // Face normals of both boxes (6 axes).
  for (int k = 0; k < 3; ++k) {
    if (separates(a.axes.col(k)) || separates(b.axes.col(k))) return false;
  }
  // Cross products of edge directions (9 axes); parallel edges give a zero axis, which separates
  // nothing (their case is covered by the face normals).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d axis = a.axes.col(i).cross(b.axes.col(j));
      if (axis.squaredNorm() < 1e-18) continue;
      if (separates(axis)) return false;
    }
  }
  return true;
}

ReebBoxes groupReebNodes(const ReebGraph& graph, const ReebBoxParams& params) {
  ReebBoxes out;
  const std::size_t n = graph.nodes.size();
  if (n == 0) return out;
  std::vector<Eigen::Vector3d> positions(n);
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) positions[i] = graph.nodes[i].position, all[i] = i;
  const ObbTree tree = buildObbTree(positions, all, params.obb);
  std::vector<std::size_t> box_of(n, 0);
  for (const OrientedBox& leaf : tree.leaves) {
    ReebBox rb;
    rb.nodes = leaf.point_indices;
    std::sort(rb.nodes.begin(), rb.nodes.end());
    // Orientation from the nodes' distribution; a box of one or two nodes takes its e1 from the
    // graph edges at its nodes instead (a single point has no distribution).
    Eigen::Matrix3d axes = leaf.axes;
    if (rb.nodes.size() < 3) {
      Eigen::Vector3d dir = Eigen::Vector3d::Zero();
      for (std::size_t v : rb.nodes) {
        for (std::size_t e : graph.nodes[v].edges) {
          const ReebEdge& edge = graph.edges[e];
          dir += graph.nodes[edge.b].position - graph.nodes[edge.a].position;
        }
      }
      if (rb.nodes.size() == 2) dir += positions[rb.nodes[1]] - positions[rb.nodes[0]];
      if (dir.norm() > 1e-12) {
        const Eigen::Vector3d e1 = dir.normalized();
        Eigen::Vector3d e2 = e1.unitOrthogonal();
        axes.col(0) = e1;
        axes.col(1) = e2;
        axes.col(2) = e1.cross(e2);
      }
    }
    // Enlarged to the nodes' sections and the edges leaving them (Sec. 6.2: "large enough to
    // enclose the segment edges associated with those nodes").
    std::vector<Eigen::Vector3d> enclosed;
    for (std::size_t v : rb.nodes) {
      const ReebNode& node = graph.nodes[v];
      enclosed.push_back(node.position);
      enclosed.insert(enclosed.end(), node.crossings.begin(), node.crossings.end());
      for (std::size_t w : graph.neighbours(v)) {
        enclosed.push_back(node.position + params.edge_reach * (graph.nodes[w].position - node.position));
      }
    }
    rb.box = enclose(axes, enclosed, params.margin_m);
    rb.box.point_indices = rb.nodes;
    rb.box.depth = leaf.depth;
    for (std::size_t v : rb.nodes) box_of[v] = out.boxes.size();
    out.boxes.push_back(std::move(rb));
  }
  // SAT adjacency, all pairs (a few tens of boxes per harness).
  for (std::size_t i = 0; i < out.boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < out.boxes.size(); ++j) {
      ++out.sat_tests;
      if (boxesOverlapSat(out.boxes[i].box, out.boxes[j].box)) {
        out.boxes[i].adjacent.push_back(j);
        out.boxes[j].adjacent.push_back(i);
      }
    }
  }
  // Endpoint boxes: neighbours on one side only.
  const double cone = std::cos(params.one_side_deg * M_PI / 180.0);
  for (std::size_t i = 0; i < out.boxes.size(); ++i) {
    ReebBox& rb = out.boxes[i];
    if (rb.adjacent.empty()) continue;  // an isolated box: noise, or a harness of one box
    std::vector<Eigen::Vector3d> dirs;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t j : rb.adjacent) {
      const Eigen::Vector3d d = out.boxes[j].box.mean - rb.box.mean;
      if (d.norm() < 1e-12) continue;
      dirs.push_back(d.normalized());
      mean += dirs.back();
    }
    if (dirs.empty() || mean.norm() < 1e-9) continue;
    mean.normalize();
    rb.endpoint = std::all_of(dirs.begin(), dirs.end(), [&](const Eigen::Vector3d& d) { return d.dot(mean) >= cone; });
  }
  // One endpoint per endpoint box: the node farthest along the graph from the nodes outside the
  // box (multi-source Dijkstra over edge lengths); unreachable everywhere -> farthest in space
  // from the neighbouring boxes.
  std::vector<std::vector<std::pair<std::size_t, double>>> adj(n);
  for (const ReebEdge& e : graph.edges) {
    adj[e.a].emplace_back(e.b, e.length_m);
    adj[e.b].emplace_back(e.a, e.length_m);
  }
  for (std::size_t i = 0; i < out.boxes.size(); ++i) {
    ReebBox& rb = out.boxes[i];
    if (!rb.endpoint) continue;
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (std::size_t v = 0; v < n; ++v) {
      if (box_of[v] != i) dist[v] = 0.0, queue.emplace(0.0, v);
    }
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      for (const auto& [w, len] : adj[v]) {
        if (d + len < dist[w]) dist[w] = d + len, queue.emplace(dist[w], w);
      }
    }
    std::size_t best = rb.nodes.front();
    double best_d = -1.0;
    for (std::size_t v : rb.nodes) {
      if (std::isfinite(dist[v]) && dist[v] > best_d) best_d = dist[v], best = v;
    }
    if (best_d < 0.0) {
      Eigen::Vector3d towards = Eigen::Vector3d::Zero();
      for (std::size_t j : rb.adjacent) towards += out.boxes[j].box.mean;
      towards /= double(rb.adjacent.size());
      for (std::size_t v : rb.nodes) {
        const double d = (positions[v] - towards).norm();
        if (d > best_d) best_d = d, best = v;
      }
    }
    rb.endpoint_node = best;
    out.endpoints.push_back(best);
  }
  return out;
}

}  // namespace twin
