// Sec. 6.2 of harness-reconstruction-from-tls: shortest paths between endpoints merged into a
// branched centerline, then Sec. 5.2 per branch; see branched_centerline.h.
#include "reconstruction/branched_centerline.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <tuple>

#include "reconstruction/cross_sections.h"
#include "reconstruction/harness_centerline.h"
#include "reconstruction/radius_profile.h"
#include "reconstruction/ransac_circle.h"

namespace twin {

namespace {

using Graph = std::vector<std::vector<std::pair<std::size_t, double>>>;

void addEdge(Graph& g, std::size_t a, std::size_t b, double len) {
  g[a].emplace_back(b, len);
  g[b].emplace_back(a, len);
}

struct Dsu {
  std::vector<std::size_t> p;
  explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), std::size_t(0)); }
  std::size_t find(std::size_t i) {
    while (p[i] != i) i = p[i] = p[p[i]];
    return i;
  }
  bool unite(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    if (a < b) p[b] = a; else p[a] = b;
    return true;
  }
};

// Dijkstra predecessors from s (SIZE_MAX = none); ties broken by the lower vertex (deterministic).
std::vector<std::size_t> shortestPathTree(const Graph& g, std::size_t s, std::vector<double>& dist) {
  const std::size_t none = std::numeric_limits<std::size_t>::max();
  dist.assign(g.size(), std::numeric_limits<double>::infinity());
  std::vector<std::size_t> pred(g.size(), none);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[s] = 0.0;
  queue.emplace(0.0, s);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : g[v]) {
      if (d + len < dist[w]) dist[w] = d + len, pred[w] = v, queue.emplace(dist[w], w);
    }
  }
  return pred;
}

// Linear points in every gap longer than max_gap_m, and at least `at_least` points, so that the
// least-squares spline has data along every span (an empty span near a clamped end overshoots).
std::vector<Eigen::Vector3d> densify(const std::vector<Eigen::Vector3d>& line, std::size_t at_least, double max_gap_m) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) total += (line[i + 1] - line[i]).norm();
  const double gap = std::min(max_gap_m, total / double(std::max<std::size_t>(at_least, 2) - 1));
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const int per = std::max(1, int(std::ceil((line[i + 1] - line[i]).norm() / std::max(gap, 1e-9))));
    for (int k = 0; k < per; ++k) out.push_back(line[i] + (line[i + 1] - line[i]) * (double(k) / per));
  }
  out.push_back(line.back());
  return out;
}

// A clamped cubic through the points whose first and last control points are the key vertices.
// Gaps are filled only where asked (max_gap_m): the Reeb polylines' nodes are noisy and better
// averaged, the refined samples (circle centres) are not.
BSplineCurve splineBetween(const std::vector<Eigen::Vector3d>& line, double spacing, double smoothing,
                           double max_gap_m = 1e9) {
  BSplineCurve curve = smoothPolyline(densify(line, 8, max_gap_m), spacing, smoothing);
  std::vector<Eigen::Vector3d> control = curve.controlPoints();
  control.front() = line.front();
  control.back() = line.back();
  return BSplineCurve(curve.degree(), curve.knots(), std::move(control));
}

}  // namespace

std::size_t BranchedCenterline::endCount() const {
  return std::size_t(std::count(is_junction.begin(), is_junction.end(), false));
}
std::size_t BranchedCenterline::junctionCount() const {
  return std::size_t(std::count(is_junction.begin(), is_junction.end(), true));
}

