// The branched-harness pipeline of branched_harness.h (harness-reconstruction-from-tls Sec. 6).
#include "reconstruction/branched_harness.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "reconstruction/generalized_cylinder.h"
#include "reconstruction/harness_centerline.h"
#include "reconstruction/internal/mesh_union.h"
#include "twin/core/error.h"

namespace twin {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Half the widest spread of each node's section points, median over the nodes: a first radius
// (a half-seen circle still spans its diameter).
double roughRadius(const ReebGraph& graph) {
  std::vector<double> r;
  for (const ReebNode& node : graph.nodes) {
    double widest = 0.0;
    for (std::size_t i = 0; i < node.crossings.size(); ++i) {
      for (std::size_t j = i + 1; j < node.crossings.size(); ++j) {
        widest = std::max(widest, (node.crossings[i] - node.crossings[j]).squaredNorm());
      }
    }
    if (widest > 0.0) r.push_back(0.5 * std::sqrt(widest));
  }
  if (r.empty()) return 0.02;
  std::nth_element(r.begin(), r.begin() + std::ptrdiff_t(r.size() / 2), r.end());
  return r[r.size() / 2];
}

struct TreeStage {
  std::vector<std::size_t> kept;  // cloud indices
  Wireframe knn;
  ReebGraph graph;
  ReebBoxes boxes;
  BranchedCenterline tree;
  std::string failure;
};

TreeStage buildTree(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                    const std::vector<HarnessEnd>& ends, const HarnessReconstructionParams& params,
                    const BranchedParams& bp) {
  TreeStage st;
  for (std::size_t i : indices) {
    if (i >= cloud.size()) {
      throw InternalError("reconstructBranchedHarness: point index " + std::to_string(i) + " >= cloud size " +
                          std::to_string(cloud.size()));
    }
  }
  if (indices.size() < std::max<std::size_t>(params.min_points, 4)) {
    st.failure = "too few points: " + std::to_string(indices.size());
    return st;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(indices.size());
  for (std::size_t i : indices) points.push_back(cloud.positions[i].cast<double>());
  // Specks away from the harness (Algorithm 1 step 1).
  double radius = params.neighbour_radius_m;
  if (!(radius > 0.0)) radius = 3.0 * medianPointSpacing(points);
  if (!(radius > 0.0)) radius = 0.01;
  const ComponentFilterResult filtered = keepLargestComponents(points, radius, params.min_component_share);
  std::vector<Eigen::Vector3d> kept_points;
  for (std::size_t k : filtered.kept) st.kept.push_back(indices[k]), kept_points.push_back(points[k]);
  st.knn = knnWireframe(kept_points, bp.wireframe);
  st.graph = buildReebGraph(st.knn, bp.reeb);
  st.boxes = groupReebNodes(st.graph, bp.boxes);
  std::vector<Eigen::Vector3d> clamps;
  for (const HarnessEnd& e : ends) clamps.push_back(e.point);
  st.tree = mergeShortestPaths(st.graph, st.boxes.endpoints, clamps, bp.centerline);
  if (!st.tree.ok) {
    st.failure = st.tree.failure;
    return st;
  }
  extendFreeEnds(st.tree, kept_points, roughRadius(st.graph), bp.centerline);
  return st;
}

// The line through the fitted samples of branch b between arc lengths [from, to] from its start
// (side 0) or end (side 1): its mean and unit direction. False for fewer than three samples.
bool axisNear(const HarnessBranch& hb, int side, double from, double to, Eigen::Vector3d& mean, Eigen::Vector3d& dir) {
  const double L = hb.arc_length_m.empty() ? 0.0 : hb.arc_length_m.back();
  std::vector<Eigen::Vector3d> near;
  for (std::size_t k = 0; k < hb.centerline.size(); ++k) {
    const double s = side == 0 ? hb.arc_length_m[k] : L - hb.arc_length_m[k];
    if (s >= from && s <= to && !hb.interpolated[k]) near.push_back(hb.centerline[k]);
  }
  if (near.size() < 3) return false;
  mean = Eigen::Vector3d::Zero();
  for (const auto& p : near) mean += p;
  mean /= double(near.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : near) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  dir = solver.eigenvectors().col(2);
  return dir.allFinite();
}

// Unit direction leaving key vertex `at_start ? front : back` of the branch, over about `reach`.
Eigen::Vector3d leaving(const HarnessBranch& b, bool at_start, double reach) {
  const std::size_t n = b.centerline.size();
  const Eigen::Vector3d o = at_start ? b.centerline.front() : b.centerline.back();
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < n; ++k) {
    d = (at_start ? b.centerline[k] : b.centerline[n - 1 - k]) - o;
    if (d.norm() >= reach) break;
  }
  return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
}

struct Chain {
  std::vector<Eigen::Vector3d> path;
  std::vector<double> radii;
};

// Chains of branches through the junctions along the straightest continuation (Sec. 6.2 Fig. 12d:
// the trunk runs through, a side branch starts at the junction inside the trunk).
std::vector<Chain> sweepChains(const BranchedCenterline& tree, const std::vector<HarnessBranch>& branches,
                               double reach) {
  // Branch sides: 2 b (start) and 2 b + 1 (end); link[side] = the side it continues into.
  std::vector<long> link(2 * branches.size(), -1);
  for (std::size_t j = 0; j < tree.vertices.size(); ++j) {
    if (!tree.is_junction[j]) continue;
    std::vector<std::size_t> sides;
    for (std::size_t b = 0; b < branches.size(); ++b) {
      if (tree.branches[b].from == j) sides.push_back(2 * b);
      if (tree.branches[b].to == j) sides.push_back(2 * b + 1);
    }
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    for (std::size_t a = 0; a < sides.size(); ++a) {
      for (std::size_t c = a + 1; c < sides.size(); ++c) {
        const Eigen::Vector3d da = leaving(branches[sides[a] / 2], sides[a] % 2 == 0, reach);
        const Eigen::Vector3d dc = leaving(branches[sides[c] / 2], sides[c] % 2 == 0, reach);
        pairs.emplace_back(da.dot(dc), sides[a], sides[c]);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    if (!pairs.empty() && std::get<0>(pairs.front()) < 0.0) {
      link[std::get<1>(pairs.front())] = long(std::get<2>(pairs.front()));
      link[std::get<2>(pairs.front())] = long(std::get<1>(pairs.front()));
    }
  }
  std::vector<bool> used(branches.size(), false);
  std::vector<Chain> chains;
  auto append = [](Chain& c, const HarnessBranch& b, bool forward) {
    const std::size_t n = b.centerline.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = forward ? k : n - 1 - k;
      if (!c.path.empty() && (c.path.back() - b.centerline[i]).norm() < 1e-9) continue;
      c.path.push_back(b.centerline[i]);
      c.radii.push_back(b.radius_m[i]);
    }
  };
  // Start from unlinked sides (ends, side branches), then whatever is left.
  for (int round = 0; round < 2; ++round) {
    for (std::size_t side = 0; side < link.size(); ++side) {
      std::size_t b = side / 2;
      if (used[b] || (round == 0 && link[side] >= 0)) continue;
      Chain chain;
      std::size_t entry = side;
      while (true) {
        used[b] = true;
        append(chain, branches[b], entry % 2 == 0);
        const std::size_t exit = entry ^ 1u;
        if (link[exit] < 0 || used[std::size_t(link[exit]) / 2]) break;
        entry = std::size_t(link[exit]);
        b = entry / 2;
      }
      if (chain.path.size() >= 2) chains.push_back(std::move(chain));
    }
  }
  return chains;
}

}  // namespace

HarnessReconstruction reconstructBranchedHarness(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                                 const std::vector<HarnessEnd>& ends,
                                                 const HarnessReconstructionParams& params,
                                                 const BranchedParams& bp, BranchedHarnessDiagnostics* diag_out) {
  BranchedHarnessDiagnostics diag;
  HarnessReconstruction out;
  out.branched = true;
  out.diagnostics.points = indices.size();
  diag.points = indices.size();
  const Clock::time_point t0 = Clock::now();
  TreeStage st = buildTree(cloud, indices, ends, params, bp);
  diag.kept_points = st.kept.size();
  diag.reeb_nodes = st.graph.nodes.size();
  diag.reeb_edges = st.graph.edges.size();
  diag.reeb_levels = std::size_t(st.graph.levels);
  diag.boxes = st.boxes.boxes.size();
  diag.endpoint_boxes = st.boxes.endpoints.size();
  diag.bridges = st.tree.bridges;
  diag.pruned_spurs = st.tree.pruned_spurs;
  diag.merged_junctions = st.tree.merged_junctions;
  diag.graph_s = secondsSince(t0);
  out.diagnostics.component_points = st.kept.size();
  out.diagnostics.obb_leaves = st.boxes.boxes.size();
  out.diagnostics.centerline_s = diag.graph_s;
  if (!st.failure.empty()) {
    out.failure = st.failure;
    if (diag_out) *diag_out = diag;
    return out;
  }
  // ---- radii per branch (Sec. 5.2) ----
  const Clock::time_point t1 = Clock::now();
  const double rough = roughRadius(st.graph);
  diag.rough_radius_m = rough;
  const Wireframe sections = harnessWireframe(cloud, st.kept);
  BranchSectionParams sp;
  sp.step_m = params.section_step_m;
  sp.search_radius_m = std::clamp(3.0 * rough, 0.02, std::max(0.02, params.growth_distance_m));
  sp.junction_clearance = bp.junction_clearance;
  sp.rough_radius_m = rough;
  sp.refinement_passes = params.refinement_passes;
  sp.harness = params;
  // First pass: sections along the Reeb-graph splines, circle centres refine each branch.
  std::vector<HarnessBranch> first;
  for (const CenterlineTreeBranch& tb : st.tree.branches) {
    first.push_back(sectionBranch(sections, tb.curve, st.tree.is_junction[tb.from], st.tree.is_junction[tb.to], sp));
  }
  // Junctions: the level sets split only where the branches' surfaces part, a few radii past the
  // true junction, so each junction is moved to the point nearest (least squares) to the axes of
  // its branches fitted just outside it; then the branches are rebuilt from there.
  const double clearance = bp.junction_clearance * rough;
  std::vector<Eigen::Vector3d> key = st.tree.vertices;
  // A free end is a Reeb node on the seen surface (the first levels about the geodesic source are
  // small circles on it): it is moved onto the axis of its branch fitted just inside it.
  for (std::size_t k = 0; k < key.size(); ++k) {
    if (st.tree.is_junction[k] || st.tree.clamp_of[k] >= 0) continue;
    for (std::size_t b = 0; b < first.size(); ++b) {
      const int side = st.tree.branches[b].from == k ? 0 : st.tree.branches[b].to == k ? 1 : -1;
      if (side < 0) continue;
      Eigen::Vector3d mean, dir;
      if (axisNear(first[b], side, rough, 8.0 * rough, mean, dir)) key[k] = mean + (key[k] - mean).dot(dir) * dir;
    }
  }
  // Two rounds: junctions from the branch axes outside the current clearances, then the branches
  // rebuilt from the moved junctions with clearances from the angles between them.
  BranchSectionParams second = sp;
  second.refinement_passes = 1;
  BranchedCenterlineParams spline = bp.centerline;
  spline.knot_spacing_m = params.centerline_knot_spacing_m;
  std::vector<HarnessBranch> pass = std::move(first);
  std::vector<std::array<double, 2>> window(pass.size(), {2.0 * clearance, 2.0 * clearance});
  std::vector<std::size_t> fitted(pass.size(), 0);
  for (int round = 0; round < bp.junction_rounds; ++round) {
    for (std::size_t j = 0; j < key.size(); ++j) {
      if (!st.tree.is_junction[j]) continue;
      Eigen::Matrix3d A = 1e-3 * Eigen::Matrix3d::Identity();
      Eigen::Vector3d rhs = 1e-3 * key[j];
      int lines = 0;
      for (std::size_t b = 0; b < pass.size(); ++b) {
        for (int side = 0; side < 2; ++side) {
          if ((side == 0 ? st.tree.branches[b].from : st.tree.branches[b].to) != j) continue;
          Eigen::Vector3d mean, d;
          const double w = window[b][std::size_t(side)];
          if (!axisNear(pass[b], side, w, w + 8.0 * rough, mean, d) &&
              !axisNear(pass[b], side, clearance, clearance + 6.0 * rough, mean, d)) {
            continue;
          }
          const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
          A += P;
          rhs += P * mean;
          ++lines;
        }
      }
      if (lines < 2) continue;
      const Eigen::Vector3d x = A.ldlt().solve(rhs);
      if (x.allFinite() && (x - key[j]).norm() < bp.junction_max_move * rough) key[j] = x;  // 30 degrees: ~4 r out
    }
    std::vector<HarnessBranch> next;
    std::vector<std::array<double, 2>> next_window(pass.size(), {clearance, clearance});
    for (std::size_t b = 0; b < pass.size(); ++b) {
      const CenterlineTreeBranch& tb = st.tree.branches[b];
      const bool jf = st.tree.is_junction[tb.from], jt = st.tree.is_junction[tb.to];
      const HarnessBranch& hb = pass[b];
      const double L = hb.arc_length_m.empty() ? 0.0 : hb.arc_length_m.back();
      // Sections clear of the neighbours: a branch leaving at angle t to its nearest neighbour
      // meets the neighbour's surface in sections up to about (r + r') / sin(t) from the junction,
      // and the RANSAC search (3 r) reaches further: 3 r / sin(t).
      BranchSectionParams here = second;
      // Crossings searched within a little over this branch's own radius (from the last pass), so
      // that a neighbour running close at a shallow crotch stays out of the sections.
      if (!hb.radius_m.empty()) {
        std::vector<double> radii = hb.radius_m;
        std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(radii.size() / 2), radii.end());
        const double rb = radii[radii.size() / 2];
        here.search_radius_m = std::clamp(2.2 * rb, 0.01, sp.search_radius_m);
        here.rough_radius_m = rb;
      }
      for (int side = 0; side < 2; ++side) {
        const std::size_t j = side == 0 ? tb.from : tb.to;
        if (!st.tree.is_junction[j]) continue;
        const Eigen::Vector3d mine = leaving(hb, side == 0, 2.0 * rough);
        double widest_cos = -1.0;
        for (std::size_t o = 0; o < pass.size(); ++o) {
          if (o == b) continue;
          for (int os = 0; os < 2; ++os) {
            if ((os == 0 ? st.tree.branches[o].from : st.tree.branches[o].to) != j) continue;
            widest_cos = std::max(widest_cos, mine.dot(leaving(pass[o], os == 0, 2.0 * rough)));
          }
        }
        const double sine = std::sqrt(std::max(0.0, 1.0 - widest_cos * widest_cos));
        const double c = widest_cos > 0.0 ? std::clamp(3.0 * rough / std::max(sine, 1e-3), clearance, 4.0 * clearance)
                                          : clearance;
        (side == 0 ? here.from_clearance_m : here.to_clearance_m) = c;
        next_window[b][std::size_t(side)] = c;
      }
      // The rebuilt branch: the previous samples clear of both junctions (old and new places).
      const double c0 = here.from_clearance_m >= 0.0 ? here.from_clearance_m : clearance;
      const double c1 = here.to_clearance_m >= 0.0 ? here.to_clearance_m : clearance;
      std::vector<Eigen::Vector3d> poly{key[tb.from]};
      for (std::size_t k = 1; k + 1 < hb.centerline.size(); ++k) {
        const Eigen::Vector3d& p = hb.centerline[k];
        if (jf && (hb.arc_length_m[k] < std::max(clearance, c0) || (p - key[tb.from]).norm() < c0)) continue;
        if (jt && (L - hb.arc_length_m[k] < std::max(clearance, c1) || (p - key[tb.to]).norm() < c1)) continue;
        poly.push_back(p);
      }
      poly.push_back(key[tb.to]);
      next.push_back(sectionBranch(sections, branchSpline(poly, spline), jf, jt, here, &fitted[b]));
    }
    pass = std::move(next);
    window = std::move(next_window);
  }
  for (std::size_t b = 0; b < pass.size(); ++b) {
    diag.sections += pass[b].centerline.size();
    diag.sections_fitted += fitted[b];
    out.length_m += pass[b].arc_length_m.empty() ? 0.0 : pass[b].arc_length_m.back();
    out.branches.push_back(std::move(pass[b]));
  }
  st.tree.vertices = key;
  for (std::size_t k = 0; k < st.tree.vertices.size(); ++k) {
    (st.tree.is_junction[k] ? out.junctions : out.ends).push_back(st.tree.vertices[k]);
  }
  out.diagnostics.sections = diag.sections;
  out.diagnostics.sections_fitted = diag.sections_fitted;
  diag.radius_s = secondsSince(t1);
  out.diagnostics.radius_s = diag.radius_s;
  // ---- the mesh ----
  const Clock::time_point t2 = Clock::now();
  const std::vector<Chain> chains = sweepChains(st.tree, out.branches, 2.0 * rough);
  diag.sweep_chains = chains.size();
  std::vector<Mesh> parts;
  GeneralizedCylinderParams gp;
  gp.min_segments = bp.ring_segments_min;
  for (const Chain& c : chains) {
    try {
      parts.push_back(sweepGeneralizedCylinder(c.path, c.radii, gp).mesh);
    } catch (const std::invalid_argument&) {
      // A chain without two distinct points (a degenerate branch) adds no volume.
    }
  }
  if (bp.union_mesh) {
    internal::MeshUnionResult u = internal::unionClosedMeshes(parts);
    out.mesh = std::move(u.mesh);
    diag.failed_unions = u.failed_unions;
    diag.mesh_closed = u.ok;
  } else {
    for (const Mesh& m : parts) out.mesh.append(m);
  }
  diag.mesh_s = secondsSince(t2);
  out.diagnostics.sweep_s = diag.mesh_s;
  out.reconstructed = true;
  if (diag_out) *diag_out = diag;
  return out;
}

bool looksBranched(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                   const std::vector<HarnessEnd>& ends, const BranchedParams& branched, std::size_t* end_count) {
  const TreeStage st = buildTree(cloud, indices, ends, HarnessReconstructionParams{}, branched);
  const std::size_t count = st.tree.ok ? st.tree.endCount() : 0;
  if (end_count) *end_count = count;
  return count > 2;
}

}  // namespace twin
