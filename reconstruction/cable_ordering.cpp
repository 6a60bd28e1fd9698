#include "reconstruction/cable_ordering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

#include "reconstruction/internal/polyline_tools.h"

namespace twin {
namespace {

struct Node {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::size_t members = 0;
};

// Voxel centroids; node_of[i] is the node of point i.
std::vector<Node> voxelNodes(const std::vector<Eigen::Vector3d>& points, double voxel, std::vector<std::size_t>& node_of) {
  std::map<std::array<std::int64_t, 3>, std::size_t> index;
  std::vector<Node> nodes;
  node_of.assign(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::array<std::int64_t, 3> key = {std::int64_t(std::floor(points[i].x() / voxel)),
                                             std::int64_t(std::floor(points[i].y() / voxel)),
                                             std::int64_t(std::floor(points[i].z() / voxel))};
    auto [it, inserted] = index.emplace(key, nodes.size());
    if (inserted) nodes.emplace_back();
    nodes[it->second].position += points[i];
    ++nodes[it->second].members;
    node_of[i] = it->second;
  }
  for (Node& n : nodes) n.position /= double(n.members);
  return nodes;
}

// Prim's algorithm on the complete Euclidean graph: parent[i] of every node but the root (0).
std::vector<std::size_t> euclideanMst(const std::vector<Node>& nodes, std::vector<double>& edge_length) {
  const std::size_t n = nodes.size();
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(n, 0);
  std::vector<char> in_tree(n, 0);
  edge_length.assign(n, 0.0);
  best[0] = 0.0;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t u = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in_tree[i] && (u == n || best[i] < best[u])) u = i;
    }
    in_tree[u] = 1;
    edge_length[u] = best[u];
    for (std::size_t v = 0; v < n; ++v) {
      if (in_tree[v]) continue;
      const double d = (nodes[u].position - nodes[v].position).norm();
      if (d < best[v]) {
        best[v] = d;
        parent[v] = u;
      }
    }
  }
  return parent;
}

// Distances from `start` over the tree edges (adjacency lists); `from` gives the path back.
std::vector<double> treeDistances(const std::vector<std::vector<std::pair<std::size_t, double>>>& adj,
                                  std::size_t start, std::vector<std::size_t>& from) {
  std::vector<double> dist(adj.size(), -1.0);
  from.assign(adj.size(), adj.size());
  std::vector<std::size_t> stack = {start};
  dist[start] = 0.0;
  while (!stack.empty()) {
    const std::size_t u = stack.back();
    stack.pop_back();
    for (const auto& [v, w] : adj[u]) {
      if (dist[v] >= 0) continue;
      dist[v] = dist[u] + w;
      from[v] = u;
      stack.push_back(v);
    }
  }
  return dist;
}

std::size_t farthest(const std::vector<double>& dist) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < dist.size(); ++i) {
    if (dist[i] > dist[best]) best = i;
  }
  return best;
}

// The tree path zigzags across the cable's width, so at a wide end its longest path may run out to
// the tip and hook back along the other flank. Within the first and last 30 mm, the path is cut
// where it stands farthest from its other end.
std::vector<Eigen::Vector3d> trimHooks(const std::vector<Eigen::Vector3d>& line) {
  constexpr double kWindow = 0.03;
  if (line.size() < 3) return line;
  const std::vector<double> arc = internal::arcLengths(line);
  std::size_t first = 0, last = line.size() - 1;
  double best = -1.0;
  for (std::size_t i = 0; i < line.size() && arc[i] <= kWindow; ++i) {
    const double d = (line[i] - line.back()).norm();
    if (d > best) {
      best = d;
      first = i;
    }
  }
  best = -1.0;
  for (std::size_t i = line.size(); i-- > first;) {
    if (arc.back() - arc[i] > kWindow) break;
    const double d = (line[i] - line[first]).norm();
    if (d > best) {
      best = d;
      last = i;
    }
  }
  if (last <= first) return line;
  return std::vector<Eigen::Vector3d>(line.begin() + std::ptrdiff_t(first), line.begin() + std::ptrdiff_t(last) + 1);
}

// Straight on past both ends, so that the points at a cable's tip project beyond the path's last
// node (which is inside the tip) and the ordering knows how far the cable reaches.
std::vector<Eigen::Vector3d> extendEnds(std::vector<Eigen::Vector3d> line, double length) {
  if (line.size() < 2 || !(length > 0)) return line;
  auto direction = [&](std::size_t from, std::size_t towards) {
    const Eigen::Vector3d d = line[from] - line[towards];
    return d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
  };
  const std::size_t k = std::min<std::size_t>(3, line.size() - 1);
  const Eigen::Vector3d start = line.front() + length * direction(0, k);
  const Eigen::Vector3d end = line.back() + length * direction(line.size() - 1, line.size() - 1 - k);
  line.insert(line.begin(), start);
  line.push_back(end);
  return line;
}

}  // namespace

