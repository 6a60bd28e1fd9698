// Vectors, matrices and poses as JSON for the files and reports the app writes (docs/files.md):
// T_world_* as 16 row-major numbers, readable poses as {xyz, rpy_deg}.
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace twin::app {

// `v` rounded to `digits` significant digits (what a person reads in `twin info`, or what keeps
// 90 deg from printing as 89.99999999999999); |v| < 1e-12 and -0 become 0. digits 0: v as it is.
double roundSignificant(double v, int digits);

nlohmann::ordered_json vec3Json(const Eigen::Vector3d& v, int digits = 0);
nlohmann::ordered_json matrixJson(const Eigen::Isometry3d& T);
// {xyz: [m], rpy_deg: [roll, pitch, yaw]} in URDF's fixed-axis convention.
nlohmann::ordered_json poseJson(const Eigen::Isometry3d& T, int digits = 0);

}  // namespace twin::app
