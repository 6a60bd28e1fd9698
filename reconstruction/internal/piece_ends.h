// The ends of an elongated piece of harness points, and whether two pieces continue each other
// across a gap: one harness that a link, clamp, another harness or an object of the cell hid in
// between (the occlusions of harness-reconstruction-from-tls, Sec. 1). Used by segmentation to
// join a pack's pieces. Internal to reconstruction/.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin::segmentation {

// Where the piece stops along its first principal axis (the centroid of its points within
// `window` of each extreme) and that axis pointing out of each end. The whole piece's axis, not a
// local one: a piece is often fringed at its ends by points of a harness crossing it. Not
// elongated (no ends): fewer than 3 points, shorter than 4 windows, or the variance across more
// than half the variance along.
struct PieceEnds {
  bool elongated = false;
  Eigen::Vector3d point[2];
  Eigen::Vector3d outward[2];
};
PieceEnds pieceEnds(const PointCloud& cloud, const std::vector<std::size_t>& points, double window);

// An end of each within max_gap of the other's, each leaving towards the other within 45 degrees.
bool piecesContinue(const PieceEnds& a, const PieceEnds& b, double max_gap);

}  // namespace twin::segmentation
