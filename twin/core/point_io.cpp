#include "twin/core/point_io.h"

#include <algorithm>
#include <cctype>
#include <limits>

#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/internal/point_decoder.h"

namespace twin {

const char* toString(PointFormat format) {
  switch (format) {
    case PointFormat::kPly: return "ply";
    case PointFormat::kPcd: return "pcd";
    case PointFormat::kPtx: return "ptx";
    case PointFormat::kXyz: return "xyz";
  }
  return "?";
}

PointFormat pointFormatFromExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".ply") return PointFormat::kPly;
  if (ext == ".pcd") return PointFormat::kPcd;
  if (ext == ".ptx") return PointFormat::kPtx;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") return PointFormat::kXyz;
  throw InputError(file.string(), "", "extension", ".ply, .pcd, .ptx, .xyz, .txt or .csv",
                   ext.empty() ? std::string("no extension") : "'" + ext + "'");
}

PointReader::PointReader(std::unique_ptr<pointio::PointDecoder> decoder,
                         const PointReadOptions& options)
    : decoder_(std::move(decoder)), options_(options) {
  if (options_.chunk_points == 0) throw InternalError("PointReadOptions::chunk_points must be > 0");
  stats_.bytes = decoder_->bytesConsumed();
}

PointReader::~PointReader() = default;

const std::filesystem::path& PointReader::path() const { return decoder_->path(); }
const PointFileInfo& PointReader::info() const { return decoder_->info(); }
const PointReadStats& PointReader::stats() const { return stats_; }

namespace {

template <typename T>
inline void moveEntry(std::vector<T>& v, std::size_t from, std::size_t to) {
  if (!v.empty()) v[to] = v[from];
}

std::string coordinatesText(const Eigen::Vector3f& p) {
  return std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z());
}

}  // namespace

bool PointReader::next(PointCloud& chunk) {
  const PointFileInfo& info = decoder_->info();
  const std::string file = decoder_->path().string();
  for (;;) {
    const std::uint64_t missing_before = decoder_->missingCells();
    const std::size_t n = decoder_->decode(chunk, options_.chunk_points);
    stats_.missing_cells = decoder_->missingCells();
    stats_.points_in_file += n + (stats_.missing_cells - missing_before);
    stats_.bytes = decoder_->bytesConsumed();
    if (n == 0) {
      chunk.clear();
      chunk.scans = info.scans;
      return false;
    }
    // Grid indices are checked against declared grids here, once for all formats; PTX decoders
    // produce them from the grid itself.
    const bool check_grid = info.attributes.grid_index && info.grids_declared;
    const bool crop = options_.crop.active();
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f& p = chunk.positions[i];
      if (check_grid) {
        const std::int32_t s = chunk.scan_index[i], r = chunk.row[i], c = chunk.col[i];
        if (std::size_t(s) >= info.scans.size() || r < 0 || c < 0 ||
            r >= info.scans[std::size_t(s)].rows || c >= info.scans[std::size_t(s)].cols) {
          throw InputError(file, decoder_->placeOf(i), "scan/row/col",
                           "a cell of the declared grids (" + std::to_string(info.scans.size()) +
                               " scans)",
                           "scan " + std::to_string(s) + " row " + std::to_string(r) + " col " +
                               std::to_string(c));
        }
      }
      if (!p.allFinite()) {
        if (options_.reject_non_finite) {
          throw InputError(file, decoder_->placeOf(i), "coordinates", "finite x y z",
                           coordinatesText(p));
        }
        ++stats_.non_finite_dropped;
        continue;
      }
      if (crop && !options_.crop.contains(p)) {
        ++stats_.cropped_out;
        continue;
      }
      if (w != i) {
        chunk.positions[w] = p;
        moveEntry(chunk.colors, i, w);
        moveEntry(chunk.intensity, i, w);
        moveEntry(chunk.scan_index, i, w);
        moveEntry(chunk.row, i, w);
        moveEntry(chunk.col, i, w);
        moveEntry(chunk.label, i, w);
        moveEntry(chunk.instance, i, w);
      }
      ++w;
    }
    if (w != n) chunk.resize(w, info.attributes);
    stats_.points_kept += w;
    chunk.scans = info.scans;
    if (w > 0) return true;
  }
}

std::unique_ptr<PointReader> openPointReader(const std::filesystem::path& file,
                                             const PointReadOptions& options) {
  std::unique_ptr<pointio::PointDecoder> decoder;
  switch (pointFormatFromExtension(file)) {
    case PointFormat::kPly: decoder = pointio::openPlyDecoder(file); break;
    case PointFormat::kPcd: decoder = pointio::openPcdDecoder(file); break;
    case PointFormat::kPtx: decoder = pointio::openPtxDecoder(file); break;
    case PointFormat::kXyz: decoder = pointio::openXyzDecoder(file); break;
  }
  return std::make_unique<PointReader>(std::move(decoder), options);
}