PolylineProjection projectOntoPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line,
                                       const std::vector<double>& arc) {
  PolylineProjection best;
  best.distance = std::numeric_limits<double>::infinity();
  if (line.size() == 1) return {0.0, (p - line[0]).norm(), 0};
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector3d ab = line[i + 1] - line[i];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - line[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (line[i] + t * ab - p).norm();
    if (d < best.distance) best = {arc[i] + t * (arc[i + 1] - arc[i]), d, i};
  }
  return best;
}

CableOrdering orderCablePoints(const std::vector<Eigen::Vector3d>& points, const CableOrderingParams& params) {
  if (points.size() < 2) throw std::invalid_argument("orderCablePoints: fewer than 2 points");
  if (!(params.node_voxel_m > 0 && params.max_gap_m > 0 && params.smoothing_m >= 0 && params.max_nodes >= 2)) {
    throw std::invalid_argument("orderCablePoints: non-positive parameter");
  }
  CableOrdering out;
  std::vector<std::size_t> node_of;
  double voxel = params.node_voxel_m;
  std::vector<Node> nodes = voxelNodes(points, voxel, node_of);
  while (nodes.size() > params.max_nodes) {
    voxel *= 1.5;
    nodes = voxelNodes(points, voxel, node_of);
  }
  out.nodes = nodes.size();

  // Spanning tree, cut where it jumps farther than any hidden stretch of a cable can be.
  std::vector<double> edge;
  const std::vector<std::size_t> parent = euclideanMst(nodes, edge);
  std::vector<std::vector<std::pair<std::size_t, double>>> adj(nodes.size());
  for (std::size_t v = 1; v < nodes.size(); ++v) {
    if (edge[v] > params.max_gap_m) continue;
    adj[v].emplace_back(parent[v], edge[v]);
    adj[parent[v]].emplace_back(v, edge[v]);
  }
  // The part holding the most points is the cable.
  std::vector<int> part(nodes.size(), -1);
  std::vector<std::size_t> part_points;
  for (std::size_t s = 0; s < nodes.size(); ++s) {
    if (part[s] >= 0) continue;
    const int id = int(part_points.size());
    part_points.push_back(0);
    std::vector<std::size_t> stack = {s};
    part[s] = id;
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      part_points[std::size_t(id)] += nodes[u].members;
      for (const auto& [v, w] : adj[u]) {
        if (part[v] < 0) {
          part[v] = id;
          stack.push_back(v);
        }
      }
    }
  }
  const int cable = int(std::max_element(part_points.begin(), part_points.end()) - part_points.begin());
  std::size_t seed = 0;
  while (part[seed] != cable) ++seed;

  // Its two ends: the diameter of the tree (farthest from anything, then farthest from that).
  std::vector<std::size_t> from;
  const std::size_t a = farthest(treeDistances(adj, seed, from));
  const std::vector<double> da = treeDistances(adj, a, from);
  const std::size_t b = farthest(da);
  std::vector<Eigen::Vector3d> path;
  for (std::size_t v = b; v != a; v = from[v]) path.push_back(nodes[v].position);
  path.push_back(nodes[a].position);
  std::reverse(path.begin(), path.end());
  if (path.size() < 2) path.push_back(path.front() + Eigen::Vector3d(1e-6, 0, 0));

  out.backbone = extendEnds(trimHooks(internal::smoothPolyline(path, 0.001, params.smoothing_m)), params.end_extension_m);
  out.backbone_arc = internal::arcLengths(out.backbone);
  out.length_m = out.backbone_arc.back();
  out.point_arc.assign(points.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (part[node_of[i]] != cable) {
      ++out.dropped_points;
      continue;
    }
    const PolylineProjection proj = projectOntoPolyline(points[i], out.backbone, out.backbone_arc);
    if (proj.distance > params.max_offset_m) {
      ++out.dropped_points;
      continue;
    }
    out.point_arc[i] = proj.arc;
    out.order.push_back(i);
  }
  std::stable_sort(out.order.begin(), out.order.end(),
                   [&](std::size_t x, std::size_t y) { return out.point_arc[x] < out.point_arc[y]; });
  for (std::size_t k = 1; k < out.order.size(); ++k) {
    const double s0 = out.point_arc[out.order[k - 1]], s1 = out.point_arc[out.order[k]];
    if (s1 - s0 > params.gap_report_m) out.gaps.push_back({s0, s1});
  }
  return out;
}

}  // namespace twin
