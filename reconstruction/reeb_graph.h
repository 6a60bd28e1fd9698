// The Reeb graph of a branched harness (harness-reconstruction-from-tls Sec. 6.1, Algorithm 2,
// Figs. 10-11): a scalar function f on the wireframe's vertices is cut by level sets at equal steps
// d_step; the wireframe edges crossing a level, and their crossing points, are grouped into
// connected components through edge connectivity (two crossing edges belong together when they
// share a vertex or their vertices are wireframe neighbours - the paper's 2-neighbour search); each
// component is a node at the centroid of its crossings. The edges between two consecutive levels
// fall into connected segments (Fig. 10e-f); two nodes of consecutive levels are joined when a
// segment touches both (or one wireframe edge crosses both levels) (Fig. 10g-h).
//
// Two level functions:
//  - kPcaPlanes (the paper): f = (p - mean) . v_pca, planes perpendicular to the first principal
//    component. A branch running parallel to the planes lies in one or two of them and collapses
//    into one long, meaningless node.
//  - kGeodesic (beyond the paper, issue 7): f = graph distance on the wireframe from an end (the
//    vertex farthest from an arbitrary start, found by a double Dijkstra sweep, per connected
//    component of the wireframe). Its level sets cut every branch across, whatever its direction,
//    so the graph has the harness's topology. The default (tests/reconstruction/reeb_graph_test.cpp
//    and bench/branched_harness_bench.cpp compare both).
//
// The structure is bidirectionally linked (Fig. 11): every node knows its neighbours on the level
// below and the level above, and every edge both of its nodes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reconstruction/harness_wireframe.h"

namespace twin {

enum class ReebLevelFunction { kPcaPlanes, kGeodesic };

struct ReebGraphParams {
  ReebLevelFunction function = ReebLevelFunction::kGeodesic;
  double step_m = 0.02;          // d_step, between levels
  std::size_t min_crossings = 2;  // smaller components are noise and make no node
};

struct ReebNode {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centroid of the crossings
  int level = 0;                                       // index of the cutting level
  std::vector<Eigen::Vector3d> crossings;              // the section points of the component
  std::vector<std::size_t> below;                      // neighbour nodes on level - 1
  std::vector<std::size_t> above;                      // neighbour nodes on level + 1
  std::vector<std::size_t> edges;                      // incident edges
};

struct ReebEdge {
  std::size_t a = 0, b = 0;  // a on the lower level
  double length_m = 0.0;
};

struct ReebGraph {
  std::vector<ReebNode> nodes;  // by level, then by smallest crossing edge (deterministic)
  std::vector<ReebEdge> edges;
  ReebLevelFunction function = ReebLevelFunction::kGeodesic;
  Eigen::Vector3d pca_axis = Eigen::Vector3d::UnitX();  // first principal component (kPcaPlanes)
  int levels = 0;
  std::size_t dropped_components = 0;  // below min_crossings
  std::size_t wireframe_components = 0;  // kGeodesic: one source per component

  // All neighbours of node i (below, then above).
  std::vector<std::size_t> neighbours(std::size_t i) const;
  // Connected components of the graph (labels per node; count in *count).
  std::vector<int> components(int* count = nullptr) const;
};

// The level function on the wireframe's vertices (exposed for tests and the bench).
std::vector<double> reebLevelFunction(const Wireframe& wireframe, ReebLevelFunction function,
                                      Eigen::Vector3d* pca_axis = nullptr, std::size_t* components = nullptr);

// Algorithm 2 on the wireframe. An empty wireframe gives an empty graph.
// Throws std::invalid_argument for step_m <= 0.
ReebGraph buildReebGraph(const Wireframe& wireframe, const ReebGraphParams& params = {});

}  // namespace twin
