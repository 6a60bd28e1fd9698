// Segmentation step 2: connected components of the candidate points on a neighbour graph (the
// scan grid, or a radius graph for clouds without one), cut at the clamps' mounting surfaces
// (harness-reconstruction-from-tls, Sec. 4.3 Fig. 7b), and the bridging of pieces that touch
// nothing (Sec. 5.1 Step 1 builds the same kind of neighbour graph for its noise filter).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>
#include <utility>

#include "reconstruction/internal/segmentation_steps.h"
#include "reconstruction/internal/piece_ends.h"
#include "reconstruction/neighbour_search.h"

namespace twin::segmentation {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

// Component ids by smallest point index: the partition is what the edges make it, whatever the
// order of unions, so numbering by the first point makes the result order-free.
std::vector<std::int32_t> numberComponents(const std::vector<std::uint8_t>& member, DisjointSets& sets,
                                           std::size_t* count) {
  const std::size_t n = member.size();
  std::vector<std::int32_t> root_id(n, -1), out(n, -1);
  std::int32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!member[i]) continue;
    const std::uint32_t root = sets.find(std::uint32_t(i));
    if (root_id[root] < 0) root_id[root] = next++;
    out[i] = root_id[root];
  }
  if (count) *count = std::size_t(next);
  return out;
}

// Points within `margin` of some clamp's body: only their edges need the crossing test.
std::vector<std::uint8_t> nearClamps(const PointCloud& cloud, const std::vector<std::uint8_t>& node,
                                     const std::vector<ClampCuttingPlanes>& clamps, double margin) {
  std::vector<std::uint8_t> near(cloud.size(), 0);
  if (clamps.empty()) return near;
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const auto& c : clamps) boxes.push_back(c.worldBounds(margin));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.size(), 8192), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (!node[i]) continue;
      const Eigen::Vector3d p = cloud.positions[i].cast<double>();
      for (const auto& b : boxes) {
        if (b.contains(p)) {
          near[i] = 1;
          break;
        }
      }
    }
  });
  return near;
}

bool clampSeparates(const std::vector<ClampCuttingPlanes>& clamps, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  for (const auto& c : clamps) {
    if (c.separates(a.cast<double>(), b.cast<double>(), 0.0)) return true;
  }
  return false;
}

}  // namespace

DisjointSets::DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }

std::uint32_t DisjointSets::find(std::uint32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

void DisjointSets::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent_[a] = b;  // the smaller index becomes the root
}

int clampHolding(const std::vector<ClampCuttingPlanes>& clamps, const std::vector<Eigen::AlignedBox3d>& boxes,
                 const Eigen::Vector3d& p, double tolerance, double axial_tolerance) {
  for (std::size_t k = 0; k < clamps.size(); ++k) {
    if (boxes[k].contains(p) && clamps[k].insideBody(p, tolerance, axial_tolerance)) return int(k);
  }
  return -1;
}

std::vector<std::int32_t> connectedComponents(const PointCloud& cloud, const std::vector<std::uint8_t>& node,
                                              const ScanGeometry& geometry,
                                              const std::vector<ClampCuttingPlanes>& clamps,
                                              const ComponentGraphParams& params, std::size_t* count) {
  const std::size_t n = cloud.size();
  DisjointSets sets(n);
  const std::vector<std::uint8_t> near_clamp = nearClamps(cloud, node, clamps, params.radius_m);
  const float max_edge = float(params.max_edge_m);
  const float max_radius = float(params.radius_m);

  if (geometry.grid) {
    // Forward neighbours of a cell: the 8-neighbourhood's forward half (one cell) and the
    // next-but-one cell along the row and the column (a one-cell hole left by a thin occluder).
    struct Offset {
      int dr, dc;
      double cells;
    };
    static constexpr Offset kOffsets[] = {{0, 1, 1}, {1, -1, 1}, {1, 0, 1}, {1, 1, 1}, {0, 2, 2}, {2, 0, 2}};
    // Walk the nodes (not the grid cells: most cells hold no candidate), in chunks whose edges
    // are united in chunk order.
    std::vector<std::uint32_t> nodes;
    for (std::size_t i = 0; i < n; ++i) {
      if (node[i]) nodes.push_back(std::uint32_t(i));
    }
    const std::size_t chunk = 8192;
    const std::size_t chunks = (nodes.size() + chunk - 1) / chunk;
    std::vector<std::vector<Edge>> edges(chunks);
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t b) {
      std::vector<Edge>& out = edges[b];
      const std::size_t end = std::min(nodes.size(), (b + 1) * chunk);
      for (std::size_t k = b * chunk; k < end; ++k) {
        const std::uint32_t a = nodes[k];
        const std::size_t s = std::size_t(cloud.scan_index[a]);
        const ScanGrid& g = cloud.scans[s];
        const double step = geometry.angular_step[s];
        const double slack = 3.0 * geometry.sigma[s];
        const std::int32_t r = cloud.row[a], c = cloud.col[a];
        for (const Offset& o : kOffsets) {
          const std::int32_t rr = r + o.dr, cc = c + o.dc;
          if (rr >= g.rows || cc < 0 || cc >= g.cols) continue;
          const std::int32_t bb = g.pointAt(rr, cc);
          if (bb < 0 || !node[std::size_t(bb)]) continue;
          const double range = std::max(geometry.range[a], geometry.range[std::size_t(bb)]);
          const float limit = std::min(max_edge, float(o.cells * params.edge_spacing_factor * step * range + slack));
          const Eigen::Vector3f& pa = cloud.positions[a];
          const Eigen::Vector3f& pb = cloud.positions[std::size_t(bb)];
          if ((pa - pb).squaredNorm() > limit * limit) continue;
          if ((near_clamp[a] || near_clamp[std::size_t(bb)]) && clampSeparates(clamps, pa, pb)) continue;
          out.emplace_back(a, std::uint32_t(bb));
        }
      }
    });
    for (const auto& list : edges) {
      for (const Edge& e : list) sets.unite(e.first, e.second);
    }
  } else {
    std::vector<std::uint32_t> index;
    std::vector<Eigen::Vector3f> points;
    for (std::size_t i = 0; i < n; ++i) {
      if (!node[i]) continue;
      index.push_back(std::uint32_t(i));
      points.push_back(cloud.positions[i]);
    }
    if (!points.empty()) {
      const NeighbourSearch search(points);
      const std::size_t chunk = 4096;
      const std::size_t chunks = (points.size() + chunk - 1) / chunk;
      std::vector<std::vector<Edge>> edges(chunks);
      tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t b) {
        std::vector<Neighbour> found;
        const std::size_t end = std::min(points.size(), (b + 1) * chunk);
        for (std::size_t k = b * chunk; k < end; ++k) {
          search.radius(points[k], max_radius, found);
          for (const Neighbour& f : found) {
            if (f.index <= k) continue;
            const std::uint32_t a = index[k], bb = index[f.index];
            if ((near_clamp[a] || near_clamp[bb]) && clampSeparates(clamps, points[k], points[f.index])) continue;
            edges[b].emplace_back(a, bb);
          }
        }
      });
      for (const auto& list : edges) {
        for (const Edge& e : list) sets.unite(e.first, e.second);
      }
    }
  }
  return numberComponents(node, sets, count);
}