BranchedCenterline mergeShortestPaths(const ReebGraph& graph, const std::vector<std::size_t>& endpoints_in,
                                      const std::vector<Eigen::Vector3d>& clamps,
                                      const BranchedCenterlineParams& params) {
  BranchedCenterline out;
  const std::size_t n = graph.nodes.size();
  if (n < 2) {
    out.failure = "Reeb graph has fewer than two nodes";
    return out;
  }
  std::vector<Eigen::Vector3d> pos(n + clamps.size());
  for (std::size_t i = 0; i < n; ++i) pos[i] = graph.nodes[i].position;
  for (std::size_t c = 0; c < clamps.size(); ++c) pos[n + c] = clamps[c];
  Graph g(pos.size());
  Dsu comp(n);
  for (const ReebEdge& e : graph.edges) addEdge(g, e.a, e.b, e.length_m), comp.unite(e.a, e.b);
  // Occlusion gaps: components joined by their closest node pair, nearest first (Kruskal).
  {
    std::map<std::pair<std::size_t, std::size_t>, std::tuple<double, std::size_t, std::size_t>> closest;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const std::size_t ci = comp.find(i), cj = comp.find(j);
        if (ci == cj) continue;
        const double d = (pos[i] - pos[j]).norm();
        if (d > params.max_gap_m) continue;
        auto key = std::minmax(ci, cj);
        auto it = closest.find(key);
        if (it == closest.end() || d < std::get<0>(it->second)) closest[key] = {d, i, j};
      }
    }
    std::vector<std::tuple<double, std::size_t, std::size_t>> bridges;
    for (const auto& [key, value] : closest) bridges.push_back(value);
    std::sort(bridges.begin(), bridges.end());
    for (const auto& [d, i, j] : bridges) {
      if (comp.unite(i, j)) addEdge(g, i, j, d), ++out.bridges;
    }
  }
  // Clamps take over their nearest endpoint (each endpoint once, closest pairs first), or join the
  // graph at their nearest node as a further endpoint.
  std::vector<std::size_t> endpoints = endpoints_in;
  std::sort(endpoints.begin(), endpoints.end());
  endpoints.erase(std::unique(endpoints.begin(), endpoints.end()), endpoints.end());
  std::vector<std::size_t> terminal = endpoints;  // per endpoint: its tree vertex
  std::vector<int> clamp_of_terminal(endpoints.size(), -1);
  {
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    for (std::size_t c = 0; c < clamps.size(); ++c) {
      for (std::size_t e = 0; e < endpoints.size(); ++e) {
        const double d = (clamps[c] - pos[endpoints[e]]).norm();
        if (d <= params.clamp_snap_m) pairs.emplace_back(d, c, e);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<bool> clamp_used(clamps.size(), false), end_used(endpoints.size(), false);
    for (const auto& [d, c, e] : pairs) {
      if (clamp_used[c] || end_used[e]) continue;
      clamp_used[c] = end_used[e] = true;
      addEdge(g, endpoints[e], n + c, d);
      terminal[e] = n + c;
      clamp_of_terminal[e] = int(c);
    }
    for (std::size_t c = 0; c < clamps.size(); ++c) {
      if (clamp_used[c]) continue;
      std::size_t best = 0;
      for (std::size_t i = 1; i < n; ++i) {
        if ((pos[i] - clamps[c]).squaredNorm() < (pos[best] - clamps[c]).squaredNorm()) best = i;
      }
      addEdge(g, best, n + c, (pos[best] - clamps[c]).norm());
      terminal.push_back(n + c);
      clamp_of_terminal.push_back(int(c));
    }
  }
  if (terminal.size() < 2) {
    out.failure = "fewer than two endpoints";
    return out;
  }
  // All pairs of endpoints: the union of their shortest paths.
  std::set<std::pair<std::size_t, std::size_t>> union_edges;
  for (std::size_t a = 0; a < terminal.size(); ++a) {
    std::vector<double> dist;
    const std::vector<std::size_t> pred = shortestPathTree(g, terminal[a], dist);
    for (std::size_t b = a + 1; b < terminal.size(); ++b) {
      if (!std::isfinite(dist[terminal[b]])) continue;
      ++out.paths;
      for (std::size_t v = terminal[b]; v != terminal[a]; v = pred[v]) union_edges.insert(std::minmax(v, pred[v]));
    }
  }
  // The tree: minimum spanning forest of the union (a loop closed by noise is opened).
  std::vector<std::tuple<double, std::size_t, std::size_t>> sorted;
  for (const auto& [a, b] : union_edges) sorted.emplace_back((pos[a] - pos[b]).norm(), a, b);
  std::sort(sorted.begin(), sorted.end());
  Dsu forest(pos.size());
  std::map<std::size_t, std::set<std::size_t>> tree;
  for (const auto& [d, a, b] : sorted) {
    if (forest.unite(a, b)) tree[a].insert(b), tree[b].insert(a);
  }
  // Keep the component holding the most endpoints (the first endpoint's on ties).
  {
    std::map<std::size_t, int> count;
    for (std::size_t t : terminal) {
      if (tree.count(t)) ++count[forest.find(t)];
    }
    if (count.empty()) {
      out.failure = "no path between endpoints";
      return out;
    }
    std::size_t root = count.begin()->first;
    for (const auto& [r, c] : count) {
      if (c > count[root]) root = r;
    }
    for (auto it = tree.begin(); it != tree.end();) {
      if (forest.find(it->first) != root) it = tree.erase(it); else ++it;
    }
  }
  std::map<std::size_t, int> clamp_at;  // tree vertex -> clamp
  std::set<std::size_t> is_terminal(terminal.begin(), terminal.end());
  for (std::size_t t = 0; t < terminal.size(); ++t) {
    if (clamp_of_terminal[t] >= 0) clamp_at[terminal[t]] = clamp_of_terminal[t];
  }
  auto removeVertex = [&](std::size_t v) {
    for (std::size_t w : tree[v]) tree[w].erase(v);
    tree.erase(v);
  };
  // Walk from leaf v along degree-2 vertices; returns the chain (v first) and its length.
  auto chainFrom = [&](std::size_t v, std::size_t next, double& length) {
    std::vector<std::size_t> chain{v};
    length = 0.0;
    std::size_t prev = v, cur = next;
    while (true) {
      length += (pos[cur] - pos[prev]).norm();
      chain.push_back(cur);
      if (tree[cur].size() != 2) break;
      const std::size_t after = *tree[cur].begin() == prev ? *tree[cur].rbegin() : *tree[cur].begin();
      prev = cur, cur = after;
    }
    return chain;
  };
  // Leaves that are not endpoints (left by the spanning forest), then spurs.
  for (bool changed = true; changed;) {
    changed = false;
    for (auto it = tree.begin(); it != tree.end(); ++it) {
      if (it->second.size() <= 1 && !is_terminal.count(it->first)) {
        removeVertex(it->first);
        changed = true;
        break;
      }
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    std::size_t leaves = 0;
    for (const auto& [v, nb] : tree) leaves += nb.size() == 1;
    if (leaves <= 2) break;
    for (const auto& [v, nb] : tree) {
      if (nb.size() != 1 || clamp_at.count(v)) continue;
      double length = 0.0;
      const std::vector<std::size_t> chain = chainFrom(v, *nb.begin(), length);
      if (length >= params.min_branch_length_m || tree[chain.back()].size() < 3) continue;
      for (std::size_t k = 0; k + 1 < chain.size(); ++k) removeVertex(chain[k]);
      ++out.pruned_spurs;
      changed = true;
      break;
    }
  }
  // Junctions closer than junction_merge_m along the tree become one, at their midpoint.
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [v, nb] : tree) {
      if (nb.size() < 3) continue;
      for (std::size_t w : nb) {
        double length = 0.0;
        const std::vector<std::size_t> chain = chainFrom(v, w, length);
        const std::size_t u = chain.back();
        if (u == v || tree[u].size() < 3 || length >= params.junction_merge_m) continue;
        const Eigen::Vector3d mid = 0.5 * (pos[v] + pos[u]);
        for (std::size_t k = 1; k + 1 < chain.size(); ++k) removeVertex(chain[k]);
        const std::set<std::size_t> moved = tree[u];
        removeVertex(u);
        for (std::size_t x : moved) {
          if (x != v) tree[v].insert(x), tree[x].insert(v);
        }
        pos[v] = mid;
        ++out.merged_junctions;
        changed = true;
        break;
      }
      if (changed) break;
    }
  }
  // Key vertices: ends in endpoint order, then junctions by vertex.
  std::vector<std::size_t> keys;
  for (std::size_t t : terminal) {
    if (tree.count(t) && tree[t].size() == 1 && std::find(keys.begin(), keys.end(), t) == keys.end()) keys.push_back(t);
  }
  for (const auto& [v, nb] : tree) {
    if (nb.size() == 1 && std::find(keys.begin(), keys.end(), v) == keys.end()) keys.push_back(v);
  }
  const std::size_t end_count = keys.size();
  for (const auto& [v, nb] : tree) {
    if (nb.size() >= 3) keys.push_back(v);
  }
  if (end_count < 2) {
    out.failure = "the merged centerline has fewer than two ends";
    return out;
  }
  std::map<std::size_t, std::size_t> key_index;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    key_index[keys[k]] = k;
    out.vertices.push_back(pos[keys[k]]);
    out.is_junction.push_back(k >= end_count);
    out.clamp_of.push_back(clamp_at.count(keys[k]) ? clamp_at[keys[k]] : -1);
  }
  std::set<std::pair<std::size_t, std::size_t>> walked;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    for (std::size_t w : tree[keys[k]]) {
      if (walked.count({keys[k], w})) continue;
      std::vector<std::size_t> chain{keys[k]};
      std::size_t prev = keys[k], cur = w;
      while (!key_index.count(cur)) {
        chain.push_back(cur);
        const std::size_t after = *tree[cur].begin() == prev ? *tree[cur].rbegin() : *tree[cur].begin();
        prev = cur, cur = after;
      }
      chain.push_back(cur);
      walked.insert({cur, prev});
      walked.insert({keys[k], w});
      CenterlineTreeBranch branch;
      branch.from = k;
      branch.to = key_index[cur];
      for (std::size_t v : chain) branch.polyline.push_back(pos[v]);
      branch.curve = splineBetween(branch.polyline, params.knot_spacing_m, params.smoothing);
      out.branches.push_back(std::move(branch));
    }
  }
  out.ok = true;
  return out;
}

