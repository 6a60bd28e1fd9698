#include "sim/depth_camera.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sim/ray_scene.h"
#include "twin/core/counter_rng.h"

namespace twin::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct PixelHit {
  float range = 0.0f;  // along the unit ray; 0 = no return
  std::int32_t surface = -1;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // world, facing the camera
};

void checkModel(const StereoDepthCameraModel& m) {
  if (m.width < 2 || m.height < 2 || m.width > 8192 || m.height > 8192 || m.native_width < 2) {
    throw std::invalid_argument("stereo depth camera: image size outside 2..8192");
  }
  if (!(m.horizontal_fov_deg > 1.0 && m.horizontal_fov_deg < 170.0)) {
    throw std::invalid_argument("stereo depth camera: horizontal field of view outside 1..170 deg");
  }
  if (!(m.min_depth_m > 0.0 && m.max_depth_m > m.min_depth_m)) {
    throw std::invalid_argument("stereo depth camera: depth range must be 0 < min < max");
  }
  if (!(m.baseline_m > 0.0 && m.disparity_sigma_px >= 0.0 && m.color_sigma >= 0.0 && m.ambient >= 0.0 &&
        m.ambient <= 1.0 && m.flying_pixel_probability >= 0.0 && m.flying_pixel_probability <= 1.0)) {
    throw std::invalid_argument("stereo depth camera: negative noise figure or ambient outside 0..1");
  }
}

}  // namespace

double StereoDepthCameraModel::focalPx() const {
  return 0.5 * width / std::tan(0.5 * horizontal_fov_deg * kDegToRad);
}
double StereoDepthCameraModel::nativeFocalPx() const {
  return 0.5 * native_width / std::tan(0.5 * horizontal_fov_deg * kDegToRad);
}
double StereoDepthCameraModel::depthSigma(double depth_m) const {
  return depth_m * depth_m * disparity_sigma_px / (nativeFocalPx() * baseline_m);
}

struct StereoDepthCamera::Impl {
  RayScene scene;
  explicit Impl(const std::vector<Mesh>& meshes) : scene(meshes) {}
};

StereoDepthCamera::StereoDepthCamera(std::vector<ScanSurface> surfaces, const StereoDepthCameraModel& model)
    : surfaces_(std::move(surfaces)), model_(model) {
  checkModel(model_);
  std::vector<Mesh> meshes;
  meshes.reserve(surfaces_.size());
  for (const ScanSurface& s : surfaces_) meshes.push_back(s.mesh);
  impl_ = std::make_unique<Impl>(meshes);
}

StereoDepthCamera::~StereoDepthCamera() = default;
StereoDepthCamera::StereoDepthCamera(StereoDepthCamera&&) noexcept = default;
StereoDepthCamera& StereoDepthCamera::operator=(StereoDepthCamera&&) noexcept = default;

