#include "twin/app/internal/json_geometry.h"

#include <cmath>

#include "twin/core/config_node.h"

namespace twin::app {

using json = nlohmann::ordered_json;

double roundSignificant(double v, int digits) {
  if (digits <= 0 || !std::isfinite(v)) return v;
  if (std::abs(v) < 1e-12) return 0.0;
  const double scale = std::pow(10.0, digits - 1 - int(std::floor(std::log10(std::abs(v)))));
  const double r = std::round(v * scale) / scale;
  if (!std::isfinite(r)) return v;
  return r == 0.0 ? 0.0 : r;
}

json vec3Json(const Eigen::Vector3d& v, int digits) {
  return json::array({roundSignificant(v.x(), digits), roundSignificant(v.y(), digits), roundSignificant(v.z(), digits)});
}

json matrixJson(const Eigen::Isometry3d& T) {
  json m = json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m.push_back(T.matrix()(r, c));
  }
  return m;
}

json poseJson(const Eigen::Isometry3d& T, int digits) {
  const Eigen::Vector3d rpy = rpyFromRotation(T.linear()) * 180.0 / M_PI;
  return {{"xyz", vec3Json(T.translation(), digits)}, {"rpy_deg", vec3Json(rpy, digits)}};
}

}  // namespace twin::app
