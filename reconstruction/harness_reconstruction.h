// Reconstruction of one harness segment as a generalized cylinder (harness-reconstruction-from-tls,
// Sec. 5: Algorithm 1 for the centerline, Sec. 5.2 for radii and the sweep).
//
//  1. Algorithm 1 step 1: a neighbourhood graph of the segment's points; the largest connected
//     component is kept (harness_centerline.h).
//  2. Step 2: the OBB tree of that component; every leaf box records its centre.
//  3. Step 3: polylines grown from every centre; the longest one is the centerline, smoothed by a
//     cubic B-spline and extended to the clamps' bore centres where the clamps are known.
//  4. Sec. 5.2: the wireframe of the scan grid (or a k-NN wireframe), cutting planes along the
//     centerline, RANSAC circles in the cross-sections, the radius as the farthest section point from
//     the circle centre, the radius profile smoothed along the arc length; sections without enough
//     points are interpolated and marked (Fig. 9d).
//  5. The sweep: circles of the smoothed radius along the refined centerline, closed ends.
//
// A segment the method cannot describe (too few points, no polyline) is returned with
// reconstructed = false and the reason; the caller still writes the rest of the twin.
// Deterministic: the same result for the same input and seed, with any thread count.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "twin/core/mesh.h"
#include "reconstruction/ransac_circle.h"
#include "twin/core/point_cloud.h"

namespace twin {

struct HarnessReconstructionParams {
  // Algorithm 1 step 1: graph edges between points closer than this; 0 = from the point spacing.
  double neighbour_radius_m = 0.0;
  // Components smaller than this share of the segment's points are noise (step 1).
  double min_component_share = 0.05;
  // Step 2 (paper Table 5): a box with fewer points than N_min, or shorter than L_max along its
  // first axis, is a leaf and records its centre.
  int obb_min_points = 128;      // N_min
  double obb_max_length_m = 0.10;  // L_max
  // Step 3 (Table 5): centres within D_th of the polyline's end, turning by less than theta_th.
  double growth_distance_m = 0.15;  // D_th
  double growth_angle_deg = 45.0;   // theta_th
  // Occlusion gaps the polyline may cross in one step (harness_centerline.h); 0 or <= D_th: none.
  double gap_bridge_distance_m = 0.30;
  // Sec. 5.2: the step between cutting planes along the centerline, and the fewest section points
  // a RANSAC circle is fitted to (fewer: the radius there is interpolated).
  double section_step_m = 0.01;
  int min_section_points = 6;
  int ransac_iterations = 200;
  // Fewer points than this in the segment: not reconstructed.
  std::size_t min_points = 50;
  std::uint64_t seed = 0;  // RANSAC (the cell's seed)
  // Branched or not (issue 7): kAuto lets the graph decide (more than two clamp ends, or a Reeb
  // graph tree with more than two ends: reconstruction/branched_harness.h); the others force it
  // (cell YAML `stages: reconstruction: topology:`).
  enum class Topology { kAuto, kUnbranched, kBranched };
  Topology topology = Topology::kAuto;

  // ---- added by the implementation (defaults measured on the synth cells, see the bench) ----
  // RANSAC inliers lie within this of the circle (2.5 sigma of 2 mm TLS range noise).
  double ransac_inlier_threshold_m = 0.005;
  // The section radius: the least-squares radius, with the conservative margin added once to the
  // smoothed profile (radius_profile.h), rather than the paper's farthest point, which TLS noise
  // biases by about +2.5 sigma (ransac_circle.h explains; the bench measures all three).
  SectionRadiusEstimator radius_estimator = SectionRadiusEstimator::kFit;
  double radius_knot_spacing_m = 0.20;  // of the radius-vs-arc-length spline (harness radii vary slowly)
  double radius_confidence_z = 2.0;     // the margin: an upper confidence bound of the profile
  // And a deliberate conservative margin on top (the paper's intent, "slightly thicker than the
  // measured points", Sec. 7.3): a share of the radius, the middle of the acceptance band
  // [0, +3 %], instead of the farthest point's noise-sized +10-20 %.
  double radius_margin = 0.015;
  // Cutting and circle fitting run this many times; every pass but the last refits the
  // centerline through the circle centres (the OBB centres sit off the axis where the backside is
  // unseen, Sec. 5.2), with knots this far apart.
  int refinement_passes = 2;
  double centerline_knot_spacing_m = 0.05;
};

// Where a dynamic harness is held: the clamp's bore centre and the harness direction there (the
// clamp's x axis, pointing into the harness), world frame at the scan pose.
struct HarnessEnd {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, into the harness; zero = unknown
  std::string clamp;                                    // the clamp's name
};

// One unbranched piece of centerline, sampled at section_step_m (world frame).
struct HarnessBranch {
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius_m;     // per centerline point (smoothed profile)
  std::vector<bool> interpolated;   // per point: no section fitted there (a guess, Fig. 9d red)
  std::vector<double> arc_length_m;  // per point, from the branch's start
  // The smoothing B-spline of the centerline (cubic, clamped knots on [0, 1]).
  std::vector<Eigen::Vector3d> control_points;
  std::vector<double> knots;
};

struct HarnessReconstructionDiagnostics {
  std::size_t points = 0;            // input
  std::size_t component_points = 0;  // in the largest component (step 1)
  std::size_t obb_leaves = 0;        // step 2
  std::size_t polyline_centres = 0;  // in the longest polyline (step 3)
  std::size_t sections = 0;          // cutting planes placed
  std::size_t sections_fitted = 0;   // with a RANSAC circle
  double neighbour_radius_m = 0.0;   // used
  double centerline_s = 0.0, radius_s = 0.0, sweep_s = 0.0;  // wall time (diagnostics only)
};

struct HarnessReconstruction {
  bool reconstructed = false;
  std::string failure;  // why not, when reconstructed is false
  bool branched = false;
  std::vector<HarnessBranch> branches;  // one for an unbranched harness
  std::vector<Eigen::Vector3d> ends;       // free ends and clamp ends
  std::vector<Eigen::Vector3d> junctions;  // empty for an unbranched harness
  double length_m = 0.0;                   // sum of the branches' arc lengths
  Mesh mesh;                               // world frame, closed
  HarnessReconstructionDiagnostics diagnostics;
};

// Reconstructs the harness made of cloud's points `indices` (world frame; the scan grids of the
// cloud give the wireframe where present). `ends`: the clamps holding it (0, 1 or 2 for an
// unbranched harness); the centerline then runs from the first to the second.
// Throws InternalError for an index out of range or non-finite params.
HarnessReconstruction reconstructHarness(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                         const std::vector<HarnessEnd>& ends,
                                         const HarnessReconstructionParams& params = {});

// A static harness piece fixed to a link (the exporter attaches its mesh to the link, expressing it
// in the link frame itself). The same method without clamp ends; when no centerline can be grown (a
// short, blobby piece) the piece is described by the closed convex hull of its points instead, with
// reconstructed = true and the reason in `failure`.
HarnessReconstruction reconstructStaticHarness(const PointCloud& cloud, const std::vector<std::size_t>& indices,
                                               const HarnessReconstructionParams& params = {});

}  // namespace twin
