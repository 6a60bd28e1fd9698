// Link-point removal (harness-reconstruction-from-tls, Sec. 3 and Fig. 4d/e): once the link CAD
// models are posed at the fitted state, every scan point within a neighbour distance (the paper
// uses 3 cm) of a posed link surface is a link point; the rest are the candidate points for the
// wire harnesses (and clamps, stands, ...). The nearest link of every point is kept too: Sec. 4.1
// groups the candidates by their nearest link.
//
// Distances are exact point-to-triangle distances (Ericson 5.1.5, twin/core/closest_point.h) to
// the posed link meshes (visual, collision where there is no visual), found with a bounding-volume
// hierarchy over all posed triangles and a best-first, pruned descent.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "twin/core/mesh.h"
#include "twin/core/point_cloud.h"
#include "twin/core/robot_model.h"

namespace twin {

struct LinkPointRemovalParams {
  double link_distance_m = 0.03;  // Sec. 3: points within 3 cm of a fitted link surface are removed
  // Distances are only resolved up to this range: a point farther from every link gets
  // distance_m = +infinity and nearest_link = -1. Keeps far environment points (most of a TLS scan)
  // at the cost of one box test. Must be >= link_distance_m; segmentation (Sec. 4.1) wants the
  // nearest link of candidates up to its own threshold, so set it to that.
  double max_distance_m = 0.5;
};

struct LinkPointRemovalResult {
  std::vector<std::uint8_t> is_link_point;  // 1 = within link_distance_m of a link surface
  std::vector<float> distance_m;            // to the nearest posed link surface; +inf beyond max
  std::vector<std::int32_t> nearest_link;   // link index of the robot model; -1 beyond max
  std::size_t link_points = 0;
  std::size_t candidate_points = 0;
  std::size_t triangles = 0;  // posed triangles searched
  double seconds = 0.0;       // wall time of the whole classification (diagnostic only)
};

// One posed triangle soup of all links, world frame, each triangle tagged with its link.
struct PosedLinkSurfaces {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::int32_t> triangle_link;
};
PosedLinkSurfaces poseLinkSurfaces(const RobotModel& robot,
                                   const std::vector<Eigen::Isometry3d>& T_world_links);

// Classifies every point of `cloud` against the robot posed at (T_world_base, q).
// Throws InternalError if q.size() != robot.dof() or the parameters are not positive.
LinkPointRemovalResult removeLinkPoints(const PointCloud& cloud, const RobotModel& robot,
                                        const Eigen::Isometry3d& T_world_base,
                                        const Eigen::VectorXd& q,
                                        const LinkPointRemovalParams& params = {});

// The same against already posed surfaces (several robots: append their soups).
LinkPointRemovalResult removeLinkPoints(const PointCloud& cloud, const PosedLinkSurfaces& surfaces,
                                        const LinkPointRemovalParams& params = {});

// The candidate cloud (Fig. 4e): the points that are not link points, with every attribute, and
// the scan grids rebuilt for them.
PointCloud candidatePoints(const PointCloud& cloud, const LinkPointRemovalResult& result);

}  // namespace twin
