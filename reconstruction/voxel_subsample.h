// One real scan point per voxel. The fit works on a thinned scan so that dense patches near a
// station do not outweigh far links, and so that each ICP iteration stays cheap. Keeping an actual
// point (the lowest index in its voxel) instead of a voxel centroid keeps the point's station, so
// the visibility test of the fit still knows who saw it, and never invents a point between a link
// edge and the background.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace twin {

// Indices (ascending) of the kept points: the lowest index of every occupied voxel of edge
// `voxel_m` (a grid anchored at the origin). Non-finite points are never kept.
// Throws InternalError if voxel_m is not positive.
std::vector<std::size_t> voxelSubsample(const std::vector<Eigen::Vector3f>& points, double voxel_m);

}  // namespace twin
