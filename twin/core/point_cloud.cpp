#include "twin/core/point_cloud.h"

#include <cmath>
#include <limits>

#include "twin/core/error.h"

namespace twin {

const char* toString(PointLabel label) {
  switch (label) {
    case PointLabel::kUnknown: return "unknown";
    case PointLabel::kEnvironment: return "environment";
    case PointLabel::kLink: return "link";
    case PointLabel::kStaticHarness: return "static_harness";
    case PointLabel::kDynamicHarness: return "dynamic_harness";
    case PointLabel::kClamp: return "clamp";
    case PointLabel::kNoise: return "noise";
  }
  return "invalid";
}

CropRegion CropRegion::makeBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  if (!min.allFinite() || !max.allFinite() || (min.array() > max.array()).any()) {
    throw InternalError("CropRegion::makeBox: min must be finite and <= max in every axis");
  }
  CropRegion r;
  r.kind = Kind::kBox;
  r.box = Eigen::AlignedBox3d(min, max);
  return r;
}

CropRegion CropRegion::makeSphere(const Eigen::Vector3d& center, double radius) {
  if (!center.allFinite() || !std::isfinite(radius) || radius < 0.0) {
    throw InternalError("CropRegion::makeSphere: centre must be finite and radius finite, >= 0");
  }
  CropRegion r;
  r.kind = Kind::kSphere;
  r.center = center;
  r.radius = radius;
  return r;
}

bool CropRegion::contains(const Eigen::Vector3f& p) const {
  // Compared in double so that a box edge given in the config is the edge, whatever float
  // rounding the point went through. Boundaries belong to the region.
  switch (kind) {
    case Kind::kNone: return true;
    case Kind::kBox: {
      const Eigen::Vector3d q = p.cast<double>();
      return (q.array() >= box.min().array()).all() && (q.array() <= box.max().array()).all();
    }
    case Kind::kSphere: return (p.cast<double>() - center).squaredNorm() <= radius * radius;
  }
  return false;
}

PointAttributes PointCloud::attributes() const {
  PointAttributes a;
  a.colors = hasColors();
  a.intensity = hasIntensity();
  a.grid_index = hasGridIndex();
  a.labels = hasLabels();
  a.instances = hasInstances();
  return a;
}

namespace {

template <typename T>
void resizeOrClear(std::vector<T>& v, bool present, std::size_t n) {
  if (present) {
    v.resize(n);
  } else {
    v.clear();
  }
}

template <typename T>
void appendVector(std::vector<T>& dst, const std::vector<T>& src) {
  dst.insert(dst.end(), src.begin(), src.end());
}

template <typename T>
void selectInto(std::vector<T>& dst, const std::vector<T>& src,
                const std::vector<std::size_t>& indices) {
  if (src.empty()) return;
  dst.resize(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) dst[i] = src[indices[i]];
}

}  // namespace

void PointCloud::resize(std::size_t n, const PointAttributes& a) {
  positions.resize(n);
  resizeOrClear(colors, a.colors, n);
  resizeOrClear(intensity, a.intensity, n);
  resizeOrClear(scan_index, a.grid_index, n);
  resizeOrClear(row, a.grid_index, n);
  resizeOrClear(col, a.grid_index, n);
  resizeOrClear(label, a.labels, n);
  resizeOrClear(instance, a.instances, n);
}

void PointCloud::reserve(std::size_t n) {
  positions.reserve(n);
  if (hasColors()) colors.reserve(n);
  if (hasIntensity()) intensity.reserve(n);
  if (hasGridIndex()) {
    scan_index.reserve(n);
    row.reserve(n);
    col.reserve(n);
  }
  if (hasLabels()) label.reserve(n);
  if (hasInstances()) instance.reserve(n);
}

void PointCloud::clear() {
  positions.clear();
  colors.clear();
  intensity.clear();
  scan_index.clear();
  row.clear();
  col.clear();
  label.clear();
  instance.clear();
  scans.clear();
}

void PointCloud::append(const PointCloud& other) {
  const bool adopt = empty() && scans.empty();
  if (!adopt && !other.empty() && attributes() != other.attributes()) {
    throw InternalError("PointCloud::append: the clouds carry different attributes");
  }
  if (adopt) {
    // An empty cloud may have empty vectors for attributes it is about to receive.
    clear();
  }
  const std::size_t offset = size();
  const auto scan_offset = static_cast<std::int32_t>(scans.size());
  if (offset + other.size() > std::size_t(std::numeric_limits<std::int32_t>::max()) &&
      (other.hasGridIndex() || hasGridIndex())) {
    throw InternalError("PointCloud::append: more than 2^31 points cannot carry grid indices");
  }
  appendVector(positions, other.positions);
  appendVector(colors, other.colors);
  appendVector(intensity, other.intensity);
  appendVector(row, other.row);
  appendVector(col, other.col);
  appendVector(label, other.label);
  appendVector(instance, other.instance);
  scan_index.reserve(scan_index.size() + other.scan_index.size());
  for (std::int32_t s : other.scan_index) scan_index.push_back(s + scan_offset);
  for (const ScanGrid& g : other.scans) {
    ScanGrid copy = g;
    for (std::int32_t& p : copy.cell_to_point) {
      if (p != ScanGrid::kEmpty) p += static_cast<std::int32_t>(offset);
    }
    scans.push_back(std::move(copy));
  }
}