namespace {

// Grids for files with scan/row/col but no declared grids: just large enough for the indices.
void synthesizeGrids(PointCloud& cloud) {
  cloud.scans.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto s = std::size_t(cloud.scan_index[i]);
    if (s >= cloud.scans.size()) cloud.scans.resize(s + 1);
    ScanGrid& g = cloud.scans[s];
    g.rows = std::max(g.rows, cloud.row[i] + 1);
    g.cols = std::max(g.cols, cloud.col[i] + 1);
  }
}

// PointCloud::rebuildGrids with InputErrors: the duplicates come from the file.
void buildGrids(PointCloud& cloud, const std::string& file) {
  if (!cloud.hasGridIndex()) {
    for (ScanGrid& g : cloud.scans) g.cell_to_point.clear();
    return;
  }
  for (std::size_t s = 0; s < cloud.scans.size(); ++s) {
    ScanGrid& g = cloud.scans[s];
    if (g.cellCount() > std::int64_t(std::numeric_limits<std::int32_t>::max())) {
      throw InputError(file, "scan " + std::to_string(s), "grid size", "rows x cols < 2^31",
                       std::to_string(g.rows) + " x " + std::to_string(g.cols));
    }
    g.cell_to_point.assign(std::size_t(g.cellCount()), ScanGrid::kEmpty);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ScanGrid& g = cloud.scans[std::size_t(cloud.scan_index[i])];
    std::int32_t& cell =
        g.cell_to_point[std::size_t(cloud.row[i]) * std::size_t(g.cols) + std::size_t(cloud.col[i])];
    if (cell != ScanGrid::kEmpty) {
      throw InputError(file, "kept points " + std::to_string(cell) + " and " + std::to_string(i),
                       "scan/row/col", "one point per grid cell",
                       "scan " + std::to_string(cloud.scan_index[i]) + " row " +
                           std::to_string(cloud.row[i]) + " col " + std::to_string(cloud.col[i]) +
                           " twice");
    }
    cell = static_cast<std::int32_t>(i);
  }
}

template <typename T>
void reserveIf(std::vector<T>& v, bool present, std::size_t n) {
  if (present) v.reserve(n);
}

}  // namespace

PointCloud readPointCloud(const std::filesystem::path& file, const PointReadOptions& options,
                          PointReadStats* stats, const PointReadProgress& progress) {
  std::unique_ptr<PointReader> reader = openPointReader(file, options);
  const PointFileInfo& info = reader->info();
  PointCloud cloud;
  if (info.declared_points && !options.crop.active()) {
    // Decoders have checked the declared count against the file size, so this is not a bomb.
    const auto n = static_cast<std::size_t>(*info.declared_points);
    const PointAttributes& a = info.attributes;
    cloud.positions.reserve(n);
    reserveIf(cloud.colors, a.colors, n);
    reserveIf(cloud.intensity, a.intensity, n);
    reserveIf(cloud.scan_index, a.grid_index, n);
    reserveIf(cloud.row, a.grid_index, n);
    reserveIf(cloud.col, a.grid_index, n);
    reserveIf(cloud.label, a.labels, n);
    reserveIf(cloud.instance, a.instances, n);
  }
  PointCloud chunk;
  while (reader->next(chunk)) {
    if (info.attributes.grid_index &&
        cloud.size() + chunk.size() > std::size_t(std::numeric_limits<std::int32_t>::max())) {
      throw InputError(file.string(), "kept point " + std::to_string(cloud.size() + chunk.size()),
                       "points", "at most 2^31-1 points in a cloud with scan grids",
                       "more (crop the file)");
    }
    chunk.scans.clear();
    cloud.append(chunk);
    if (progress) progress(reader->stats().bytes, info.file_bytes);
  }
  cloud.scans = info.scans;
  if (cloud.hasGridIndex() && !info.grids_declared) synthesizeGrids(cloud);
  buildGrids(cloud, file.string());
  if (stats) *stats = reader->stats();
  return cloud;
}

void writePointCloud(const std::filesystem::path& file, const PointCloud& cloud,
                     const PointWriteOptions& options) {
  cloud.checkConsistent();
  const PointFormat format = options.format ? *options.format : pointFormatFromExtension(file);
  // `binary` is ignored for PTX and XYZ, which are text only; the other two must fit.
  if ((options.big_endian && !(format == PointFormat::kPly && options.binary)) ||
      (options.compressed && !(format == PointFormat::kPcd && options.binary))) {
    throw InputError(file.string(), "", "write options",
                     "big_endian only with binary PLY, compressed only with binary PCD",
                     std::string("format ") + toString(format) +
                         (options.binary ? " binary" : " ascii"));
  }
  writeFileAtomically(file, [&](std::ostream& out) {
    switch (format) {
      case PointFormat::kPly: pointio::writePly(out, cloud, options, file); break;
      case PointFormat::kPcd: pointio::writePcd(out, cloud, options, file); break;
      case PointFormat::kPtx: pointio::writePtx(out, cloud, options, file); break;
      case PointFormat::kXyz: pointio::writeXyz(out, cloud, options, file); break;
    }
  });
}

}  // namespace twin
