// The rope a dynamic harness is simulated as (sim/program_ropes.h simulates one rope per harness):
// the path through the harness's branch tree between two clamped ends that carries the thick
// bundle, its trunk. A dress pack branches by splitting off a few of its cables, so a branch is
// thinner than the trunk it leaves; the other branches hang from the trunk and are not simulated
// (the synth drapes the trunk first and hangs branches from it the same way, sim/cell_scene.cpp).
// The longest path alone is not the trunk: on the demo's forearm tree it runs out along the long
// thin branch, and that rope settled 8.9 radii from the scan (the thick path: 1.3).
//
// Tree. Branches are the tree's edges (the reconstruction writes them end -> junction,
// junction -> junction or end -> end); their endpoints, merged within join_tolerance_m, are its
// vertices. Each clamp belongs to the vertex nearest to its point. Among all pairs of clamps on
// distinct vertices, a path's thickness is the median radius of its thinnest branch. A path
// more than thicker_fraction thinner than another loses to it; among paths alike in thickness
// (radii within that fraction, about the scatter of radii fitted to cross-sections) the longest
// (sum of branch polyline lengths) wins; ties go to the first pair in clamp order. The centerline
// runs from clamp_a's vertex to clamp_b's, the shared junction points once.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace twin::sim {

struct TrunkBranch {
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius;  // per point, or one value, or empty (0)
  std::vector<bool> interpolated;  // per point: no cross-section there (a guess); empty: all seen
};

struct RopeTrunk {
  bool found = false;  // false: fewer than two clamps on distinct vertices of the tree
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius;  // per centerline point
  std::vector<bool> interpolated;  // per centerline point, from the branches
  std::size_t clamp_a = 0, clamp_b = 0;  // indices into the clamp points
  std::vector<std::size_t> branches;     // the branches used, in path order
  double length_m = 0.0;                 // of the centerline polyline
};

RopeTrunk ropeTrunk(const std::vector<TrunkBranch>& branches, const std::vector<Eigen::Vector3d>& clamp_points,
                    double join_tolerance_m = 1e-4, double thicker_fraction = 0.9);

}  // namespace twin::sim
