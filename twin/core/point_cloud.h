// Point clouds as scanners deliver them: positions in the world (registered scan) frame, optional
// colour and intensity, and for grid scans (PTX, the virtual scanner) the scan, row and column of
// every point, so that the structure of a TLS scan (one ray per grid cell, holes where nothing was
// hit) survives every stage.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace twin {

using Rgb8 = std::array<std::uint8_t, 3>;

// Per-point labels written to segmentation.ply and the virtual scanner's truth (DESIGN.md).
enum class PointLabel : std::int32_t {
  kUnknown = -1,
  kEnvironment = 0,
  kLink = 1,
  kStaticHarness = 2,
  kDynamicHarness = 3,
  kClamp = 4,
  kNoise = 5,
};
const char* toString(PointLabel label);

// One scanner station: its grid and where it stood. Grid cells are indexed row-major,
// cell = row * cols + col; row 0 is the first row of the file (PTX: the first point of each column).
struct ScanGrid {
  static constexpr std::int32_t kEmpty = -1;

  std::int32_t rows = 0;
  std::int32_t cols = 0;
  Eigen::Isometry3d T_world_scanner = Eigen::Isometry3d::Identity();
  // rows*cols entries: index into the cloud, or kEmpty. Empty vector = not built.
  std::vector<std::int32_t> cell_to_point;

  // The file's registration when it is not rigid (PTX matrices may scale, as PDAL's
  // multiple-and-transform.ptx does): points were mapped to the world with it, and
  // T_world_scanner holds its rigid part (rotation of the polar decomposition, same translation).
  // Empty for rigid registrations, where T_world_scanner is the whole story.
  std::optional<Eigen::Affine3d> registration;

  // The map from scanner to world coordinates that the points went through.
  Eigen::Affine3d worldFromScanner() const {
    return registration ? *registration : Eigen::Affine3d(T_world_scanner.matrix());
  }
  std::int64_t cellCount() const { return std::int64_t(rows) * cols; }
  std::int32_t pointAt(std::int32_t row, std::int32_t col) const {
    return cell_to_point[std::size_t(row) * std::size_t(cols) + std::size_t(col)];
  }
};

// Axis-aligned box or sphere applied while reading, so that a huge file can be cropped to the cell
// without holding it.
struct CropRegion {
  enum class Kind { kNone, kBox, kSphere };
  Kind kind = Kind::kNone;
  Eigen::AlignedBox3d box;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;

  static CropRegion none() { return {}; }
  static CropRegion makeBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max);
  static CropRegion makeSphere(const Eigen::Vector3d& center, double radius);
  bool contains(const Eigen::Vector3f& p) const;
  bool active() const { return kind != Kind::kNone; }
};

// Which optional attributes a cloud (or a file) carries. grid_index = scan_index, row and col.
struct PointAttributes {
  bool colors = false;
  bool intensity = false;
  bool grid_index = false;
  bool labels = false;
  bool instances = false;
  bool operator==(const PointAttributes&) const = default;
};

// Structure of arrays. Optional attributes are either empty or have size() entries.
struct PointCloud {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb8> colors;
  std::vector<float> intensity;  // as the file gives it (PTX: 0..1)
  std::vector<std::int32_t> scan_index;  // index into scans
  std::vector<std::int32_t> row;
  std::vector<std::int32_t> col;
  std::vector<std::int32_t> label;     // PointLabel values
  std::vector<std::int32_t> instance;  // link index or harness id
  std::vector<ScanGrid> scans;

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
  bool hasColors() const { return !colors.empty(); }
  bool hasIntensity() const { return !intensity.empty(); }
  bool hasGridIndex() const { return !scan_index.empty(); }
  bool hasLabels() const { return !label.empty(); }
  bool hasInstances() const { return !instance.empty(); }

  PointAttributes attributes() const;
  // Resizes positions and exactly the attributes named (the others become empty). New attribute
  // entries are zero; new positions are left for the caller to fill (no extra pass over memory).
  // Keeps capacity, so chunked readers reuse their buffers.
  void resize(std::size_t n, const PointAttributes& attributes);

  void reserve(std::size_t n);
  // Removes all points and scans; keeps capacity.
  void clear();
  // Appends all points of `other` (attributes must match: both have them or both do not; an empty
  // cloud without scans takes over the attributes of `other`); grids of `other` are appended with
  // its scan indices shifted (and built grids with its point indices shifted).
  // Throws InternalError on an attribute mismatch.
  void append(const PointCloud& other);
  // Copies the points whose indices are given, in that order; grids are rebuilt for them.
  // Throws InternalError for an index >= size().
  PointCloud select(const std::vector<std::size_t>& indices) const;

  Eigen::AlignedBox3d bounds() const;
  PointCloud cropped(const CropRegion& region) const;
  // Recomputes every ScanGrid::cell_to_point from scan_index/row/col (after cropping, selecting).
  // Without grid indices the grids are left unbuilt (cell_to_point empty). Throws InternalError if
  // an index is out of range or two points claim the same cell.
  void rebuildGrids();
  // Throws InternalError if attribute sizes disagree or grid indices are out of range.
  void checkConsistent() const;
};

}  // namespace twin
