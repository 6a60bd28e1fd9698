// A close-range stereo depth camera with a colour sensor, like the Intel RealSense D405 that
// cable-description-before-after (Sec. 3) moves along an assembly board. A pinhole image of
// width x height pixels; the depth of every pixel comes from one ray cast into the scene. Stereo
// triangulation makes the depth noise grow with the square of the depth:
//   sigma_z(z) = z^2 * disparity_sigma_px / (f_px * baseline_m)
// (f_px at the native resolution where the disparity is matched). Pixels next to a depth jump may
// return a depth between foreground and background (flying pixels). Colour is the material colour
// lit by the room (ambient plus a Lambertian light from `light_direction`), so the same surface
// looks the same from every station, plus 8-bit sensor noise.
//
// Camera frame as the scanner stations of sim/virtual_scanner.h: x forward (the optical axis),
// y left, z up in the image.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/virtual_scanner.h"
#include "twin/core/point_cloud.h"

namespace twin::sim {

struct StereoDepthCameraModel {
  std::int32_t width = 424;   // output image (the D405 streams 424 x 240 .. 1280 x 720)
  std::int32_t height = 240;
  double horizontal_fov_deg = 87.0;  // D405 depth field of view 87 x 58 deg
  double min_depth_m = 0.07;
  double max_depth_m = 0.5;
  double baseline_m = 0.018;          // D405 stereo baseline
  double disparity_sigma_px = 0.08;   // sub-pixel matching noise at the native width
  std::int32_t native_width = 1280;
  double flying_pixel_probability = 0.1;
  double flying_pixel_min_jump_m = 0.004;
  double min_cos_incidence = 0.1;     // grazing surfaces give no stereo match
  double color_sigma = 2.0;           // 8-bit levels
  double ambient = 0.6;               // share of the colour lit from everywhere
  Eigen::Vector3d light_direction = Eigen::Vector3d::UnitZ();  // towards the room light

  double focalPx() const;        // at the output width
  double nativeFocalPx() const;  // at the native width
  double depthSigma(double depth_m) const;
};

struct DepthImageParams {
  std::uint64_t seed = 1;
  std::int32_t station_index = 0;  // keeps the noise of the stations of one run independent
  std::uint64_t stream = 0;        // another independent stream (the "after" pass of a run)
  bool noise_free = false;
};

struct DepthImageResult {
  PointCloud cloud;  // world frame; colours, grid (rows = image rows), labels and instances
  std::int64_t pixels = 0;
  std::int64_t valid = 0;
  std::int64_t flying_pixels = 0;
  double seconds = 0.0;
};

class StereoDepthCamera {
 public:
  // Throws std::invalid_argument for a model with a non-positive size, field of view or depth range.
  StereoDepthCamera(std::vector<ScanSurface> surfaces, const StereoDepthCameraModel& model);
  ~StereoDepthCamera();
  StereoDepthCamera(StereoDepthCamera&&) noexcept;
  StereoDepthCamera& operator=(StereoDepthCamera&&) noexcept;

  // One depth image from `T_world_camera`, every valid pixel a point. `T_report_world` maps the
  // points before they are stored (identity: world frame), e.g. into the frame a robot believes
  // the camera is in. Deterministic for a seed whatever the thread count.
  DepthImageResult capture(const Eigen::Isometry3d& T_world_camera, const DepthImageParams& params,
                           const Eigen::Isometry3d& T_report_world = Eigen::Isometry3d::Identity()) const;

  const StereoDepthCameraModel& model() const { return model_; }

 private:
  struct Impl;
  std::vector<ScanSurface> surfaces_;
  StereoDepthCameraModel model_;
  std::unique_ptr<Impl> impl_;
};

// The camera pose at `position` looking at `target`, image up as close to world +z as the view
// allows (world +y when looking straight down).
Eigen::Isometry3d cameraLookingAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target);

}  // namespace twin::sim
