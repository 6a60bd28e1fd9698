// Algorithm 2 of harness-reconstruction-from-tls (Sec. 6.1); see reeb_graph.h.
#include "reconstruction/reeb_graph.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace twin {

namespace {

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t(0)); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  // The smaller root wins, so labels do not depend on the order of unions.
  void unite(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a; else parent[a] = b;
  }
};

using Adjacency = std::vector<std::vector<std::pair<std::uint32_t, double>>>;

Adjacency adjacencyOf(const Wireframe& w) {
  Adjacency adj(w.vertices.size());
  for (const auto& e : w.edges) {
    const double len = (w.vertices[e[0]] - w.vertices[e[1]]).norm();
    adj[e[0]].emplace_back(e[1], len);
    adj[e[1]].emplace_back(e[0], len);
  }
  return adj;
}

// Dijkstra from `source` over the wireframe (edge lengths); unreachable = +inf.
std::vector<double> dijkstra(const Adjacency& adj, std::uint32_t source) {
  std::vector<double> dist(adj.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[source] = 0.0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : adj[v]) {
      if (d + len < dist[w]) {
        dist[w] = d + len;
        queue.emplace(dist[w], w);
      }
    }
  }
  return dist;
}

}  // namespace

std::vector<std::size_t> ReebGraph::neighbours(std::size_t i) const {
  std::vector<std::size_t> out = nodes[i].below;
  out.insert(out.end(), nodes[i].above.begin(), nodes[i].above.end());
  return out;
}

std::vector<int> ReebGraph::components(int* count) const {
  std::vector<int> label(nodes.size(), -1);
  int next = 0;
  for (std::size_t s = 0; s < nodes.size(); ++s) {
    if (label[s] >= 0) continue;
    std::vector<std::size_t> stack{s};
    label[s] = next;
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      for (std::size_t w : neighbours(v)) {
        if (label[w] < 0) label[w] = next, stack.push_back(w);
      }
    }
    ++next;
  }
  if (count) *count = next;
  return label;
}

std::vector<double> reebLevelFunction(const Wireframe& wireframe, ReebLevelFunction function,
                                      Eigen::Vector3d* pca_axis, std::size_t* components) {
  const std::size_t n = wireframe.vertices.size();
  std::vector<double> f(n, 0.0);
  if (n == 0) return f;
  if (function == ReebLevelFunction::kPcaPlanes) {
    // Algorithm 2 line 3: the first principal component of the points.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : wireframe.vertices) mean += p;
    mean /= double(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : wireframe.vertices) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
    Eigen::Vector3d axis = solver.eigenvectors().col(2);
    Eigen::Index big = 0;
    axis.cwiseAbs().maxCoeff(&big);
    if (axis[big] < 0.0) axis = -axis;  // sign fixed: independent of the solver
    for (std::size_t i = 0; i < n; ++i) f[i] = (wireframe.vertices[i] - mean).dot(axis);
    if (pca_axis) *pca_axis = axis;
    if (components) *components = 1;
    return f;
  }
  // Geodesic distance from an end of each wireframe component: the farthest vertex from the
  // component's first vertex is an end of a tree-like shape (double sweep).
  const Adjacency adj = adjacencyOf(wireframe);
  std::vector<bool> done(n, false);
  std::size_t count = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (done[s]) continue;
    ++count;
    const std::vector<double> first = dijkstra(adj, std::uint32_t(s));
    std::uint32_t far = std::uint32_t(s);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(first[i]) && first[i] > first[far]) far = std::uint32_t(i);
    }
    const std::vector<double> dist = dijkstra(adj, far);
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(dist[i])) continue;
      f[i] = dist[i];
      done[i] = true;
    }
  }
  if (components) *components = count;
  return f;
}

