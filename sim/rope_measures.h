// What is measured on a rope's node polyline: the strain of each link against its rest length and
// the bend radius at each interior node. The bend radius is the circumradius of three consecutive
// nodes, R = |AB| |BC| |CA| / (4 area(ABC)): exact for nodes on a circle, infinite on a straight
// line. A dress pack's rule of thumb is R >= 10 diameters (bendRadiusLimit).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin::sim {

// (|x[i+1] - x[i]| / rest) - 1 per link.
std::vector<double> linkStrains(const std::vector<Eigen::Vector3d>& nodes, double rest_link_length_m);

// Per node: infinity at the two ends and where three nodes are collinear.
std::vector<double> bendRadii(const std::vector<Eigen::Vector3d>& nodes);

// limit_m > 0: that; else diameters x (2 x radius).
double bendRadiusLimit(double radius_m, double limit_m, double diameters = 10.0);

}  // namespace twin::sim
