#include "sim/virtual_scanner.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "sim/ray_scene.h"
#include "twin/core/counter_rng.h"
#include "twin/core/error.h"

namespace twin::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// What one grid cell saw before noise.
struct CellHit {
  float range = 0.0f;  // 0 = no return
  std::int32_t surface = -1;
  float cos_incidence = 0.0f;
  bool back_face = false;
};

Eigen::Vector3d beamDirection(double azimuth, double elevation) {
  const double ce = std::cos(elevation);
  return {ce * std::cos(azimuth), ce * std::sin(azimuth), std::sin(elevation)};
}

std::int32_t stepsBetween(double lo_deg, double hi_deg, double step_deg) {
  return std::int32_t(std::floor((hi_deg - lo_deg) / step_deg + 1e-9)) + 1;
}

void checkStation(const ScannerStation& s) {
  auto bad = [&](const std::string& field, const std::string& expected, double found) {
    throw InputError("station " + s.name, "", field, expected, std::to_string(found));
  };
  if (!(s.step_deg > 1e-4 && s.step_deg <= 10.0)) bad("step_deg", "0.0001..10", s.step_deg);
  if (!(s.azimuth_max_deg > s.azimuth_min_deg) || s.azimuth_max_deg - s.azimuth_min_deg > 360.0 + 1e-9)
    bad("azimuth_max_deg", "above azimuth_min_deg, span <= 360", s.azimuth_max_deg);
  if (!(s.elevation_max_deg > s.elevation_min_deg) || s.elevation_min_deg < -90.0 ||
      s.elevation_max_deg > 90.0)
    bad("elevation_max_deg", "above elevation_min_deg, within -90..90", s.elevation_max_deg);
  if (!(s.min_range_m >= 0.0 && s.max_range_m > s.min_range_m)) bad("max_range_m", "> min_range_m", s.max_range_m);
  if (!s.T_world_scanner.matrix().allFinite()) bad("pose", "finite numbers", 0.0);
  const double cells = double(s.rows()) * double(s.cols());
  if (cells > 4.0e8) bad("step_deg", "a grid of at most 4e8 cells", cells);
}

}  // namespace

std::int32_t ScannerStation::rows() const {
  return stepsBetween(elevation_min_deg, elevation_max_deg, step_deg);
}
std::int32_t ScannerStation::cols() const {
  // A full 360 deg sweep must not sample azimuth -180 and +180 twice.
  const double span = azimuth_max_deg - azimuth_min_deg;
  const std::int32_t n = stepsBetween(azimuth_min_deg, azimuth_max_deg, step_deg);
  return (span >= 360.0 - 1e-9 && n > 1) ? n - 1 : n;
}

struct VirtualScanner::Impl {
  RayScene scene;
  explicit Impl(const std::vector<Mesh>& meshes) : scene(meshes) {}
};

VirtualScanner::VirtualScanner(std::vector<ScanSurface> surfaces) : surfaces_(std::move(surfaces)) {
  std::vector<Mesh> meshes;
  meshes.reserve(surfaces_.size());
  for (const ScanSurface& s : surfaces_) meshes.push_back(s.mesh);
  impl_ = std::make_unique<Impl>(meshes);
}

VirtualScanner::~VirtualScanner() = default;
VirtualScanner::VirtualScanner(VirtualScanner&&) noexcept = default;
VirtualScanner& VirtualScanner::operator=(VirtualScanner&&) noexcept = default;

