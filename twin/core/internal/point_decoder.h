// The format side of PointReader: one decoder per format turns the file into raw points in world
// coordinates with the file's attributes. Cropping, non-finite handling and grid-index checks are
// done once for all formats by PointReader (point_io.cpp), which asks the decoder where a point
// sits in the file when it needs to report one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "twin/core/point_io.h"

namespace twin::pointio {

class PointDecoder {
 public:
  virtual ~PointDecoder() = default;

  const std::filesystem::path& path() const { return path_; }
  const PointFileInfo& info() const { return info_; }

  // Appends up to max_points raw points to `out` from index `first` on (out.resize(first + n,
  // info().attributes); out.scans is left alone), decoding straight into the cloud the caller
  // keeps. Returns n; 0 only at the end of the file (a decoder skips over runs of PTX missing cells
  // itself).
  virtual std::size_t decode(PointCloud& out, std::size_t first, std::size_t max_points) = 0;
  // Where raw point i (counted from `first`) of the last decode() sits: "line 12",
  // "vertex 7 (byte 1234)".
  virtual std::string placeOf(std::size_t i) const = 0;
  virtual std::uint64_t bytesConsumed() const = 0;
  std::uint64_t missingCells() const { return missing_cells_; }

 protected:
  explicit PointDecoder(std::filesystem::path path) : path_(std::move(path)) {}
  std::filesystem::path path_;
  PointFileInfo info_;
  std::uint64_t missing_cells_ = 0;
};

std::unique_ptr<PointDecoder> openPlyDecoder(const std::filesystem::path& file);
std::unique_ptr<PointDecoder> openPcdDecoder(const std::filesystem::path& file);
std::unique_ptr<PointDecoder> openPtxDecoder(const std::filesystem::path& file);
std::unique_ptr<PointDecoder> openXyzDecoder(const std::filesystem::path& file);

// Writers: the whole cloud to `out` (writePointCloud wraps them in writeFileAtomically). `file`
// names the target in errors.
void writePly(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file);
void writePcd(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file);
void writePtx(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file);
void writeXyz(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file);

}  // namespace twin::pointio
