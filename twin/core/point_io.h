// Point files in and out, independent of the format: PLY (ascii, binary little/big endian), PCD
// (ascii, binary, binary_compressed), Leica PTX (several grid scans per file) and XYZ/TXT/CSV text.
//
// Reading streams: a PointReader hands out chunks of at most `chunk_points` points, already moved
// to the world frame (PTX registration), cropped and cleaned of non-finite coordinates, so that a
// 1e9-point scan is cut down to the cell without ever being held. readPointCloud() collects the
// chunks and rebuilds the scan grids (cell -> index into the kept points).
//
// Grid scans outside PTX: PLY and PCD files written here carry the grid of every scan in header
// comments ("twin_scan ...", see internal/point_scan_pose.h) and per-point int properties
// scan/row/col, so a cloud survives a round trip with its grids. Files with scan/row/col but no
// such comments get grids just large enough for their indices, with identity poses.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin {

enum class PointFormat { kPly, kPcd, kPtx, kXyz };
const char* toString(PointFormat format);

// From the extension, case-insensitive: .ply, .pcd, .ptx, .xyz/.txt/.csv. Throws InputError naming
// the file for anything else.
PointFormat pointFormatFromExtension(const std::filesystem::path& file);

struct PointReadOptions {
  CropRegion crop;                     // applied to world coordinates while reading
  std::size_t chunk_points = 1 << 20;  // points decoded per chunk (memory: ~40 bytes each)
  // Non-finite coordinates (NaN/Inf, e.g. PCL's invalid points) are never passed on: by default
  // they are dropped and counted; with this set the first one is an InputError naming its place.
  bool reject_non_finite = false;
};

// Counts of one read. points_in_file = points_kept + non_finite_dropped + cropped_out +
// missing_cells. PTX "0 0 0" cells are missing_cells, not points.
struct PointReadStats {
  std::uint64_t points_in_file = 0;
  std::uint64_t points_kept = 0;
  std::uint64_t non_finite_dropped = 0;
  std::uint64_t cropped_out = 0;
  std::uint64_t missing_cells = 0;
  std::uint64_t bytes = 0;  // bytes of the file consumed
};

// What a file's header says (for PTX: what the scan headers read so far say).
struct PointFileInfo {
  PointFormat format = PointFormat::kPly;
  std::string encoding;              // "ascii", "binary_little_endian", "binary_compressed", ...
  PointAttributes attributes;        // what every point of the file carries
  bool double_coordinates = false;   // the file stores x/y/z as 64-bit floats
  std::optional<std::uint64_t> declared_points;  // PLY vertex count, PCD POINTS; PTX/XYZ: none
  // Grids of the scans (cell_to_point empty). PTX: grows as the reader meets each scan header,
  // complete when next() has returned false. PLY/PCD: from "twin_scan" comments.
  std::vector<ScanGrid> scans;
  bool grids_declared = false;       // scans come from the file (else synthesized by readPointCloud)
  std::uint64_t file_bytes = 0;
  // Things worth knowing that are not errors, e.g. a PTX scanner position line that disagrees
  // with the registration matrix (the matrix wins, as in PDAL and Cyclone).
  std::vector<std::string> notes;
};

namespace pointio {
class PointDecoder;
}

// Streams one point file. Not copyable; not thread-safe.
class PointReader {
 public:
  explicit PointReader(std::unique_ptr<pointio::PointDecoder> decoder,
                       const PointReadOptions& options);
  ~PointReader();
  PointReader(const PointReader&) = delete;
  PointReader& operator=(const PointReader&) = delete;

  const std::filesystem::path& path() const;
  const PointFileInfo& info() const;
  const PointReadStats& stats() const;

  // Replaces `chunk` with the next kept points (at least one; at most chunk_points per call, fewer
  // once cropping has removed some). Its scans are the grids known so far (unbuilt); scan_index
  // refers to them. Returns false, with `chunk` empty, at the end of the file. Throws InputError on
  // bad input, naming the file and the place (line, byte, vertex, point).
  bool next(PointCloud& chunk);
  // Appends the next kept points (at least one, at most chunk_points per call) to `cloud`, which
  // is empty or carries this file's attributes; decodes straight into it (no chunk copy). Leaves
  // cloud.scans alone. Returns false, appending nothing, at the end of the file.
  bool appendNext(PointCloud& cloud);

 private:
  // Decodes, filters and crops the next points into cloud[first...]; shrinks it to first at the end.
  bool fill(PointCloud& cloud, std::size_t first);

  std::unique_ptr<pointio::PointDecoder> decoder_;
  PointReadOptions options_;
  PointReadStats stats_;
};

// Opens `file` by its extension and reads its header. Throws InputError (missing file, unknown
// extension, bad header).
std::unique_ptr<PointReader> openPointReader(const std::filesystem::path& file,
                                             const PointReadOptions& options = {});

// Called after each chunk with the bytes consumed and the file size.
using PointReadProgress = std::function<void(std::uint64_t bytes_done, std::uint64_t bytes_total)>;

// The whole (cropped) file, grids rebuilt. Throws InputError on bad input, also when two kept points
// claim the same grid cell or a grid cloud exceeds 2^31 points.
PointCloud readPointCloud(const std::filesystem::path& file, const PointReadOptions& options = {},
                          PointReadStats* stats = nullptr, const PointReadProgress& progress = {});

struct PointWriteOptions {
  std::optional<PointFormat> format;  // default: from the extension
  bool binary = true;                 // PLY/PCD; PTX and XYZ are always text
  bool big_endian = false;            // PLY binary only (binary_big_endian)
  bool compressed = false;            // PCD binary only: binary_compressed (LZF)
  bool double_coordinates = false;    // PLY/PCD: x/y/z as 64-bit floats
};

// Writes every attribute the cloud has that the format can hold (PLY and PCD: all of them, with the
// grids in header comments; XYZ: x y z [r g b] [intensity]; PTX: one block per ScanGrid, which needs
// scan/row/col, missing cells as "0 0 0 0.5", intensity 0.5 where the cloud has none). Numbers are
// written so that they read back to the same float. Atomic (writeFileAtomically). Throws InputError
// naming the file (a PTX cloud without grids or with a point outside its grid or two points in one
// cell; a cloud with more points than the format can count).
void writePointCloud(const std::filesystem::path& file, const PointCloud& cloud,
                     const PointWriteOptions& options = {});

}  // namespace twin