VirtualScanResult VirtualScanner::scan(const ScannerStation& station,
                                       const VirtualScanParams& params) const {
  checkStation(station);
  const auto t0 = std::chrono::steady_clock::now();
  const std::int32_t rows = station.rows();
  const std::int32_t cols = station.cols();
  const ScannerNoise& noise = params.noise;
  const Eigen::Vector3d origin = station.T_world_scanner.translation();
  const Eigen::Matrix3d R = station.T_world_scanner.linear();
  // Stream key per station: distinct stations with one seed get independent noise.
  const std::uint64_t station_key = splitmix64(std::uint64_t(params.station_index) + 0x5CA11E5ull);

  // Pass 1: cast one ray per cell. Cells are stored column-major (col * rows + row), the PTX order.
  std::vector<CellHit> cells(std::size_t(rows) * std::size_t(cols));
  tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, cols, 4), [&](const auto& range) {
    std::vector<Eigen::Vector3d> dirs(static_cast<std::size_t>(rows));
    std::vector<RayHit> hits(static_cast<std::size_t>(rows));
    for (std::int32_t c = range.begin(); c != range.end(); ++c) {
      const double az = (station.azimuth_min_deg + c * station.step_deg) * kDegToRad;
      for (std::int32_t r = 0; r < rows; ++r) {
        const std::size_t cell = std::size_t(c) * rows + r;
        double el = (station.elevation_min_deg + r * station.step_deg) * kDegToRad;
        double a = az;
        if (!params.noise_free && noise.angular_jitter_deg > 0.0) {
          CounterRng rng(params.seed, station_key ^ (cell * 4 + 1));
          a += rng.normal() * noise.angular_jitter_deg * kDegToRad;
          el += rng.normal() * noise.angular_jitter_deg * kDegToRad;
        }
        dirs[std::size_t(r)] = R * beamDirection(a, el);
      }
      // One column is a fan of neighbouring beams from one point: cast it as coherent packets.
      impl_->scene.castBatch(origin, dirs.data(), dirs.size(), station.min_range_m, station.max_range_m, hits.data());
      for (std::int32_t r = 0; r < rows; ++r) {
        const RayHit& hit = hits[std::size_t(r)];
        if (!hit.hit) continue;
        CellHit& out = cells[std::size_t(c) * rows + r];
        out.range = float(hit.distance);
        out.surface = hit.object;
        out.cos_incidence = float(std::abs(hit.normal.dot(dirs[std::size_t(r)])));
        out.back_face = hit.back_face;
      }
    }
  });

  const double cast_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Every returned cell becomes one point, in PTX order (column by column): a prefix sum over the
  // columns tells each column where its points go, so pass 2 fills the cloud in parallel and the
  // result does not depend on scheduling.
  std::vector<std::int64_t> first_point(std::size_t(cols) + 1, 0);
  for (std::int32_t c = 0; c < cols; ++c) {
    std::int64_t n = 0;
    for (std::int32_t r = 0; r < rows; ++r) n += cells[std::size_t(c) * rows + r].range > 0.0f;
    first_point[std::size_t(c) + 1] = first_point[std::size_t(c)] + n;
  }
  const std::int64_t hits = first_point.back();
  if (hits > std::int64_t(std::numeric_limits<std::int32_t>::max())) {
    throw InputError("station " + station.name, "", "grid", "fewer than 2^31 returns", std::to_string(hits));
  }

  VirtualScanResult result;
  PointCloud& cloud = result.cloud;
  PointAttributes attributes;
  attributes.colors = attributes.intensity = attributes.grid_index = attributes.labels = attributes.instances = true;
  cloud.resize(std::size_t(hits), attributes);
  ScanGrid grid;
  grid.rows = rows;
  grid.cols = cols;
  grid.T_world_scanner = station.T_world_scanner;
  grid.cell_to_point.assign(std::size_t(rows) * std::size_t(cols), ScanGrid::kEmpty);
  std::vector<std::int64_t> mixed_per_col(std::size_t(cols), 0), back_per_col(std::size_t(cols), 0);

  // Pass 2: noise, mixed pixels, attributes. Each cell reads only pass-1 data.
  tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, cols, 4), [&](const auto& range) {
    for (std::int32_t c = range.begin(); c != range.end(); ++c) {
      const double az = (station.azimuth_min_deg + c * station.step_deg) * kDegToRad;
      std::int64_t k = first_point[std::size_t(c)];
      for (std::int32_t r = 0; r < rows; ++r) {
        const std::size_t cell = std::size_t(c) * rows + r;
        const CellHit& h = cells[cell];
        if (h.range <= 0.0f) continue;
        const ScanSurface& surface = surfaces_[std::size_t(h.surface)];
        CounterRng rng(params.seed, station_key ^ (cell * 4 + 2));
        double range = h.range;
        bool mixed = false;
        if (!params.noise_free) {
          if (noise.mixed_pixel_probability > 0.0) {
            // The deepest jump to a 4-neighbour decides whether the footprint straddles an edge.
            double jump = 0.0;
            const std::int32_t nr[4] = {r - 1, r + 1, r, r};
            const std::int32_t nc[4] = {c, c, c - 1, c + 1};
            double other = range;
            for (int n = 0; n < 4; ++n) {
              if (nr[n] < 0 || nr[n] >= rows || nc[n] < 0 || nc[n] >= cols) continue;
              const CellHit& nb = cells[std::size_t(nc[n]) * rows + nr[n]];
              if (nb.range <= 0.0f) continue;
              const double d = std::abs(double(nb.range) - range);
              if (d > jump) {
                jump = d;
                other = nb.range;
              }
            }
            if (jump > noise.mixed_pixel_min_jump_m && rng.uniform() < noise.mixed_pixel_probability) {
              const double w = 0.15 + 0.7 * rng.uniform();
              range = range + w * (other - range);
              mixed = true;
            }
          }
          range += rng.normal() * (noise.range_sigma_base_m + noise.range_sigma_per_m * range);
        }
        double el = (station.elevation_min_deg + r * station.step_deg) * kDegToRad;
        double a = az;
        if (!params.noise_free && noise.angular_jitter_deg > 0.0) {
          // Same jitter as the cast: the point lies on the ray that was actually fired.
          CounterRng jitter(params.seed, station_key ^ (cell * 4 + 1));
          a += jitter.normal() * noise.angular_jitter_deg * kDegToRad;
          el += jitter.normal() * noise.angular_jitter_deg * kDegToRad;
        }
        const Eigen::Vector3d dir = R * beamDirection(a, el);
        const std::size_t i = std::size_t(k++);
        cloud.positions[i] = (origin + range * dir).cast<float>();
        // Lambertian return with a mild range falloff; TLS intensity is normalised to 0..1.
        const double cosi = h.cos_incidence;
        double intensity = surface.material.reflectance * (0.25 + 0.75 * cosi) /
                           (1.0 + (range / 80.0) * (range / 80.0));
        if (!params.noise_free) intensity += rng.normal() * noise.intensity_sigma;
        cloud.intensity[i] = float(std::clamp(intensity, 0.0, 1.0));
        const double shade = 0.55 + 0.45 * cosi;
        for (int ch = 0; ch < 3; ++ch) {
          cloud.colors[i][std::size_t(ch)] =
              std::uint8_t(std::clamp(std::lround(surface.material.color[std::size_t(ch)] * shade), 0L, 255L));
        }
        cloud.scan_index[i] = 0;
        cloud.row[i] = r;
        cloud.col[i] = c;
        cloud.label[i] = mixed ? std::int32_t(PointLabel::kNoise) : std::int32_t(surface.label);
        cloud.instance[i] = mixed ? -1 : surface.instance;
        grid.cell_to_point[std::size_t(r) * cols + c] = std::int32_t(i);
        mixed_per_col[std::size_t(c)] += mixed;
        back_per_col[std::size_t(c)] += h.back_face;
      }
    }
  });
  for (std::int32_t c = 0; c < cols; ++c) {
    result.mixed_pixels += mixed_per_col[std::size_t(c)];
    result.back_face_hits += back_per_col[std::size_t(c)];
  }
  cloud.scans.push_back(std::move(grid));
  result.rays = std::int64_t(rows) * cols;
  result.hits = hits;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.cast_seconds = cast_seconds;
  return result;
}

}  // namespace twin::sim
