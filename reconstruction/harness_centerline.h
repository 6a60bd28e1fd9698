// The centerline of an unbranched harness, Algorithm 1 of harness-reconstruction-from-tls (Sec.
// 5.1): step 1, a neighbourhood graph of the points and its largest connected component (small
// components are noise); step 2, the OBB tree (obb_tree.h) whose leaf centres are the nodes;
// step 3, polylines grown from every centre (neighbours within D_th, turning by less than
// theta_th, the closest accepted centre appended), the longest one kept and smoothed by a cubic
// B-spline (bspline_curve.h). Where the clamps holding the harness are known the polyline is
// extended to their bore centres, so the centerline runs from clamp to clamp.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reconstruction/bspline_curve.h"
#include "reconstruction/obb_tree.h"

namespace twin {

// ---- step 1 -----------------------------------------------------------------------------------
// The median distance of each point to its nearest other point (0 for fewer than 2 points).
double medianPointSpacing(const std::vector<Eigen::Vector3d>& points);

struct ComponentFilterResult {
  std::vector<std::size_t> kept;  // indices into the points, increasing
  std::size_t components = 0;
  std::size_t largest = 0;        // points in the largest component
  double radius_m = 0.0;          // graph edge length used
};

// Connected components of the graph joining points closer than radius_m. The largest component
// is kept, and every other one holding at least min_share of the points (an occlusion can cut a
// harness in two big pieces; isolated specks are noise). Ties: the component of the lowest index.
ComponentFilterResult keepLargestComponents(const std::vector<Eigen::Vector3d>& points, double radius_m,
                                            double min_share);

// ---- step 3 -----------------------------------------------------------------------------------
struct PolylineGrowthParams {
  double distance_m = 0.15;  // D_th
  double angle_deg = 45.0;   // theta_th
  // Occlusion gaps (Sec. 5.1: the B-spline "smoothly interpolates missing segments"): where the
  // longest polyline can grow no further within D_th, one step of up to this distance (still
  // within theta_th of its last direction) crosses a gap left by a link or clamp in front of the
  // harness, and growth goes on from there. 0: no bridging (the polyline stops at the gap).
  double bridge_distance_m = 0.30;
};

// Grows a polyline from every centre (Algorithm 1 lines 19-30) and returns the longest, as
// indices into centres, ordered along it. A start grows both ways along its box's tangent (the
// paper starts along "the tangent of the OBB at c_i"; growing the opposite way too lets a start in
// the middle reach both ends; a start whose e1 lies across the harness - a leaf about as long as
// the harness is thick - starts towards its nearest centre instead). A centre is used once per
// polyline. Longest = the most centres,
// ties broken by the larger length and then the lower start index (deterministic). The longest
// one is then carried across occlusion gaps at both ends (bridge_distance_m).
std::vector<std::size_t> growLongestPolyline(const std::vector<Eigen::Vector3d>& centres,
                                             const std::vector<Eigen::Vector3d>& tangents,
                                             const PolylineGrowthParams& params = {});

// ---- the whole of Algorithm 1 -------------------------------------------------------------------
struct CenterlineEnd {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // into the harness; zero = unknown
};

struct CenterlineParams {
  double neighbour_radius_m = 0.0;  // 0: 3 x the median point spacing
  double min_component_share = 0.05;
  ObbTreeParams obb;
  PolylineGrowthParams growth;
  // Knot spacing of the smoothing spline through the polyline's nodes (0: L_max, the spacing of
  // the OBB centres, so that each span is backed by about two nodes).
  double knot_spacing_m = 0.0;
  double smoothing = 1e-3;
};

struct CenterlineEstimate {
  bool ok = false;
  const char* failure = "";
  std::vector<std::size_t> component;       // step 1: kept point indices
  std::size_t components = 0;
  double neighbour_radius_m = 0.0;
  ObbTree tree;                             // step 2
  std::vector<Eigen::Vector3d> polyline;    // step 3: ordered nodes (clamp ends included)
  std::size_t polyline_centres = 0;         // OBB centres in it
  BSplineCurve curve;                       // smoothed, from the first end to the second
  double rough_radius_m = 0.0;              // median half width of the leaf boxes (a first guess)
};

// Runs Algorithm 1 on the points. `ends` (0, 1 or 2): the centerline starts at ends[0] and, with
// two, finishes at ends[1]; polyline nodes lying behind a clamp (against its direction) are
// dropped. Fails (ok = false) when no polyline of at least two nodes exists.
CenterlineEstimate estimateCenterline(const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<CenterlineEnd>& ends, const CenterlineParams& params);

// Arc-length resampling: points of `curve` at arc lengths 0, step, 2 step, ..., and the last at
// the full length (so the spacing of the last pair is <= step). Also returns the parameters.
struct CurveSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> tangents;  // unit
  std::vector<double> arc_length_m;
  std::vector<double> parameters;
  double length_m = 0.0;
};
CurveSamples sampleByArcLength(const BSplineCurve& curve, double step_m);

// Least-squares cubic spline through ordered points with knots about knot_spacing_m apart along
// their chord length (at least one span).
BSplineCurve smoothPolyline(const std::vector<Eigen::Vector3d>& points, double knot_spacing_m, double smoothing);

}  // namespace twin
