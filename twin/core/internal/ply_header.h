// The PLY header (Turk 1994, "The PLY Polygon File Format"): format line, comments, elements with
// scalar and list properties, end_header. Parsed strictly: every problem is an InputError naming the
// header line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "twin/core/internal/point_binary_records.h"
#include "twin/core/internal/point_byte_source.h"
#include "twin/core/point_cloud.h"

namespace twin::pointio {

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
const char* plyEncodingName(PlyEncoding encoding);

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // item type for lists
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;
  std::uint64_t line = 0;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t line = 0;
  std::vector<PlyProperty> properties;

  bool fixedSize() const;
  std::size_t recordBytes() const;  // fixed-size elements only
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kAscii;
  std::vector<PlyElement> elements;
  std::vector<ScanGrid> scans;  // from "comment twin_scan" lines
  bool grids_declared = false;
  std::uint64_t data_offset = 0;  // first byte after end_header and its line end
  std::uint64_t lines = 0;        // header lines, so ascii data starts at line lines + 1
};

// Reads the header through `lines` (which then stands at the first data byte or line). Throws
// InputError naming `file` and the line.
PlyHeader readPlyHeader(LineReader& lines, ByteSource& source, const std::string& file);

// "char"/"int8", "uchar"/"uint8", ... "double"/"float64"; false for anything else.
bool plyScalarType(std::string_view name, ScalarType& type);

}  // namespace twin::pointio
