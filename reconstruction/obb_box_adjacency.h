// The Reeb graph's nodes grouped by an OBB tree, and the boxes' adjacency
// (harness-reconstruction-from-tls Sec. 6.2, Fig. 12a). The Reeb graph of a scanned harness has
// small spurious branches; boxes of L_max capture its global arrangement instead:
//  - the OBB tree (obb_tree.h, Algorithm 1 step 2) of the node positions; each leaf keeps the
//    orientation of its nodes' distribution and is enlarged to enclose the node's section points
//    and the graph edges leaving its nodes (up to `edge_reach` of their length), so that the boxes
//    of consecutive stretches overlap;
//  - adjacency of two boxes by the separating axis theorem (Gottschalk, Lin, Manocha 1996): 15
//    candidate axes (3 + 3 face normals, 9 cross products of edge directions); no separating axis
//    -> the boxes overlap -> connected;
//  - an endpoint box connects to others on one side only (all its neighbours' centres within a
//    cone about their mean direction); each gives one endpoint: its node farthest, along the graph,
//    from the nodes outside the box (the tip of the stretch).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reconstruction/obb_tree.h"
#include "reconstruction/reeb_graph.h"

namespace twin {

// True when the two boxes overlap (touching counts): no separating axis among the 15.
bool boxesOverlapSat(const OrientedBox& a, const OrientedBox& b);

struct ReebBoxParams {
  ObbTreeParams obb{3, 0.10, 48};  // on the nodes: N_min 3 nodes, L_max 10 cm (Table 5)
  double edge_reach = 0.6;         // share of each incident edge enclosed by a node's box
  double margin_m = 0.002;         // added to every half extent
  // One side: every neighbour direction within this angle of their mean direction.
  double one_side_deg = 60.0;
};

struct ReebBox {
  OrientedBox box;                   // enlarged; point_indices = the nodes
  std::vector<std::size_t> nodes;    // Reeb nodes in the box
  std::vector<std::size_t> adjacent;  // boxes it overlaps (SAT)
  bool endpoint = false;
  std::size_t endpoint_node = 0;     // valid when endpoint
};

struct ReebBoxes {
  std::vector<ReebBox> boxes;
  std::vector<std::size_t> endpoints;  // Reeb nodes, one per endpoint box, in box order
  std::size_t sat_tests = 0;
};

ReebBoxes groupReebNodes(const ReebGraph& graph, const ReebBoxParams& params = {});

}  // namespace twin
