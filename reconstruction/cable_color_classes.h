// Which cable a candidate point belongs to, by colour (cable-description-before-after Sec. 4,
// eq. 4): the Euclidean distance in RGB between the point's colour and each cable's target colour,
//   d_i = sqrt((R_i - R_t)^2 + (G_i - G_t)^2 + (B_i - B_t)^2),
// selects the point when it is below the cable's tolerance.
#pragma once

#include <string>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin {

struct CableColorTarget {
  std::string name;
  Rgb8 color{0, 0, 0};
  // 8-bit RGB units. Shading darkens a cable's flanks (a flank lit at 60 % of a blue
  // (35, 70, 200) lies about 85 away from it), so the tolerance covers the light falloff.
  double tolerance = 90.0;
  // The cable's radius when known (m; 0: estimated from its points). Not used for the classes;
  // the centerline keeps it.
  double radius_m = 0.0;
};

// Eq. 4 in 8-bit units.
double colorDistance(const Rgb8& a, const Rgb8& b);

// For every target, the candidates (indices into `colors`, in the order given) within its
// tolerance. A point within the tolerance of several targets goes to the nearest colour (ties:
// the first target), so classes never share a point.
std::vector<std::vector<std::size_t>> classifyByColor(const std::vector<Rgb8>& colors,
                                                      const std::vector<std::size_t>& candidates,
                                                      const std::vector<CableColorTarget>& targets);

}  // namespace twin
