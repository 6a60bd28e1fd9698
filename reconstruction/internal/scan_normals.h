// Surface normals of the articulated fit's scan points, for its normal-agreement test
// (chain_refinement.h): a floor or table point beside a link's foot lies within the trim of the
// foot's side faces, and only its normal (up, against the faces' horizontal ones) tells that it is
// not the foot. Each normal is the least-variance axis of the point's k nearest neighbours
// (principal component analysis); zero where they span no surface (a line, a blob: smallest
// variance above max_variance_ratio of the middle one), so that such points keep every match.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace twin::fit {

std::vector<Eigen::Vector3d> scanNormals(const std::vector<Eigen::Vector3d>& points, std::size_t k = 12,
                                         double max_variance_ratio = 0.3);

}  // namespace twin::fit
