// The points of one cable put in order along it (cable-description-before-after Sec. 4: "the
// points having the same color together are considered to represent the 3D shape of a cable";
// fitting a curve needs them in sequence). The points are thinned to voxel nodes; the Euclidean
// minimum spanning tree of the nodes joins them, and across the stretches where another cable or a
// holder hides the cable it jumps the gap by its shortest edge. Tree edges longer than max_gap cut
// off clusters that do not belong to the cable (the largest part is kept). The path between the
// two ends of the tree (its diameter), smoothed, cut where it hooks back at an end and continued
// straight a little past both, is the cable's backbone; each point gets the arc length of its
// projection onto it.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin {

struct CableOrderingParams {
  double node_voxel_m = 0.001;  // spanning-tree nodes (the tree is O(nodes^2) to build)
  double max_gap_m = 0.06;      // longest hidden stretch bridged (holders, crossings, shadows)
  double smoothing_m = 0.004;   // half-width of the moving average over the backbone
  double gap_report_m = 0.003;  // stretches without points longer than this are reported as gaps
  // Points farther than this from the backbone are not on the cable (a cluster of a similar colour
  // that the spanning tree hung on as a side branch) and are dropped.
  double max_offset_m = 0.005;
  std::size_t max_nodes = 8000;  // the voxel grows until the nodes fit
  // The backbone goes on straight this far past both ends of the path, so that the points at a
  // cable's tip project beyond its last node.
  double end_extension_m = 0.01;
};

struct CableGap {
  double from_m = 0.0;  // arc length along the backbone
  double to_m = 0.0;
};

struct CableOrdering {
  std::vector<Eigen::Vector3d> backbone;  // from one end to the other, about 1 mm spacing
  std::vector<double> backbone_arc;       // arc length of each backbone vertex
  std::vector<double> point_arc;          // per input point: arc length of its projection (NaN: dropped)
  std::vector<std::size_t> order;         // the kept input points sorted by arc (ties: index)
  std::vector<CableGap> gaps;             // hidden stretches that were bridged
  std::size_t nodes = 0;
  std::size_t dropped_points = 0;         // in clusters cut off from the cable or off its backbone
  double length_m = 0.0;                  // of the backbone
};

// Throws std::invalid_argument for fewer than 2 points or non-positive parameters.
CableOrdering orderCablePoints(const std::vector<Eigen::Vector3d>& points, const CableOrderingParams& params = {});

// Arc length of the projection of p onto a polyline with vertex arcs `arc` (nearest segment),
// and the distance to it. Used to order points along any backbone or curve.
struct PolylineProjection {
  double arc = 0.0;
  double distance = 0.0;
  std::size_t segment = 0;
};
PolylineProjection projectOntoPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line,
                                       const std::vector<double>& arc);

}  // namespace twin