std::vector<std::int32_t> bridgeComponents(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                           std::size_t components, const std::vector<std::uint8_t>& join,
                                           const std::vector<std::uint32_t>& candidates, double radius,
                                           const std::vector<ClampCuttingPlanes>& clamps, std::size_t* count,
                                           std::size_t* merged) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(candidates.size());
  for (std::uint32_t i : candidates) points.push_back(cloud.positions[i]);
  std::vector<std::uint32_t> queries;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::int32_t c = component[candidates[k]];
    if (c >= 0 && join[std::size_t(c)]) queries.push_back(std::uint32_t(k));
  }
  DisjointSets comp_sets(components);
  std::size_t unions = 0;
  if (!queries.empty() && !points.empty()) {
    const NeighbourSearch search(points);
    const std::size_t chunk = 1024;
    const std::size_t chunks = (queries.size() + chunk - 1) / chunk;
    std::vector<std::vector<Edge>> edges(chunks);
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t b) {
      std::vector<Neighbour> found;
      const std::size_t end = std::min(queries.size(), (b + 1) * chunk);
      for (std::size_t q = b * chunk; q < end; ++q) {
        const std::uint32_t k = queries[q];
        const std::int32_t ck = component[candidates[k]];
        search.radius(points[k], float(radius), found);
        std::int32_t last = -1;
        for (const Neighbour& f : found) {
          const std::int32_t cf = component[candidates[f.index]];
          if (cf == ck || cf == last) continue;
          if (clampSeparates(clamps, points[k], points[f.index])) continue;
          edges[b].emplace_back(std::uint32_t(ck), std::uint32_t(cf));
          last = cf;
        }
      }
    });
    for (const auto& list : edges) {
      for (const Edge& e : list) {
        if (comp_sets.find(e.first) != comp_sets.find(e.second)) ++unions;
        comp_sets.unite(e.first, e.second);
      }
    }
  }
  if (merged) *merged = unions;
  return renumberUnited(cloud, component, components, comp_sets, count);
}

std::vector<std::int32_t> joinAcrossGaps(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                         std::size_t components, const std::vector<std::uint8_t>& join,
                                         const std::vector<std::uint8_t>& target, double window, double max_gap,
                                         std::size_t* count, std::size_t* merged) {
  std::vector<std::vector<std::size_t>> members(components);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = component[i];
    if (c >= 0 && (join[std::size_t(c)] || target[std::size_t(c)])) members[std::size_t(c)].push_back(i);
  }
  std::vector<PieceEnds> ends(components);
  for (std::size_t c = 0; c < components; ++c) {
    if (!members[c].empty()) ends[c] = pieceEnds(cloud, members[c], window);
  }
  DisjointSets comp_sets(components);
  std::size_t unions = 0;
  for (std::size_t a = 0; a < components; ++a) {
    if (!join[a] || !ends[a].elongated) continue;
    for (std::size_t b = 0; b < components; ++b) {
      if (b == a || !(target[b] || join[b]) || !ends[b].elongated) continue;
      if (!piecesContinue(ends[a], ends[b], max_gap)) continue;
      if (comp_sets.find(std::uint32_t(a)) != comp_sets.find(std::uint32_t(b))) ++unions;
      comp_sets.unite(std::uint32_t(a), std::uint32_t(b));
    }
  }
  if (merged) *merged = unions;
  return renumberUnited(cloud, component, components, comp_sets, count);
}

std::vector<std::int32_t> renumberUnited(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                         std::size_t components, DisjointSets& comp_sets, std::size_t* count) {
  std::vector<std::uint8_t> member(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) member[i] = component[i] >= 0;
  // Renumber through a point-level union of each component with its representative.
  DisjointSets sets(cloud.size());
  std::vector<std::int32_t> first_point(components, -1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = component[i];
    if (c < 0) continue;
    const std::uint32_t rep = comp_sets.find(std::uint32_t(c));
    if (first_point[rep] < 0) {
      first_point[rep] = std::int32_t(i);
    } else {
      sets.unite(std::uint32_t(first_point[rep]), std::uint32_t(i));
    }
  }
  return numberComponents(member, sets, count);
}

}  // namespace twin::segmentation
