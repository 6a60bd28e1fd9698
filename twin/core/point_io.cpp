#include "twin/core/point_io.h"

#include <sys/mman.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <limits>

#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/internal/point_decoder.h"

namespace twin {

// Bounds for grids that a file implies by its scan/row/col values without declaring them.
constexpr std::int32_t kMaxUndeclaredScans = 65536;
constexpr std::int32_t kMaxUndeclaredGridSide = 1 << 20;
constexpr std::int64_t kMaxUndeclaredGridCells = std::int64_t(1) << 30;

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
  // Decoded over the previous chunk's entries: same size, so no zero-filling between chunks.
  chunk.scans.clear();
  const bool more = fill(chunk, 0);
  chunk.scans = decoder_->info().scans;
  return more;
}

bool PointReader::appendNext(PointCloud& cloud) {
  if (!cloud.empty() && cloud.attributes() != decoder_->info().attributes) {
    throw InternalError("PointReader::appendNext: the cloud carries other attributes than the file");
  }
  return fill(cloud, cloud.size());
}

bool PointReader::fill(PointCloud& cloud, std::size_t first) {
  const PointFileInfo& info = decoder_->info();
  const std::string file = decoder_->path().string();
  for (;;) {
    const std::uint64_t missing_before = decoder_->missingCells();
    const std::size_t n = decoder_->decode(cloud, first, options_.chunk_points);
    stats_.missing_cells = decoder_->missingCells();
    stats_.points_in_file += n + (stats_.missing_cells - missing_before);
    stats_.bytes = decoder_->bytesConsumed();
    if (n == 0) {
      cloud.resize(first, info.attributes);
      return false;
    }
    // Grid indices are checked against declared grids here, once for all formats; PTX decoders
    // produce them from the grid itself.
    const bool check_grid = info.attributes.grid_index && info.grids_declared;
    // Without declared grids the indices size the grids readPointCloud makes: bound them here so a
    // lying file cannot ask for 2^31 scans or rows (found by fuzzing).
    const bool bound_grid = info.attributes.grid_index && !info.grids_declared;
    const bool crop = options_.crop.active();
    std::size_t w = first;
    for (std::size_t i = first; i < first + n; ++i) {
      const Eigen::Vector3f& p = cloud.positions[i];
      if (check_grid) {
        const std::int32_t s = cloud.scan_index[i], r = cloud.row[i], c = cloud.col[i];
        if (std::size_t(s) >= info.scans.size() || r < 0 || c < 0 ||
            r >= info.scans[std::size_t(s)].rows || c >= info.scans[std::size_t(s)].cols) {
          throw InputError(file, decoder_->placeOf(i - first), "scan/row/col",
                           "a cell of the declared grids (" + std::to_string(info.scans.size()) +
                               " scans)",
                           "scan " + std::to_string(s) + " row " + std::to_string(r) + " col " +
                               std::to_string(c));
        }
      }
      if (bound_grid) {
        const std::int32_t sc = cloud.scan_index[i], r = cloud.row[i], c = cloud.col[i];
        if (sc < 0 || sc >= kMaxUndeclaredScans || r < 0 || c < 0 || r >= kMaxUndeclaredGridSide ||
            c >= kMaxUndeclaredGridSide) {
          throw InputError(file, decoder_->placeOf(i - first), "scan/row/col",
                           "scan 0.." + std::to_string(kMaxUndeclaredScans - 1) + ", row and col 0.." +
                               std::to_string(kMaxUndeclaredGridSide - 1),
                           "scan " + std::to_string(sc) + " row " + std::to_string(r) + " col " +
                               std::to_string(c));
        }
      }
      if (!p.allFinite()) {
        if (options_.reject_non_finite) {
          throw InputError(file, decoder_->placeOf(i - first), "coordinates", "finite x y z",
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
        cloud.positions[w] = p;
        moveEntry(cloud.colors, i, w);
        moveEntry(cloud.intensity, i, w);
        moveEntry(cloud.scan_index, i, w);
        moveEntry(cloud.row, i, w);
        moveEntry(cloud.col, i, w);
        moveEntry(cloud.label, i, w);
        moveEntry(cloud.instance, i, w);
      }
      ++w;
    }
    if (w != first + n) cloud.resize(w, info.attributes);
    stats_.points_kept += w - first;
    if (w > first) return true;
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

// Grids for files with scan/row/col but no declared grids: just large enough for the indices
// (which PointReader bounded), and refused when their cells would not fit in memory.
void synthesizeGrids(PointCloud& cloud, const std::string& file) {
  cloud.scans.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto s = std::size_t(cloud.scan_index[i]);
    if (s >= cloud.scans.size()) cloud.scans.resize(s + 1);
    ScanGrid& g = cloud.scans[s];
    g.rows = std::max(g.rows, cloud.row[i] + 1);
    g.cols = std::max(g.cols, cloud.col[i] + 1);
  }
  std::int64_t cells = 0;
  for (const ScanGrid& g : cloud.scans) cells += g.cellCount();
  if (cells > kMaxUndeclaredGridCells) {
    throw InputError(file, "", "scan/row/col", "grids of at most " + std::to_string(kMaxUndeclaredGridCells) +
                     " cells (declare them with twin_scan comments)", std::to_string(cells) + " cells");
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

// Reserved memory is faulted in page by page as points arrive; with 4 KiB pages on this VM that
// cost more than the decoding (about a third of a 10M-point read, measured with perf). Asking for
// transparent huge pages (honoured in the common THP "madvise" mode) cuts the faults 512-fold.
void adviseHugePages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 2 * kHuge) return;
  const auto a = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (a + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (a + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // a hint
}

template <typename T>
void reserveIf(std::vector<T>& v, bool present, std::size_t n) {
  if (!present) return;
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

void reserveCloud(PointCloud& cloud, const PointAttributes& a, std::size_t n) {
  reserveIf(cloud.positions, true, n);
  reserveIf(cloud.colors, a.colors, n);
  reserveIf(cloud.intensity, a.intensity, n);
  reserveIf(cloud.scan_index, a.grid_index, n);
  reserveIf(cloud.row, a.grid_index, n);
  reserveIf(cloud.col, a.grid_index, n);
  reserveIf(cloud.label, a.labels, n);
  reserveIf(cloud.instance, a.instances, n);
}

}  // namespace

PointCloud readPointCloud(const std::filesystem::path& file, const PointReadOptions& options,
                          PointReadStats* stats, const PointReadProgress& progress) {
  std::unique_ptr<PointReader> reader = openPointReader(file, options);
  const PointFileInfo& info = reader->info();
  PointCloud cloud;
  if (info.declared_points && !options.crop.active()) {
    // Decoders have checked the declared count against the file size, so this is not a bomb.
    reserveCloud(cloud, info.attributes, static_cast<std::size_t>(*info.declared_points));
  }
  bool estimated = info.declared_points.has_value() || options.crop.active();
  while (reader->appendNext(cloud)) {
    if (!estimated) {
      // Text files declare no count: after the first chunk, reserve what the rest of the file
      // will hold at the same bytes per point (+5%), so the cloud is not regrown and recopied.
      estimated = true;
      const std::uint64_t used = std::max<std::uint64_t>(1, reader->stats().bytes);
      reserveCloud(cloud, info.attributes,
                   std::size_t(double(cloud.size()) * double(info.file_bytes) / double(used) * 1.05));
    }
    if (info.attributes.grid_index &&
        cloud.size() > std::size_t(std::numeric_limits<std::int32_t>::max())) {
      throw InputError(file.string(), "kept point " + std::to_string(cloud.size()), "points",
                       "at most 2^31-1 points in a cloud with scan grids", "more (crop the file)");
    }
    if (progress) progress(reader->stats().bytes, info.file_bytes);
  }
  cloud.scans = info.scans;
  if (cloud.hasGridIndex() && !info.grids_declared) synthesizeGrids(cloud, file.string());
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