BSplineCurve branchSpline(const std::vector<Eigen::Vector3d>& polyline, const BranchedCenterlineParams& params) {
  return splineBetween(polyline, params.knot_spacing_m, params.smoothing, 0.01);
}

void extendFreeEnds(BranchedCenterline& tree, const std::vector<Eigen::Vector3d>& points, double radius_m,
                    const BranchedCenterlineParams& params) {
  for (CenterlineTreeBranch& b : tree.branches) {
    for (int side = 0; side < 2; ++side) {
      const std::size_t key = side == 0 ? b.from : b.to;
      if (tree.is_junction[key] || tree.clamp_of[key] >= 0 || b.polyline.size() < 2) continue;
      const Eigen::Vector3d end = side == 0 ? b.polyline.front() : b.polyline.back();
      // Outward direction over about two radii of the polyline.
      Eigen::Vector3d inner = end;
      for (std::size_t k = 1; k < b.polyline.size(); ++k) {
        inner = side == 0 ? b.polyline[k] : b.polyline[b.polyline.size() - 1 - k];
        if ((inner - end).norm() >= 2.0 * radius_m) break;
      }
      if ((end - inner).norm() < 1e-9) continue;
      const Eigen::Vector3d d = (end - inner).normalized();
      double reach = 0.0;
      for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d q = p - end;
        const double along = q.dot(d);
        if (along <= reach || along > 4.0 * radius_m) continue;
        if ((q - along * d).norm() > 1.5 * radius_m) continue;  // beside the axis: this branch's end face
        reach = along;
      }
      if (reach <= 0.0) continue;
      const Eigen::Vector3d moved = end + reach * d;
      if (side == 0) b.polyline.insert(b.polyline.begin(), moved); else b.polyline.push_back(moved);
      tree.vertices[key] = moved;
      b.curve = splineBetween(b.polyline, params.knot_spacing_m, params.smoothing);
    }
  }
}

