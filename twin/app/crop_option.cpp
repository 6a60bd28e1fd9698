#include "twin/app/crop_option.h"

#include <cmath>

#include "twin/core/error.h"

namespace twin::app {

CropRegion cropFromOptions(const std::vector<double>& box, const std::vector<double>& sphere) {
  for (double v : box) {
    if (!std::isfinite(v)) throw InputError("command line", "--crop-box", "value", "finite numbers", "a non-finite value");
  }
  for (double v : sphere) {
    if (!std::isfinite(v)) throw InputError("command line", "--crop-sphere", "value", "finite numbers", "a non-finite value");
  }
  if (!box.empty() && !sphere.empty()) {
    throw InputError("command line", "--crop-box/--crop-sphere", "crop", "at most one crop", "both");
  }
  if (!box.empty()) {
    if (box.size() != 6) {
      throw InputError("command line", "--crop-box", "values", "6 numbers (min xyz, max xyz)",
                       std::to_string(box.size()) + " numbers");
    }
    const Eigen::Vector3d lo(box[0], box[1], box[2]), hi(box[3], box[4], box[5]);
    if ((hi.array() < lo.array()).any()) {
      throw InputError("command line", "--crop-box", "max", "max >= min on every axis", "max < min");
    }
    return CropRegion::makeBox(lo, hi);
  }
  if (!sphere.empty()) {
    if (sphere.size() != 4) {
      throw InputError("command line", "--crop-sphere", "values", "4 numbers (centre xyz, radius)",
                       std::to_string(sphere.size()) + " numbers");
    }
    if (!(sphere[3] > 0)) throw InputError("command line", "--crop-sphere", "radius", "> 0", std::to_string(sphere[3]));
    return CropRegion::makeSphere(Eigen::Vector3d(sphere[0], sphere[1], sphere[2]), sphere[3]);
  }
  return CropRegion::none();
}

}  // namespace twin::app
