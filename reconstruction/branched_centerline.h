// The branched centerline of a harness (harness-reconstruction-from-tls Sec. 6.2, Fig. 12b-c):
// Dijkstra shortest paths over the Reeb graph (edge lengths as weights) between all pairs of
// endpoints, merged into one tree (the union of the paths; should noise close a loop in the Reeb
// graph, its minimum spanning tree), split at the junctions (tree vertices of degree >= 3) into
// branches, each smoothed by a cubic B-spline from end to end. Then per branch, as for an
// unbranched harness (Sec. 5.2): cross-sections of the wireframe along the spline, RANSAC circles,
// the spline refitted through the circle centres, the radius profile smoothed along arc length.
//
// Beyond the paper, for scans: Reeb-graph pieces separated by an occlusion gap are bridged by
// their closest nodes (up to max_gap_m, the polyline growth distance D_th of Algorithm 1); leaf
// branches shorter than min_branch_length_m are spurs of noise and pruned (unless held by a
// clamp); junctions closer than junction_merge_m along the tree are one junction (the cutting
// levels resolve a junction only to a step). Sections within junction_clearance radii of a junction
// see the other branches' surface too and are left to the radius profile's interpolation.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "reconstruction/bspline_curve.h"
#include "reconstruction/harness_reconstruction.h"
#include "reconstruction/harness_wireframe.h"
#include "reconstruction/reeb_graph.h"

namespace twin {

struct BranchedCenterlineParams {
  double max_gap_m = 0.15;
  double min_branch_length_m = 0.06;
  double junction_merge_m = 0.05;
  double clamp_snap_m = 0.15;  // a clamp takes over the endpoint within this, else the nearest node
  double knot_spacing_m = 0.05;
  double smoothing = 1e-3;
};

// One branch of the tree, from key vertex `from` to key vertex `to` (indices into
// BranchedCenterline::vertices).
struct CenterlineTreeBranch {
  std::size_t from = 0, to = 0;
  std::vector<Eigen::Vector3d> polyline;  // Reeb node positions, from -> to (key vertices included)
  BSplineCurve curve;                     // smoothed, starting and ending exactly at the key vertices
};

struct BranchedCenterline {
  bool ok = false;
  std::string failure;
  std::vector<Eigen::Vector3d> vertices;  // key vertices: the ends first, then the junctions
  std::vector<bool> is_junction;          // per key vertex
  std::vector<int> clamp_of;              // per key vertex: index of the clamp holding it, or -1
  std::vector<CenterlineTreeBranch> branches;
  std::size_t bridges = 0;                // occlusion gaps bridged
  std::size_t pruned_spurs = 0;
  std::size_t merged_junctions = 0;
  std::size_t paths = 0;                  // endpoint pairs joined

  std::size_t endCount() const;
  std::size_t junctionCount() const;
};

// Sec. 6.2: the tree through the endpoints (Reeb node indices, e.g. from groupReebNodes). Clamps
// (bore centres) take over their nearest endpoint, or join the tree at their nearest node.
BranchedCenterline mergeShortestPaths(const ReebGraph& graph, const std::vector<std::size_t>& endpoints,
                                      const std::vector<Eigen::Vector3d>& clamps,
                                      const BranchedCenterlineParams& params = {});

// Free ends (not held by a clamp) moved out to where the points end: the last cutting level lies
// up to a step short of the tip, so each free end is pushed along its branch's direction to the
// farthest of the points within a few radii of it (the harness's end face). Branch polylines and
// splines follow.
void extendFreeEnds(BranchedCenterline& tree, const std::vector<Eigen::Vector3d>& points, double radius_m,
                    const BranchedCenterlineParams& params = {});

// A branch spline through refined samples `polyline` (gaps over 1 cm filled linearly, so the fit
// has data along every span), starting and ending exactly at the polyline's ends.
BSplineCurve branchSpline(const std::vector<Eigen::Vector3d>& polyline, const BranchedCenterlineParams& params = {});

struct BranchSectionParams {
  double step_m = 0.01;
  double search_radius_m = 0.05;  // crossings within this of the centerline
  double junction_clearance = 1.5;  // in radii (rough_radius_m) from a junction: no circle fitted
  // Per end, when >= 0, instead (metres): a shallow crotch keeps the neighbour's surface in the
  // sections farther out (branched_harness.cpp sets them from the angles at the junction).
  double from_clearance_m = -1.0, to_clearance_m = -1.0;
  double rough_radius_m = 0.02;
  int refinement_passes = 2;
  HarnessReconstructionParams harness;  // RANSAC, radius profile
};

// Sec. 5.2 along one branch: the HarnessBranch (sampled centerline, smoothed radii). The branch's
// spline is refitted through the circle centres with its key vertices kept.
HarnessBranch sectionBranch(const Wireframe& wireframe, const BSplineCurve& curve, bool from_junction,
                            bool to_junction, const BranchSectionParams& params, std::size_t* fitted = nullptr);

}  // namespace twin
