// Reconstruction of a branched harness (harness-reconstruction-from-tls Sec. 6, issue 7):
//  1. the nearest-neighbour wireframe of the points (Algorithm 2 line 2), after dropping specks
//     (the largest components, as Algorithm 1 step 1);
//  2. its Reeb graph (reeb_graph.h; geodesic levels by default, the paper's PCA planes optional);
//  3. the graph's nodes grouped by an OBB tree, SAT adjacency, endpoint boxes, one endpoint each
//     (obb_box_adjacency.h);
//  4. Dijkstra paths between all endpoints merged into a tree, B-spline branches, and per branch the
//     cross-sections, RANSAC circles and smoothed radius profile of Sec. 5.2 (branched_centerline.h);
//  5. the mesh: the branches chained through each junction along the straightest continuation
//     (the trunk), each chain swept as a generalized cylinder (generalized_cylinder.h), and the
//     chains joined by a corefinement union into one closed mesh (internal/mesh_union.h).
// The clamps holding the harness (`ends`) take over the endpoints near them; free ends come from
// the graph. looksBranched() runs steps 1-4 up to the tree and says whether it has more than two
// ends, so that the caller can dispatch between this and reconstructHarness().
#pragma once

#include <cstddef>
#include <vector>

#include "reconstruction/branched_centerline.h"
#include "reconstruction/harness_reconstruction.h"
#include "reconstruction/harness_wireframe.h"
#include "reconstruction/obb_box_adjacency.h"
#include "reconstruction/reeb_graph.h"
#include "twin/core/point_cloud.h"

namespace twin {

struct BranchedParams {
  ReebGraphParams reeb;         // geodesic levels, d_step 2 cm
  WireframeParams wireframe;    // of the k-NN wireframe the graph is built on
  ReebBoxParams boxes;
  BranchedCenterlineParams centerline;
  double junction_clearance = 1.5;  // radii from a junction without fitted sections
  // Rounds of moving the junctions onto their branches' axes and rebuilding the branches, and the
  // farthest a junction may move per round (radii).
  int junction_rounds = 2;
  double junction_max_move = 6.0;
  int ring_segments_min = 12;       // of the swept mesh
  bool union_mesh = true;           // false: the swept chains appended (overlapping)
};

struct BranchedHarnessDiagnostics {
  std::size_t points = 0, kept_points = 0;
  std::size_t reeb_nodes = 0, reeb_edges = 0, reeb_levels = 0;
  std::size_t boxes = 0, endpoint_boxes = 0;
  std::size_t bridges = 0, pruned_spurs = 0, merged_junctions = 0;
  std::size_t sections = 0, sections_fitted = 0;
  std::size_t sweep_chains = 0, failed_unions = 0;
  bool mesh_closed = false;
  double rough_radius_m = 0.0;
  double graph_s = 0.0, centerline_s = 0.0, radius_s = 0.0, mesh_s = 0.0;  // wall time
};

// Reconstructs the branched harness made of cloud's points `indices` (world frame). `ends`: the
// clamps holding it (any number). Fills branched = true, one HarnessBranch per tree edge (from an
// end or junction to an end or junction), ends, junctions, length, one closed mesh. A harness the
// method cannot describe is returned with reconstructed = false and the reason.
// Throws InternalError for an index out of range.
HarnessReconstruction reconstructBranchedHarness(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                                 const std::vector<HarnessEnd>& ends,
                                                 const HarnessReconstructionParams& params,
                                                 const BranchedParams& branched = {},
                                                 BranchedHarnessDiagnostics* diagnostics = nullptr);

// Steps 1-4 up to the tree: true when it has more than two ends. `end_count` receives the count.
bool looksBranched(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                   const std::vector<HarnessEnd>& ends = {}, const BranchedParams& branched = {},
                   std::size_t* end_count = nullptr);

}  // namespace twin
