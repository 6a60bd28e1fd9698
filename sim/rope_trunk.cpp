#include "sim/rope_trunk.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace twin::sim {
namespace {

double polylineLength(const std::vector<Eigen::Vector3d>& p) {
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) len += (p[i] - p[i - 1]).norm();
  return len;
}

struct Edge {
  std::size_t u = 0, v = 0, branch = 0;
  double length = 0.0, radius = 0.0;  // median radius
};

double medianRadius(const std::vector<double>& r) {
  if (r.empty()) return 0.0;
  std::vector<double> s = r;
  std::nth_element(s.begin(), s.begin() + long(s.size() / 2), s.end());
  return s[s.size() / 2];
}

}  // namespace

RopeTrunk ropeTrunk(const std::vector<TrunkBranch>& branches, const std::vector<Eigen::Vector3d>& clamp_points,
                    double join_tolerance_m, double thicker_fraction) {
  RopeTrunk out;
  std::vector<Eigen::Vector3d> vertex;
  auto vertexOf = [&vertex, join_tolerance_m](const Eigen::Vector3d& p) {
    for (std::size_t v = 0; v < vertex.size(); ++v)
      if ((vertex[v] - p).norm() <= join_tolerance_m) return v;
    vertex.push_back(p);
    return vertex.size() - 1;
  };
  std::vector<Edge> edges;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const std::vector<Eigen::Vector3d>& c = branches[b].centerline;
    if (c.size() < 2) continue;
    const std::size_t u = vertexOf(c.front());
    const std::size_t v = vertexOf(c.back());
    edges.push_back({u, v, b, polylineLength(c), medianRadius(branches[b].radius)});
  }
  if (vertex.empty()) return out;
  std::vector<std::size_t> at(clamp_points.size(), 0);
  for (std::size_t k = 0; k < clamp_points.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < vertex.size(); ++v) {
      const double d = (vertex[v] - clamp_points[k]).norm();
      if (d < best) {
        best = d;
        at[k] = v;
      }
    }
  }
  // Paths from each clamp's vertex: depth-first over the tree, remembering the arriving edge.
  struct Candidate {
    std::size_t a = 0, b = 0;
    double length = 0.0, thin = 0.0;  // thin: median radius of the thinnest branch on the path
    std::vector<std::pair<std::size_t, bool>> path;  // (edge, runs u -> v along the path)
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < clamp_points.size(); ++i) {
    std::vector<long> via(vertex.size(), -1);
    std::vector<double> dist(vertex.size(), -1.0), thin(vertex.size(), 0.0);
    std::vector<std::size_t> stack{at[i]};
    dist[at[i]] = 0.0;
    thin[at[i]] = std::numeric_limits<double>::infinity();
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      for (std::size_t e = 0; e < edges.size(); ++e) {
        if (edges[e].u != u && edges[e].v != u) continue;
        const std::size_t w = edges[e].u == u ? edges[e].v : edges[e].u;
        if (dist[w] >= 0.0) continue;  // a tree: each vertex is reached once (loops are cut)
        dist[w] = dist[u] + edges[e].length;
        thin[w] = std::min(thin[u], edges[e].radius);
        via[w] = static_cast<long>(e);
        stack.push_back(w);
      }
    }
    for (std::size_t j = i + 1; j < clamp_points.size(); ++j) {
      if (at[j] == at[i] || !(dist[at[j]] > 0.0)) continue;
      Candidate c{i, j, dist[at[j]], thin[at[j]], {}};
      for (std::size_t w = at[j]; w != at[i];) {
        const Edge& e = edges[static_cast<std::size_t>(via[w])];
        const bool forward = e.v == w;
        c.path.emplace_back(static_cast<std::size_t>(via[w]), forward);
        w = forward ? e.u : e.v;
      }
      std::reverse(c.path.begin(), c.path.end());
      candidates.push_back(std::move(c));
    }
  }
  double thickest = 0.0;
  for (const Candidate& c : candidates) thickest = std::max(thickest, c.thin);
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates)
    if (c.thin >= thicker_fraction * thickest && (!best || c.length > best->length)) best = &c;
  if (!best) return out;
  out.clamp_a = best->a;
  out.clamp_b = best->b;
  const std::vector<std::pair<std::size_t, bool>>& path = best->path;
  for (const std::pair<std::size_t, bool>& step : path) {
    const TrunkBranch& b = branches[edges[step.first].branch];
    std::vector<Eigen::Vector3d> c = b.centerline;
    std::vector<double> r = b.radius.size() == c.size() ? b.radius
                                                        : std::vector<double>(c.size(), b.radius.empty() ? 0.0 : b.radius[0]);
    std::vector<bool> guess = b.interpolated.size() == c.size() ? b.interpolated : std::vector<bool>(c.size(), false);
    if (!step.second) {
      std::reverse(c.begin(), c.end());
      std::reverse(r.begin(), r.end());
      std::reverse(guess.begin(), guess.end());
    }
    for (std::size_t k = out.centerline.empty() ? 0 : 1; k < c.size(); ++k) {  // the shared vertex once
      out.centerline.push_back(c[k]);
      out.radius.push_back(r[k]);
      out.interpolated.push_back(guess[k]);
    }
    out.branches.push_back(edges[step.first].branch);
  }
  out.length_m = polylineLength(out.centerline);
  out.found = true;
  return out;
}

}  // namespace twin::sim
