// The PCD header (PCL's "PCD file format", v0.7): VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT,
// VIEWPOINT, POINTS, DATA, with '#' comment lines (ours: "# twin_scan ..."). Parsed strictly: the
// per-field lists must have one entry per field, WIDTH x HEIGHT must equal POINTS, types and sizes
// must pair up (F 4/8, I and U 1/2/4/8), and every problem names its header line.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "twin/core/internal/point_binary_records.h"
#include "twin/core/internal/point_byte_source.h"
#include "twin/core/point_cloud.h"

namespace twin::pointio {

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  std::size_t count = 1;
  std::size_t offset = 0;  // within a binary record
  std::size_t bytes() const { return scalarSize(type) * count; }
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  std::array<double, 7> viewpoint{0, 0, 0, 1, 0, 0, 0};  // tx ty tz qw qx qy qz
  PcdData data = PcdData::kAscii;
  std::size_t record_bytes = 0;
  std::uint64_t data_offset = 0;  // first byte after the DATA line
  std::uint64_t lines = 0;        // header lines
  std::uint64_t fields_line = 0, points_line = 0;
  std::vector<ScanGrid> scans;    // from "# twin_scan" comments
  bool grids_declared = false;
};

PcdHeader readPcdHeader(LineReader& lines, ByteSource& source, const std::string& file);

}  // namespace twin::pointio
