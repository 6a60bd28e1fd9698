// --crop-box / --crop-sphere on the command line -> CropRegion.
#pragma once

#include <string>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin::app {

// box: 6 numbers min_x,min_y,min_z,max_x,max_y,max_z (metres); sphere: x,y,z,radius. At most one of
// them may be non-empty. Throws InputError naming the option.
CropRegion cropFromOptions(const std::vector<double>& box, const std::vector<double>& sphere);

}  // namespace twin::app
