#include "sim/rope_measures.h"

#include <Eigen/Geometry>
#include <limits>

namespace twin::sim {

std::vector<double> linkStrains(const std::vector<Eigen::Vector3d>& nodes, double rest) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) out.push_back((nodes[i + 1] - nodes[i]).norm() / rest - 1.0);
  return out;
}

std::vector<double> bendRadii(const std::vector<Eigen::Vector3d>& nodes) {
  std::vector<double> out(nodes.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
    const Eigen::Vector3d ab = nodes[i] - nodes[i - 1], bc = nodes[i + 1] - nodes[i], ca = nodes[i - 1] - nodes[i + 1];
    const double twice_area = ab.cross(bc).norm();
    if (twice_area > 0.0) out[i] = ab.norm() * bc.norm() * ca.norm() / (2.0 * twice_area);
  }
  return out;
}

double bendRadiusLimit(double radius_m, double limit_m, double diameters) {
  return limit_m > 0.0 ? limit_m : diameters * 2.0 * radius_m;
}

}  // namespace twin::sim
