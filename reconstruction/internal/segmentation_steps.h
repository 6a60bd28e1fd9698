// The steps of harness segmentation (harness_segmentation.h), internal to reconstruction/ and its
// tests. Every per-point array is indexed like the input cloud.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "reconstruction/clamp_cutting_planes.h"
#include "reconstruction/link_surface_distance.h"
#include "reconstruction/segmentation_params.h"
#include "twin/core/point_cloud.h"

namespace twin::segmentation {

// Step 1: the posed link surfaces of all robots as one tagged soup, with triangle normals.
struct LinkSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::int32_t> tags;  // robot * kSegmentationLinkStride + link
  std::vector<Eigen::Vector3d> normals;  // unit CCW normal per triangle (zero if degenerate)
};

// Distances within `exact_range` are exact (TriangleDistanceTree); beyond it, up to
// `max_distance`, they come from a coarse distance field of the link surfaces (a few cm off), which
// is all the far test and the deflection need.
struct NearestLinks {
  std::vector<float> distance;         // +inf beyond max_distance
  std::vector<float> signed_distance;  // exact points: negative behind the nearest triangle; else +inf
  std::vector<std::int32_t> tag;       // exact points only; -1 otherwise
  double exact_range = 0.0;
};
NearestLinks nearestLinks(const PointCloud& cloud, const LinkSoup& soup, const TriangleDistanceTree& tree,
                          double exact_range, double max_distance);

// Where each point was seen from and how dense its scan is.
struct ScanGeometry {
  bool grid = false;                    // every point has a grid cell of a built grid
  std::vector<float> range;             // per point, from its station (grid) or 0
  std::vector<double> angular_step;     // per scan (rad); grid only
  double spacing_m = 0.0;               // typical point spacing near the robot
  std::vector<double> sigma;            // noise sigma per scan (one entry without grid)
  // Point spacing at point i (m): angular step times range, or spacing_m without grid.
  double spacingAt(const PointCloud& cloud, std::size_t i) const {
    return grid ? angular_step[std::size_t(cloud.scan_index[i])] * double(range[i]) : spacing_m;
  }
  double sigmaAt(const PointCloud& cloud, std::size_t i) const {
    return grid ? sigma[std::size_t(cloud.scan_index[i])] : sigma[0];
  }
};
// Ranges, angular steps, the spacing near the robot; sigma from the link points (or `fixed_sigma`
// when > 0).
ScanGeometry scanGeometry(const PointCloud& cloud, const NearestLinks& nearest, double fixed_sigma);

// Step 1b: 1 for link points (segmentation_params.h: distance and median neighbourhood height).
std::vector<std::uint8_t> linkPoints(const PointCloud& cloud, const NearestLinks& nearest,
                                     const ScanGeometry& geometry, const SegmentationParams& params,
                                     double height_radius, double* largest_distance);

// Union-find over point indices.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n);
  std::uint32_t find(std::uint32_t i);
  void unite(std::uint32_t a, std::uint32_t b);

 private:
  std::vector<std::uint32_t> parent_;
};

// Step 2: connected components of the points with node[i] != 0. Returns per point the component
// id (-1 for non-nodes); ids are numbered by their smallest point index, so they do not depend on
// the order of unions (or the thread count).
struct ComponentGraphParams {
  double edge_spacing_factor = 4.0;
  double max_edge_m = 0.1;  // grid edges never longer (a grazing floor far away)
  double radius_m = 0.03;   // radius graph (no grid)
};
std::vector<std::int32_t> connectedComponents(const PointCloud& cloud, const std::vector<std::uint8_t>& node,
                                              const ScanGeometry& geometry,
                                              const std::vector<ClampCuttingPlanes>& clamps,
                                              const ComponentGraphParams& params, std::size_t* count);

// Merges components: every point of a component with join[c] != 0 looks for points of other
// components (any) within `radius` among `candidates` (point indices); matching pairs unite their
// components, unless a clamp separates them. Returns the new component per point (renumbered by
// smallest point index) and the number of merges in *merged.
std::vector<std::int32_t> bridgeComponents(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                           std::size_t components, const std::vector<std::uint8_t>& join,
                                           const std::vector<std::uint32_t>& candidates, double radius,
                                           const std::vector<ClampCuttingPlanes>& clamps, std::size_t* count,
                                           std::size_t* merged);

// Floating components (join[c] != 0) that continue another candidate (target[c] or join[c])
// across an occlusion gap of at most max_gap (piece_ends.h, ends averaged over `window`) join it:
// the run of a pack hidden in the middle whose far part touches no link. Numbering as above.
std::vector<std::int32_t> joinAcrossGaps(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                         std::size_t components, const std::vector<std::uint8_t>& join,
                                         const std::vector<std::uint8_t>& target, double window, double max_gap,
                                         std::size_t* count, std::size_t* merged);

// Components united in comp_sets, renumbered by their smallest point index.
std::vector<std::int32_t> renumberUnited(const PointCloud& cloud, const std::vector<std::int32_t>& component,
                                         std::size_t components, DisjointSets& comp_sets, std::size_t* count);

// The clamp whose body holds point p (grown by `tolerance` across the harness axis and by
// `axial_tolerance` along it, where the harness leaves the clamp), or -1.
int clampHolding(const std::vector<ClampCuttingPlanes>& clamps, const std::vector<Eigen::AlignedBox3d>& boxes,
                 const Eigen::Vector3d& p, double tolerance, double axial_tolerance);

// Mixed pixels and other points that lie on no surface with their grid neighbours (a plane
// through the neighbours within a few spacings misses them by more than `tolerance(i)`), or have
// fewer than 4 such neighbours in its 5 x 5 cells. Grid clouds only; 1 = outlier. With
// `midpoint_shortcut`, a point within the tolerance of the midpoints of its left and right and of
// its upper and lower neighbours (all within reach) is on a surface without the plane fit: the
// cheap test for the millions of environment points (it keeps a few more points of tightly
// curved surfaces than the plane does).
std::vector<std::uint8_t> surfaceOutliers(const PointCloud& cloud, const std::vector<std::size_t>& points,
                                          const ScanGeometry& geometry, double extra_tolerance,
                                          bool midpoint_shortcut = false);

}  // namespace twin::segmentation