DepthImageResult StereoDepthCamera::capture(const Eigen::Isometry3d& T_world_camera, const DepthImageParams& params,
                                            const Eigen::Isometry3d& T_report_world) const {
  const auto t0 = std::chrono::steady_clock::now();
  const StereoDepthCameraModel& m = model_;
  const std::int32_t rows = m.height, cols = m.width;
  const double f = m.focalPx();
  const double cx = 0.5 * (cols - 1), cy = 0.5 * (rows - 1);
  const Eigen::Vector3d origin = T_world_camera.translation();
  const Eigen::Matrix3d R = T_world_camera.linear();
  const std::uint64_t key = splitmix64(std::uint64_t(params.station_index) * 0x9E37ull + 0xCA3E7Aull) ^
                            splitmix64(params.stream + 0x51DEull);
  // The unit ray of a pixel in the camera frame: x forward, y left (image u grows right), z up
  // (image v grows down).
  auto cameraRay = [&](std::int32_t r, std::int32_t c) {
    return Eigen::Vector3d(1.0, -(c - cx) / f, -(r - cy) / f).normalized();
  };
  // The ray reaches min/max depth (along x) at range depth / x.
  const double max_range = m.max_depth_m * std::sqrt(1.0 + (cx * cx + cy * cy) / (f * f)) * 1.001;

  std::vector<PixelHit> hits(std::size_t(rows) * std::size_t(cols));
  tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, rows, 4), [&](const auto& range) {
    std::vector<Eigen::Vector3d> dirs(static_cast<std::size_t>(cols));
    std::vector<RayHit> ray(static_cast<std::size_t>(cols));
    for (std::int32_t r = range.begin(); r != range.end(); ++r) {
      for (std::int32_t c = 0; c < cols; ++c) dirs[std::size_t(c)] = R * cameraRay(r, c);
      impl_->scene.castBatch(origin, dirs.data(), dirs.size(), 0.0, max_range, ray.data());
      for (std::int32_t c = 0; c < cols; ++c) {
        const RayHit& h = ray[std::size_t(c)];
        if (!h.hit || h.back_face) continue;
        const double depth = h.distance * cameraRay(r, c).x();
        if (depth < m.min_depth_m || depth > m.max_depth_m) continue;
        if (std::abs(h.normal.dot(dirs[std::size_t(c)])) < m.min_cos_incidence) continue;
        PixelHit& out = hits[std::size_t(r) * cols + c];
        out.range = float(h.distance);
        out.surface = h.object;
        out.normal = h.normal.cast<float>();
      }
    }
  });

  // Row-major point order; a prefix sum over rows lets pass 2 fill the cloud in parallel.
  std::vector<std::int64_t> first(std::size_t(rows) + 1, 0);
  for (std::int32_t r = 0; r < rows; ++r) {
    std::int64_t n = 0;
    for (std::int32_t c = 0; c < cols; ++c) n += hits[std::size_t(r) * cols + c].range > 0.0f;
    first[std::size_t(r) + 1] = first[std::size_t(r)] + n;
  }
  DepthImageResult result;
  PointCloud& cloud = result.cloud;
  PointAttributes attributes;
  attributes.colors = attributes.grid_index = attributes.labels = attributes.instances = true;
  cloud.resize(std::size_t(first.back()), attributes);
  ScanGrid grid;
  grid.rows = rows;
  grid.cols = cols;
  grid.T_world_scanner = T_report_world * T_world_camera;
  grid.cell_to_point.assign(std::size_t(rows) * std::size_t(cols), ScanGrid::kEmpty);
  std::vector<std::int64_t> flying(std::size_t(rows), 0);
  const Eigen::Vector3d light = m.light_direction.normalized();

  tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, rows, 4), [&](const auto& range) {
    for (std::int32_t r = range.begin(); r != range.end(); ++r) {
      std::int64_t k = first[std::size_t(r)];
      for (std::int32_t c = 0; c < cols; ++c) {
        const std::size_t cell = std::size_t(r) * cols + c;
        const PixelHit& h = hits[cell];
        if (h.range <= 0.0f) continue;
        const Eigen::Vector3d ray_cam = cameraRay(r, c);
        double depth = h.range * ray_cam.x();
        CounterRng rng(params.seed, key ^ (std::uint64_t(cell) * 8 + 1));
        bool is_flying = false;
        if (!params.noise_free) {
          if (m.flying_pixel_probability > 0.0) {
            // The stereo window straddles a depth edge: the match lands between the two depths.
            double jump = 0.0, other = depth;
            const std::int32_t nr[4] = {r - 1, r + 1, r, r};
            const std::int32_t nc[4] = {c, c, c - 1, c + 1};
            for (int n = 0; n < 4; ++n) {
              if (nr[n] < 0 || nr[n] >= rows || nc[n] < 0 || nc[n] >= cols) continue;
              const PixelHit& nb = hits[std::size_t(nr[n]) * cols + nc[n]];
              if (nb.range <= 0.0f) continue;
              const double d = nb.range * cameraRay(nr[n], nc[n]).x();
              if (std::abs(d - depth) > jump) {
                jump = std::abs(d - depth);
                other = d;
              }
            }
            if (jump > m.flying_pixel_min_jump_m && rng.uniform() < m.flying_pixel_probability) {
              depth += (0.2 + 0.6 * rng.uniform()) * (other - depth);
              is_flying = true;
            }
          }
          depth += rng.normal() * m.depthSigma(depth);
        }
        const Eigen::Vector3d world = origin + R * ray_cam * (depth / ray_cam.x());
        const std::size_t i = std::size_t(k++);
        cloud.positions[i] = (T_report_world * world).cast<float>();
        const ScanSurface& surface = surfaces_[std::size_t(h.surface)];
        const double shade = m.ambient + (1.0 - m.ambient) * std::max(0.0, h.normal.cast<double>().dot(light));
        for (int ch = 0; ch < 3; ++ch) {
          double v = surface.material.color[std::size_t(ch)] * shade;
          if (!params.noise_free) v += rng.normal() * m.color_sigma;
          cloud.colors[i][std::size_t(ch)] = std::uint8_t(std::clamp(std::lround(v), 0L, 255L));
        }
        cloud.scan_index[i] = 0;
        cloud.row[i] = r;
        cloud.col[i] = c;
        cloud.label[i] = is_flying ? std::int32_t(PointLabel::kNoise) : std::int32_t(surface.label);
        cloud.instance[i] = is_flying ? -1 : surface.instance;
        grid.cell_to_point[cell] = std::int32_t(i);
        flying[std::size_t(r)] += is_flying;
      }
    }
  });
  for (std::int64_t n : flying) result.flying_pixels += n;
  cloud.scans.push_back(std::move(grid));
  result.pixels = std::int64_t(rows) * cols;
  result.valid = std::int64_t(cloud.size());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

Eigen::Isometry3d cameraLookingAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d x = (target - position).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(x.dot(up)) > 0.999) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d y = up.cross(x).normalized();  // left
  const Eigen::Vector3d z = x.cross(y);                 // image up
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

}  // namespace twin::sim
