// A cutting plane of the segmentation (harness-reconstruction-from-tls, Sec. 4.2 Fig. 6a and
// Sec. 4.3 Fig. 7b): the plane spanned by an x and a y axis through a point; z = x cross y is its
// normal. Points are sliced by the sign of their signed distance along z.
#pragma once

#include <Eigen/Core>

namespace twin {

struct CuttingPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // on the plane (world frame)
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();  // unit, in the plane
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();  // unit, in the plane, orthogonal to x
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, x cross y

  // Positive on the side the normal points to (metres).
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p - point); }
};

}  // namespace twin
