// A terrestrial laser scanner simulated from a triangle scene (DESIGN.md: "A virtual laser scanner
// ... turns any cell description into scans with ground truth"). One ray per cell of an
// azimuth x elevation grid, as a phase-based TLS sweeps it; holes where nothing is hit; range noise
// growing with range; optional angular jitter; mixed pixels at depth edges; intensity from
// incidence angle and material; RGB from material colour. Every point carries its truth label and
// instance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "twin/core/mesh.h"
#include "twin/core/point_cloud.h"

namespace twin::sim {

struct ScanMaterial {
  Rgb8 color{180, 180, 180};
  double reflectance = 0.5;  // 0..1, diffuse albedo at the scanner's wavelength
};

// One scanned object in the world frame with the truth it stands for.
struct ScanSurface {
  Mesh mesh;
  PointLabel label = PointLabel::kEnvironment;
  std::int32_t instance = -1;  // link index, harness id, clamp id, object id
  ScanMaterial material;
};

// A station: scanner frame x forward (azimuth 0), z up. Rows are elevation steps from the lowest
// elevation upward, columns azimuth steps, as in PTX files.
struct ScannerStation {
  std::string name;
  Eigen::Isometry3d T_world_scanner = Eigen::Isometry3d::Identity();
  double azimuth_min_deg = -180.0;
  double azimuth_max_deg = 180.0;
  double elevation_min_deg = -60.0;
  double elevation_max_deg = 80.0;
  double step_deg = 0.036;  // about 6 mm point spacing at 10 m
  double min_range_m = 0.4;
  double max_range_m = 60.0;

  std::int32_t rows() const;
  std::int32_t cols() const;
};

struct ScannerNoise {
  // sigma(r) = range_sigma_base_m + range_sigma_per_m * r: about 1.5 mm at 10 m, like a phase-based
  // scanner (range noise dominates TLS error at cell distances).
  double range_sigma_base_m = 0.0005;
  double range_sigma_per_m = 0.0001;
  double angular_jitter_deg = 0.0;
  // Mixed pixels: a cell next to a depth jump larger than mixed_pixel_min_jump_m returns, with this
  // probability, a range between foreground and background (the beam footprint straddles both).
  double mixed_pixel_probability = 0.2;
  double mixed_pixel_min_jump_m = 0.05;
  double intensity_sigma = 0.01;
};

struct VirtualScanParams {
  ScannerNoise noise;
  std::uint64_t seed = 1;
  std::int32_t station_index = 0;  // keeps the noise of the stations of one cell independent
  bool noise_free = false;      // exact ranges (for tests of the geometry itself)
};

struct VirtualScanResult {
  PointCloud cloud;  // one ScanGrid; positions in the world frame; labels, instances, rgb, intensity
  std::int64_t rays = 0;
  std::int64_t hits = 0;
  std::int64_t mixed_pixels = 0;
  std::int64_t back_face_hits = 0;  // rays that struck the inside of a mesh
  double seconds = 0.0;       // the whole scan
  double cast_seconds = 0.0;  // of which ray casting
};

class VirtualScanner {
 public:
  explicit VirtualScanner(std::vector<ScanSurface> surfaces);
  ~VirtualScanner();
  VirtualScanner(VirtualScanner&&) noexcept;
  VirtualScanner& operator=(VirtualScanner&&) noexcept;

  // Deterministic for a given seed whatever the thread count (per-cell counter-based noise).
  VirtualScanResult scan(const ScannerStation& station, const VirtualScanParams& params) const;

  const std::vector<ScanSurface>& surfaces() const { return surfaces_; }

 private:
  struct Impl;
  std::vector<ScanSurface> surfaces_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twin::sim