ReebGraph buildReebGraph(const Wireframe& wireframe, const ReebGraphParams& params) {
  if (!(params.step_m > 0.0) || !std::isfinite(params.step_m)) {
    throw std::invalid_argument("buildReebGraph: step_m must be > 0");
  }
  ReebGraph graph;
  graph.function = params.function;
  const std::size_t n = wireframe.vertices.size();
  if (n == 0) return graph;
  const std::vector<double> f =
      reebLevelFunction(wireframe, params.function, &graph.pca_axis, &graph.wireframe_components);
  const double f0 = *std::min_element(f.begin(), f.end());
  // Step 1: cutting levels c_k = f0 + k d_step; vertex band b = floor((f - f0) / d_step), so level k
  // lies between bands k - 1 and k.
  std::vector<int> band(n);
  int max_band = 0;
  for (std::size_t i = 0; i < n; ++i) {
    band[i] = int(std::floor((f[i] - f0) / params.step_m));
    max_band = std::max(max_band, band[i]);
  }
  graph.levels = max_band;
  // Segments between consecutive levels (Fig. 10e-f): vertices of one band joined by its edges.
  UnionFind segments(n);
  std::vector<std::vector<std::uint32_t>> vertex_neighbours(n);
  for (const auto& e : wireframe.edges) {
    vertex_neighbours[e[0]].push_back(e[1]);
    vertex_neighbours[e[1]].push_back(e[0]);
    if (band[e[0]] == band[e[1]]) segments.unite(e[0], e[1]);
  }
  // Step 2: crossings per level, one entry per (edge, level).
  struct Crossing {
    std::size_t edge;
    std::uint32_t lo, hi;  // vertex below and above the level
    Eigen::Vector3d point;
  };
  std::vector<std::vector<Crossing>> per_level(std::size_t(max_band) + 1);
  for (std::size_t e = 0; e < wireframe.edges.size(); ++e) {
    std::uint32_t lo = wireframe.edges[e][0], hi = wireframe.edges[e][1];
    if (band[lo] == band[hi]) continue;
    if (band[lo] > band[hi]) std::swap(lo, hi);
    const double df = f[hi] - f[lo];
    for (int k = band[lo] + 1; k <= band[hi]; ++k) {
      const double t = df > 0.0 ? std::clamp((f0 + k * params.step_m - f[lo]) / df, 0.0, 1.0) : 0.5;
      per_level[std::size_t(k)].push_back(
          {e, lo, hi, wireframe.vertices[lo] + t * (wireframe.vertices[hi] - wireframe.vertices[lo])});
    }
  }
  // Components of each level through shared vertices and 2-neighbour connectivity (Fig. 10c-d).
  std::vector<std::vector<std::size_t>> node_of_crossing(per_level.size());
  for (std::size_t k = 1; k < per_level.size(); ++k) {
    const auto& cs = per_level[k];
    node_of_crossing[k].assign(cs.size(), std::size_t(-1));
    if (cs.empty()) continue;
    std::unordered_map<std::uint32_t, std::size_t> first_at;  // vertex -> a crossing touching it
    UnionFind uf(cs.size());
    for (std::size_t c = 0; c < cs.size(); ++c) {
      for (std::uint32_t v : {cs[c].lo, cs[c].hi}) {
        auto [it, inserted] = first_at.emplace(v, c);
        if (!inserted) uf.unite(it->second, c);
      }
    }
    for (std::size_t c = 0; c < cs.size(); ++c) {
      for (std::uint32_t v : {cs[c].lo, cs[c].hi}) {
        for (std::uint32_t w : vertex_neighbours[v]) {
          auto it = first_at.find(w);
          if (it != first_at.end()) uf.unite(it->second, c);
        }
      }
    }
    // One node per component, ordered by its first crossing (edges are sorted: deterministic).
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t c = 0; c < cs.size(); ++c) groups[uf.find(c)].push_back(c);
    for (const auto& [root, members] : groups) {
      if (members.size() < params.min_crossings) {
        ++graph.dropped_components;
        continue;
      }
      ReebNode node;
      node.level = int(k);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t c : members) {
        node.crossings.push_back(cs[c].point);
        sum += cs[c].point;
        node_of_crossing[k][c] = graph.nodes.size();
      }
      node.position = sum / double(members.size());
      graph.nodes.push_back(std::move(node));
    }
  }
  // Step 3: nodes of consecutive levels sharing a segment, or one edge crossing both levels.
  std::set<std::pair<std::size_t, std::size_t>> links;
  for (std::size_t k = 1; k + 1 < per_level.size(); ++k) {
    std::map<std::size_t, std::vector<std::size_t>> from_below;  // segment of band k -> nodes on level k
    std::map<std::size_t, std::size_t> edge_node;                 // edge -> node on level k
    for (std::size_t c = 0; c < per_level[k].size(); ++c) {
      const std::size_t node = node_of_crossing[k][c];
      if (node == std::size_t(-1)) continue;
      const Crossing& x = per_level[k][c];
      if (band[x.hi] == int(k)) from_below[segments.find(x.hi)].push_back(node);
      else edge_node[x.edge] = node;
    }
    for (std::size_t c = 0; c < per_level[k + 1].size(); ++c) {
      const std::size_t node = node_of_crossing[k + 1][c];
      if (node == std::size_t(-1)) continue;
      const Crossing& x = per_level[k + 1][c];
      if (band[x.lo] == int(k)) {
        auto it = from_below.find(segments.find(x.lo));
        if (it == from_below.end()) continue;
        for (std::size_t lower : it->second) links.emplace(lower, node);
      } else {
        auto it = edge_node.find(x.edge);
        if (it != edge_node.end()) links.emplace(it->second, node);
      }
    }
  }
  for (const auto& [a, b] : links) {
    ReebEdge edge{a, b, (graph.nodes[a].position - graph.nodes[b].position).norm()};
    graph.nodes[a].above.push_back(b);
    graph.nodes[b].below.push_back(a);
    graph.nodes[a].edges.push_back(graph.edges.size());
    graph.nodes[b].edges.push_back(graph.edges.size());
    graph.edges.push_back(edge);
  }
  return graph;
}

}  // namespace twin
