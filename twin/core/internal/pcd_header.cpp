#include "twin/core/internal/pcd_header.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "twin/core/error.h"
#include "twin/core/internal/point_scan_pose.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

constexpr std::uint64_t kMaxHeaderBytes = 1u << 20;

bool pcdType(char t, std::size_t size, ScalarType& out) {
  switch (t) {
    case 'F':
      if (size == 4) out = ScalarType::kFloat32;
      else if (size == 8) out = ScalarType::kFloat64;
      else return false;
      return true;
    case 'I':
    case 'U': {
      const bool u = t == 'U';
      if (size == 1) out = u ? ScalarType::kUint8 : ScalarType::kInt8;
      else if (size == 2) out = u ? ScalarType::kUint16 : ScalarType::kInt16;
      else if (size == 4) out = u ? ScalarType::kUint32 : ScalarType::kInt32;
      else if (size == 8) out = u ? ScalarType::kUint64 : ScalarType::kInt64;
      else return false;
      return true;
    }
    default: return false;
  }
}

}  // namespace

PcdHeader readPcdHeader(LineReader& lines, ByteSource& source, const std::string& file) {
  PcdHeader h;
  std::string_view line;
  std::vector<std::string_view> f;
  auto fail = [&](const std::string& field, const std::string& expected, const std::string& found) {
    throw InputError(file, lineRef(long(std::max<std::uint64_t>(1, lines.lineNumber()))), field,
                     expected, found);
  };
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
  std::uint64_t size_line = 0, type_line = 0, count_line = 0;
  bool have_width = false, have_points = false, have_fields = false;
  auto parseCount = [&](std::string_view tok, const std::string& what) {
    std::uint64_t v = 0;
    const ParseStatus st = parseNumber(tok, v);
    if (st != ParseStatus::kOk || tok.front() == '-' || tok.front() == '+') {
      fail(what, "a non-negative integer below 2^64",
           describeBadNumber(tok, st == ParseStatus::kOk ? ParseStatus::kNotANumber : st));
    }
    return v;
  };
  for (;;) {
    if (source.offset() > kMaxHeaderBytes) fail("header", "DATA within the first 1 MiB", "no DATA line");
    if (!lines.next(line)) {
      fail("header", "a DATA line", lines.lineNumber() == 0 ? "an empty file" : "the end of the file");
    }
    const std::string_view t = trimBlank(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (parseScanComment(trimBlank(t.substr(1)), h.scans, file, lineRef(long(lines.lineNumber())))) {
        h.grids_declared = true;
      }
      continue;
    }
    splitBlank(t, f);
    const std::string_view key = f[0];
    const std::size_t nvals = f.size() - 1;
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      if (nvals == 0) fail("FIELDS", "at least one field name", "none");
      h.fields_line = lines.lineNumber();
      for (std::size_t i = 1; i < f.size(); ++i) {
        PcdField field;
        field.name = std::string(f[i]);
        for (const PcdField& other : h.fields) {
          if (other.name == field.name && field.name != "_") {
            fail("FIELDS", "unique field names", "a second " + quote(field.name));
          }
        }
        h.fields.push_back(std::move(field));
      }
      have_fields = true;
    } else if (key == "SIZE" || key == "COUNT") {
      std::vector<std::size_t>& out = key == "SIZE" ? sizes : counts;
      (key == "SIZE" ? size_line : count_line) = lines.lineNumber();
      for (std::size_t i = 1; i < f.size(); ++i) {
        const std::uint64_t v = parseCount(f[i], std::string(key));
        if (v == 0 || v > (1u << 20)) fail(std::string(key), "a value in 1..2^20", quote(f[i]));
        out.push_back(std::size_t(v));
      }
    } else if (key == "TYPE") {
      type_line = lines.lineNumber();
      for (std::size_t i = 1; i < f.size(); ++i) {
        if (f[i] != "F" && f[i] != "I" && f[i] != "U") fail("TYPE", "F, I or U", quote(f[i]));
        types.push_back(f[i][0]);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (nvals != 1) fail(std::string(key), "one integer", std::to_string(nvals) + " values");
      const std::uint64_t v = parseCount(f[1], std::string(key));
      if (key == "WIDTH") h.width = v, have_width = true;
      if (key == "HEIGHT") h.height = v;
      if (key == "POINTS") h.points = v, have_points = true, h.points_line = lines.lineNumber();
    } else if (key == "VIEWPOINT") {
      if (nvals != 7) fail("VIEWPOINT", "7 numbers (tx ty tz qw qx qy qz)", std::to_string(nvals) + " values");
      for (std::size_t i = 0; i < 7; ++i) {
        const ParseStatus st = parseNumber(f[i + 1], h.viewpoint[i]);
        if (st != ParseStatus::kOk || !std::isfinite(h.viewpoint[i])) {
          fail("VIEWPOINT", "a finite number", describeBadNumber(f[i + 1], st));
        }
      }
    } else if (key == "DATA") {
      if (nvals != 1) fail("DATA", "ascii, binary or binary_compressed", std::string(t));
      if (f[1] == "ascii") h.data = PcdData::kAscii;
      else if (f[1] == "binary") h.data = PcdData::kBinary;
      else if (f[1] == "binary_compressed") h.data = PcdData::kBinaryCompressed;
      else fail("DATA", "ascii, binary or binary_compressed", quote(f[1]));
      break;
    } else {
      fail("header", "VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA",
           quote(key));
    }
  }
  h.data_offset = source.offset();
  h.lines = lines.lineNumber();
  const std::string data_line = lineRef(long(h.lines));
  auto failAt = [&](std::uint64_t line, const std::string& field, const std::string& expected,
                    const std::string& found) {
    throw InputError(file, line ? lineRef(long(line)) : data_line, field, expected, found);
  };
  if (!have_fields) failAt(0, "FIELDS", "a FIELDS line before DATA", "none");
  const std::size_t n = h.fields.size();
  if (sizes.size() != n) {
    failAt(size_line, "SIZE", std::to_string(n) + " sizes (one per field of " + lineRef(long(h.fields_line)) + ")",
           std::to_string(sizes.size()));
  }
  if (types.size() != n) {
    failAt(type_line, "TYPE", std::to_string(n) + " types (one per field of " + lineRef(long(h.fields_line)) + ")",
           std::to_string(types.size()));
  }
  if (count_line == 0) counts.assign(n, 1);  // COUNT is optional (all 1)
  if (counts.size() != n) {
    failAt(count_line, "COUNT", std::to_string(n) + " counts (one per field of " + lineRef(long(h.fields_line)) + ")",
           std::to_string(counts.size()));
  }
  std::size_t offset = 0;
  for (std::size_t i = 0; i < n; ++i) {
    PcdField& fd = h.fields[i];
    if (!pcdType(types[i], sizes[i], fd.type)) {
      failAt(type_line, "TYPE/SIZE of " + quote(fd.name), "F with 4 or 8, I or U with 1, 2, 4 or 8",
             std::string(1, types[i]) + " with " + std::to_string(sizes[i]));
    }
    fd.count = counts[i];
    fd.offset = offset;
    offset += fd.bytes();
  }
  h.record_bytes = offset;
  if (!have_width) failAt(0, "WIDTH", "a WIDTH line before DATA", "none");
  if (h.height != 0 && h.width > std::numeric_limits<std::uint64_t>::max() / h.height) {
    failAt(0, "WIDTH x HEIGHT", "a product below 2^64", std::to_string(h.width) + " x " + std::to_string(h.height));
  }
  if (!have_points) h.points = h.width * h.height;
  if (h.width * h.height != h.points) {
    failAt(h.points_line, "POINTS", "WIDTH x HEIGHT = " + std::to_string(h.width * h.height),
           std::to_string(h.points));
  }
  return h;
}

}  // namespace twin::pointio