HarnessBranch sectionBranch(const Wireframe& wireframe, const BSplineCurve& curve_in, bool from_junction,
                            bool to_junction, const BranchSectionParams& params, std::size_t* fitted_count) {
  const HarnessReconstructionParams& hp = params.harness;
  BSplineCurve curve = curve_in;
  CurveSamples samples;
  std::vector<RansacCircle> circles;
  double search = params.search_radius_m;
  const double clearance = params.junction_clearance * params.rough_radius_m;
  const int passes = std::max(1, params.refinement_passes);
  for (int pass = 0; pass < passes; ++pass) {
    samples = sampleByArcLength(curve, params.step_m);
    const std::vector<CuttingPlaneAt> planes = cuttingPlanes(samples.points, samples.tangents, samples.arc_length_m);
    CrossSectionParams cut;
    cut.max_radius_m = search;
    const std::vector<CrossSection> sections = crossSections(wireframe, planes, cut);
    RansacCircleParams rc;
    rc.iterations = hp.ransac_iterations;
    rc.inlier_threshold_m = hp.ransac_inlier_threshold_m;
    rc.min_points = std::size_t(std::max(3, hp.min_section_points));
    rc.max_radius_m = search;
    rc.estimator = hp.radius_estimator;
    circles.assign(sections.size(), RansacCircle{});
    for (std::size_t k = 0; k < sections.size(); ++k) {
      const double s = samples.arc_length_m[k];
      const double c0 = params.from_clearance_m >= 0.0 ? params.from_clearance_m : clearance;
      const double c1 = params.to_clearance_m >= 0.0 ? params.to_clearance_m : clearance;
      if ((from_junction && s < c0) || (to_junction && samples.length_m - s < c1)) continue;
      rc.seed = hp.seed ^ (0x9E3779B97F4A7C15ull * (k + 1));
      circles[k] = fitCircleRansac(sections[k].points, planes[k].point, planes[k].normal, rc);
    }
    if (pass + 1 == passes) break;
    // Refit through the circle centres, the key vertices kept (as harness_reconstruction.cpp).
    std::vector<Eigen::Vector3d> line{curve.evaluate(0.0)};
    std::vector<double> radii;
    for (const RansacCircle& c : circles) {
      if (c.ok) line.push_back(c.centre), radii.push_back(c.fit_radius_m);
    }
    line.push_back(curve.evaluate(1.0));
    if (radii.size() < 4) break;
    curve = splineBetween(line, hp.centerline_knot_spacing_m, 1e-4, 0.01);  // gaps bridged straight
    std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(radii.size() / 2), radii.end());
    search = std::clamp(2.5 * radii[radii.size() / 2], 0.01, std::max(0.02, params.search_radius_m));
  }
  const std::size_t n = samples.points.size();
  std::vector<double> radius(n, 0.0);
  std::vector<bool> fitted(n, false);
  std::size_t count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!circles[k].ok) continue;
    fitted[k] = true;
    radius[k] = circles[k].radius_m;
    ++count;
  }
  RadiusProfileParams rp;
  rp.knot_spacing_m = hp.radius_knot_spacing_m;
  rp.confidence_z = hp.radius_confidence_z;
  rp.relative_margin = hp.radius_margin;  // the conservative margin, as for unbranched harnesses
  rp.fallback_radius_m = params.rough_radius_m;
  const RadiusProfile profile = smoothRadiusProfile(samples.arc_length_m, radius, fitted, rp);
  HarnessBranch branch;
  branch.centerline = samples.points;
  branch.radius_m = profile.radius_m;
  branch.interpolated = profile.interpolated;
  branch.arc_length_m = samples.arc_length_m;
  branch.control_points = curve.controlPoints();
  branch.knots = curve.knots();
  if (fitted_count) *fitted_count = count;
  return branch;
}

}  // namespace twin