PointCloud PointCloud::select(const std::vector<std::size_t>& indices) const {
  for (std::size_t i : indices) {
    if (i >= size()) {
      throw InternalError("PointCloud::select: index " + std::to_string(i) + " >= size " +
                          std::to_string(size()));
    }
  }
  PointCloud out;
  selectInto(out.positions, positions, indices);
  out.positions.resize(indices.size());  // also when the cloud is empty and indices are too
  selectInto(out.colors, colors, indices);
  selectInto(out.intensity, intensity, indices);
  selectInto(out.scan_index, scan_index, indices);
  selectInto(out.row, row, indices);
  selectInto(out.col, col, indices);
  selectInto(out.label, label, indices);
  selectInto(out.instance, instance, indices);
  out.scans = scans;
  for (ScanGrid& g : out.scans) g.cell_to_point.clear();
  out.rebuildGrids();
  return out;
}

Eigen::AlignedBox3d PointCloud::bounds() const {
  Eigen::AlignedBox3d box;  // empty
  for (const Eigen::Vector3f& p : positions) box.extend(p.cast<double>());
  return box;
}

PointCloud PointCloud::cropped(const CropRegion& region) const {
  std::vector<std::size_t> keep;
  keep.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) {
    if (region.contains(positions[i])) keep.push_back(i);
  }
  return select(keep);
}

namespace {

std::string gridIndexText(std::size_t i, std::int32_t s, std::int32_t r, std::int32_t c) {
  return "point " + std::to_string(i) + " (scan " + std::to_string(s) + ", row " +
         std::to_string(r) + ", col " + std::to_string(c) + ")";
}

}  // namespace

void PointCloud::rebuildGrids() {
  if (!hasGridIndex()) {
    for (ScanGrid& g : scans) g.cell_to_point.clear();
    return;
  }
  if (size() > std::size_t(std::numeric_limits<std::int32_t>::max())) {
    throw InternalError("PointCloud::rebuildGrids: more than 2^31 points");
  }
  for (ScanGrid& g : scans) {
    if (g.rows < 0 || g.cols < 0) throw InternalError("PointCloud::rebuildGrids: negative grid size");
    g.cell_to_point.assign(std::size_t(g.cellCount()), ScanGrid::kEmpty);
  }
  for (std::size_t i = 0; i < size(); ++i) {
    const std::int32_t s = scan_index[i], r = row[i], c = col[i];
    if (s < 0 || std::size_t(s) >= scans.size() || r < 0 || r >= scans[std::size_t(s)].rows ||
        c < 0 || c >= scans[std::size_t(s)].cols) {
      throw InternalError("PointCloud::rebuildGrids: " + gridIndexText(i, s, r, c) +
                          " is outside the grids");
    }
    ScanGrid& g = scans[std::size_t(s)];
    std::int32_t& cell = g.cell_to_point[std::size_t(r) * std::size_t(g.cols) + std::size_t(c)];
    if (cell != ScanGrid::kEmpty) {
      throw InternalError("PointCloud::rebuildGrids: " + gridIndexText(i, s, r, c) +
                          " shares its cell with point " + std::to_string(cell));
    }
    cell = static_cast<std::int32_t>(i);
  }
}

void PointCloud::checkConsistent() const {
  const std::size_t n = size();
  auto checkSize = [n](std::size_t m, const char* name) {
    if (m != 0 && m != n) {
      throw InternalError(std::string("PointCloud: ") + name + " has " + std::to_string(m) +
                          " entries for " + std::to_string(n) + " points");
    }
  };
  checkSize(colors.size(), "colors");
  checkSize(intensity.size(), "intensity");
  checkSize(scan_index.size(), "scan_index");
  checkSize(row.size(), "row");
  checkSize(col.size(), "col");
  checkSize(label.size(), "label");
  checkSize(instance.size(), "instance");
  if (scan_index.size() != row.size() || row.size() != col.size()) {
    throw InternalError("PointCloud: scan_index, row and col must be present together");
  }
  for (std::size_t i = 0; i < scan_index.size(); ++i) {
    const std::int32_t s = scan_index[i], r = row[i], c = col[i];
    if (s < 0 || std::size_t(s) >= scans.size() || r < 0 || r >= scans[std::size_t(s)].rows ||
        c < 0 || c >= scans[std::size_t(s)].cols) {
      throw InternalError("PointCloud: " + gridIndexText(i, s, r, c) + " is outside the grids");
    }
  }
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const ScanGrid& g = scans[s];
    if (g.rows < 0 || g.cols < 0) throw InternalError("PointCloud: negative grid size");
    if (g.cell_to_point.empty()) continue;
    if (std::int64_t(g.cell_to_point.size()) != g.cellCount()) {
      throw InternalError("PointCloud: scan " + std::to_string(s) + " has " +
                          std::to_string(g.cell_to_point.size()) + " cells for " +
                          std::to_string(g.rows) + " x " + std::to_string(g.cols));
    }
    for (std::size_t cell = 0; cell < g.cell_to_point.size(); ++cell) {
      const std::int32_t p = g.cell_to_point[cell];
      if (p == ScanGrid::kEmpty) continue;
      const bool back = p >= 0 && std::size_t(p) < n && hasGridIndex() &&
                        scan_index[std::size_t(p)] == std::int32_t(s) &&
                        std::size_t(row[std::size_t(p)]) * std::size_t(g.cols) +
                                std::size_t(col[std::size_t(p)]) ==
                            cell;
      if (!back) {
        throw InternalError("PointCloud: scan " + std::to_string(s) + " cell " +
                            std::to_string(cell) + " names point " + std::to_string(p) +
                            ", which does not lie in that cell");
      }
    }
  }
}

}  // namespace twin
