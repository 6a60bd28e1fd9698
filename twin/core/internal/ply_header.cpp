#include "twin/core/internal/ply_header.h"

#include <algorithm>
#include <limits>

#include "twin/core/error.h"
#include "twin/core/internal/point_scan_pose.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {

const char* plyEncodingName(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::kAscii: return "ascii";
    case PlyEncoding::kBinaryLittleEndian: return "binary_little_endian";
    case PlyEncoding::kBinaryBigEndian: return "binary_big_endian";
  }
  return "?";
}

bool PlyElement::fixedSize() const {
  for (const PlyProperty& p : properties) {
    if (p.is_list) return false;
  }
  return true;
}

std::size_t PlyElement::recordBytes() const {
  std::size_t n = 0;
  for (const PlyProperty& p : properties) n += scalarSize(p.type);
  return n;
}

bool plyScalarType(std::string_view name, ScalarType& type) {
  struct Entry {
    const char* a;
    const char* b;
    ScalarType t;
  };
  static constexpr Entry kTypes[] = {
      {"char", "int8", ScalarType::kInt8},       {"uchar", "uint8", ScalarType::kUint8},
      {"short", "int16", ScalarType::kInt16},    {"ushort", "uint16", ScalarType::kUint16},
      {"int", "int32", ScalarType::kInt32},      {"uint", "uint32", ScalarType::kUint32},
      {"float", "float32", ScalarType::kFloat32}, {"double", "float64", ScalarType::kFloat64},
  };
  for (const Entry& e : kTypes) {
    if (name == e.a || name == e.b) {
      type = e.t;
      return true;
    }
  }
  return false;
}

namespace {

constexpr std::uint64_t kMaxHeaderBytes = 1u << 20;
const char* kTypeList = "char uchar short ushort int uint float double (or int8 ... float64)";

}  // namespace

PlyHeader readPlyHeader(LineReader& lines, ByteSource& source, const std::string& file) {
  PlyHeader h;
  std::string_view line;
  std::vector<std::string_view> f;
  auto where = [&] { return lineRef(long(std::max<std::uint64_t>(1, lines.lineNumber()))); };
  auto fail = [&](const std::string& field, const std::string& expected, const std::string& found) {
    throw InputError(file, where(), field, expected, found);
  };

  if (!lines.next(line)) fail("magic", "'ply' on the first line", "an empty file");
  if (trimBlank(line) != "ply") {
    fail("magic", "'ply' on the first line", quote(line.substr(0, 20)));
  }
  // Binary data follows end_header directly: only the ending of the first line ends header lines.
  lines.fixEnding(lines.firstEnding());

  bool have_format = false;
  for (;;) {
    if (source.offset() > kMaxHeaderBytes) {
      fail("header", "end_header within the first 1 MiB", "no end_header");
    }
    if (!lines.next(line)) fail("header", "end_header", "the end of the file");
    splitBlank(line, f);
    if (f.empty()) continue;
    const std::string_view key = f[0];
    if (key == "end_header") {
      if (f.size() != 1) fail("end_header", "nothing after end_header", std::string(line));
      break;
    }
    if (key == "comment" || key == "obj_info") {
      if (key == "comment") {
        const std::size_t at = line.find("comment") + 7;
        if (parseScanComment(trimBlank(line.substr(at)), h.scans, file, where())) {
          h.grids_declared = true;
        }
      }
      continue;
    }
    if (key == "format") {
      if (have_format) fail("format", "one format line", "a second one");
      if (f.size() != 3) fail("format", "format <ascii|binary_little_endian|binary_big_endian> 1.0",
                              std::string(line));
      if (f[1] == "ascii") {
        h.encoding = PlyEncoding::kAscii;
      } else if (f[1] == "binary_little_endian") {
        h.encoding = PlyEncoding::kBinaryLittleEndian;
      } else if (f[1] == "binary_big_endian") {
        h.encoding = PlyEncoding::kBinaryBigEndian;
      } else {
        fail("format", "ascii, binary_little_endian or binary_big_endian",
             quote(f[1]));
      }
      if (f[2] != "1.0" && f[2] != "1") fail("format version", "1.0", std::string(f[2]));
      if (!h.elements.empty()) fail("format", "the format line before the elements", "it after");
      have_format = true;
      continue;
    }
    if (!have_format) fail("format", "the format line second", quote(key));
    if (key == "element") {
      if (f.size() != 3) fail("element", "element <name> <count>", std::string(line));
      PlyElement e;
      e.name = std::string(f[1]);
      e.line = lines.lineNumber();
      const ParseStatus st = parseNumber(f[2], e.count);
      if (st != ParseStatus::kOk || f[2].front() == '-' || f[2].front() == '+') {
        fail("element " + e.name + " count", "a non-negative integer below 2^64",
             describeBadNumber(f[2], st == ParseStatus::kOk ? ParseStatus::kNotANumber : st));
      }
      for (const PlyElement& other : h.elements) {
        if (other.name == e.name) fail("element", "unique element names", "a second '" + e.name + "'");
      }
      h.elements.push_back(std::move(e));
      continue;
    }
    if (key == "property") {
      if (h.elements.empty()) fail("property", "an element line before its properties", "none");
      PlyProperty p;
      p.line = lines.lineNumber();
      if (f.size() >= 2 && f[1] == "list") {
        if (f.size() != 5) fail("property", "property list <count type> <item type> <name>",
                                std::string(line));
        if (!plyScalarType(f[2], p.count_type) || !isIntegerType(p.count_type)) {
          fail("list count type", "an integer type", quote(f[2]));
        }
        if (!plyScalarType(f[3], p.type)) fail("list item type", kTypeList, quote(f[3]));
        p.is_list = true;
        p.name = std::string(f[4]);
      } else {
        if (f.size() != 3) fail("property", "property <type> <name>", std::string(line));
        if (!plyScalarType(f[1], p.type)) fail("property type", kTypeList, quote(f[1]));
        p.name = std::string(f[2]);
      }
      PlyElement& e = h.elements.back();
      for (const PlyProperty& other : e.properties) {
        if (other.name == p.name) {
          fail("property", "unique property names in element " + e.name, "a second '" + p.name + "'");
        }
      }
      e.properties.push_back(std::move(p));
      continue;
    }
    fail("header", "format, comment, obj_info, element, property or end_header",
         quote(key.substr(0, 30)));
  }
  if (!have_format) fail("format", "a format line", "none");
  h.data_offset = source.offset();
  h.lines = lines.lineNumber();
  return h;
}

}  // namespace twin::pointio
