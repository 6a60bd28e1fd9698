// PCD point reader (PCL's format, own implementation): DATA ascii, binary and binary_compressed.
// Fields x y z (required), rgb/rgba (packed 0x00RRGGBB in a 4-byte F, U or I field), intensity and
// our integer fields scan row col label instance are taken; others (normals, "_" padding,
// descriptors with COUNT > 1) are skipped. binary_compressed holds two uint32 sizes and an LZF
// stream of the points stored field by field (all x, then all y, ...), which is decompressed whole.
// Organized clouds (HEIGHT > 1) without scan/row/col fields become one ScanGrid of HEIGHT rows and
// WIDTH columns posed at the VIEWPOINT (PCL's sensor origin and orientation); PCL's NaN points are
// the empty cells.
#include <cstring>
#include <limits>

#include "twin/core/error.h"
#include "twin/core/internal/lzf.h"
#include "twin/core/internal/pcd_header.h"
#include "twin/core/internal/ply_vertex_layout.h"
#include "twin/core/internal/point_byte_source.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

std::optional<PointField> pcdFieldOfName(const std::string& n) {
  if (n == "x") return PointField::kX;
  if (n == "y") return PointField::kY;
  if (n == "z") return PointField::kZ;
  if (n == "rgb" || n == "rgba") return PointField::kRgbPacked;
  if (n == "intensity") return PointField::kIntensity;
  if (n == "scan") return PointField::kScan;
  if (n == "row") return PointField::kRow;
  if (n == "col") return PointField::kCol;
  if (n == "label") return PointField::kLabel;
  if (n == "instance") return PointField::kInstance;
  return std::nullopt;
}

class PcdDecoder final : public PointDecoder {
 public:
  explicit PcdDecoder(const std::filesystem::path& path)
      : PointDecoder(path), source_(path), lines_(source_), file_(path.string()) {
    header_ = readPcdHeader(lines_, source_, file_);
    buildSlots();
    info_.format = PointFormat::kPcd;
    info_.encoding = header_.data == PcdData::kAscii    ? "ascii"
                     : header_.data == PcdData::kBinary ? "binary"
                                                        : "binary_compressed";
    info_.declared_points = header_.points;
    info_.file_bytes = source_.fileSize();
    info_.scans = header_.scans;
    info_.grids_declared = header_.grids_declared;
    info_.attributes = attributesOf(slots_);
    organize();
    left_ = header_.points;
    checkSize();
    if (header_.data == PcdData::kBinaryCompressed) decompress();
  }

  std::size_t decode(PointCloud& out, std::size_t first, std::size_t max_points) override {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(left_, max_points));
    chunk_first_ = next_;
    if (n == 0) {
      checkNothingAfterLastPoint();
      return 0;
    }
    out.resize(first + n, info_.attributes);
    if (header_.data == PcdData::kAscii) {
      decodeAscii(out, first, n);
    } else if (header_.data == PcdData::kBinary) {
      decodeBinary(out, first, n);
    } else {
      std::vector<FieldSlot> shifted = slots_;
      for (FieldSlot& s : shifted) s.offset += std::size_t(next_) * s.stride;
      if (auto bad = decodeRecords(unpacked_.data(), n, shifted, false, out, first)) report(*bad);
    }
    if (organized_) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t g = next_ + i;
        out.scan_index[first + i] = 0;
        out.row[first + i] = std::int32_t(g / header_.width);
        out.col[first + i] = std::int32_t(g % header_.width);
      }
    }
    left_ -= n;
    next_ += n;
    return n;
  }

  std::string placeOf(std::size_t i) const override {
    const std::uint64_t p = chunk_first_ + i;
    switch (header_.data) {
      case PcdData::kAscii: return lineRef(long(chunk_lines_[i])) + " (point " + std::to_string(p) + ")";
      case PcdData::kBinary:
        return "point " + std::to_string(p) + " (byte " +
               std::to_string(header_.data_offset + p * header_.record_bytes) + ")";
      case PcdData::kBinaryCompressed: return "point " + std::to_string(p) + " (compressed data)";
    }
    return "";
  }

  std::uint64_t bytesConsumed() const override { return source_.offset(); }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& field,
                         const std::string& expected, const std::string& found) const {
    throw InputError(file_, where, field, expected, found);
  }

  void report(const BadValue& bad) const {
    fail(placeOf(bad.record), pointFieldName(bad.field), bad.expected, bad.found);
  }

  void buildSlots() {
    const std::string where = lineRef(long(header_.fields_line));
    bool seen[13] = {};
    const bool soa = header_.data == PcdData::kBinaryCompressed;
    std::size_t soa_offset = 0;
    for (const PcdField& f : header_.fields) {
      const std::optional<PointField> pf = pcdFieldOfName(f.name);
      const std::size_t base = soa ? soa_offset : f.offset;
      soa_offset += std::size_t(header_.points) * f.bytes();  // checked against the data size later
      field_slot_.push_back(-1);
      if (!pf) continue;
      if (seen[int(*pf)]) fail(where, "FIELDS", "one field for " + std::string(pointFieldName(*pf)), "a second: " + quote(f.name));
      seen[int(*pf)] = true;
      if (f.count != 1) fail(where, "COUNT of " + quote(f.name), "1", std::to_string(f.count));
      if (*pf == PointField::kRgbPacked && scalarSize(f.type) != 4) {
        fail(where, "SIZE of " + quote(f.name), "4 (packed 0x00RRGGBB)", std::to_string(scalarSize(f.type)));
      }
      if (isGridOrIdField(*pf) && !isIntegerType(f.type)) {
        fail(where, "TYPE of " + quote(f.name), "I or U (an integer field)", "F");
      }
      field_slot_.back() = int(slots_.size());
      slots_.push_back(FieldSlot{*pf, f.type, base, soa ? f.bytes() : header_.record_bytes});
      if (*pf <= PointField::kZ && f.type == ScalarType::kFloat64) info_.double_coordinates = true;
    }
    for (PointField f : {PointField::kX, PointField::kY, PointField::kZ}) {
      if (!seen[int(f)]) fail(where, "FIELDS", "x, y and z", std::string("no ") + pointFieldName(f));
    }
    const int s = seen[int(PointField::kScan)] + seen[int(PointField::kRow)] + seen[int(PointField::kCol)];
    if (s != 0 && s != 3) fail(where, "FIELDS", "scan, row and col together", "only some of them");
  }

  void organize() {
    if (header_.height <= 1 || info_.attributes.grid_index || info_.grids_declared) return;
    if (header_.width > std::uint64_t(INT32_MAX) || header_.height > std::uint64_t(INT32_MAX) ||
        header_.points > std::uint64_t(INT32_MAX)) {
      fail(lineRef(long(header_.points_line)), "WIDTH x HEIGHT", "an organized cloud below 2^31 points",
           std::to_string(header_.width) + " x " + std::to_string(header_.height));
    }
    const auto& v = header_.viewpoint;
    ScanGrid grid;
    grid.rows = std::int32_t(header_.height);
    grid.cols = std::int32_t(header_.width);
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(q.norm() > 1e-9)) fail(lineRef(long(header_.lines)), "VIEWPOINT", "a non-zero quaternion", "0 0 0 0");
    grid.T_world_scanner.linear() = q.normalized().toRotationMatrix();
    grid.T_world_scanner.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    info_.scans = {grid};
    info_.grids_declared = true;
    info_.attributes.grid_index = true;
    organized_ = true;
  }

  void checkSize() {
    const std::uint64_t remaining = source_.fileSize() - header_.data_offset;
    const std::uint64_t stride = header_.record_bytes;
    const std::string where = lineRef(long(header_.points_line ? header_.points_line : header_.lines));
    if (header_.data == PcdData::kAscii) {
      const std::uint64_t min_bytes = 2 * header_.fields.size();
      if (header_.points > remaining / min_bytes + 1) {
        fail(where, "POINTS", "at most " + std::to_string(remaining / min_bytes + 1) +
             " points in the " + std::to_string(remaining) + " bytes after the header",
             std::to_string(header_.points));
      }
      return;
    }
    if (stride == 0 || header_.points > std::numeric_limits<std::uint64_t>::max() / stride) {
      fail(where, "POINTS", "a count whose data size fits in 64 bits", std::to_string(header_.points));
    }
    if (header_.data == PcdData::kBinary && header_.points * stride > remaining) {
      const std::uint64_t whole = remaining / stride;
      fail("point " + std::to_string(whole) + " (byte " +
               std::to_string(header_.data_offset + whole * stride) + ")",
           "point data",
           std::to_string(header_.points) + " points of " + std::to_string(stride) +
               " bytes as the header declares",
           "the file ends at byte " + std::to_string(source_.fileSize()) + " after " +
               std::to_string(whole) + " whole points");
    }
  }

  // POINTS smaller than the data (a count patched wrongly, files concatenated): nothing but blank
  // space may follow the points (PCL writes the data to the last byte).
  void checkNothingAfterLastPoint() {
    if (trailing_checked_) return;
    trailing_checked_ = true;
    const std::string declared = std::to_string(header_.points) + " points as POINTS (" +
                                 lineRef(long(header_.points_line ? header_.points_line : header_.lines)) +
                                 ") declares";
    if (header_.data == PcdData::kAscii) {
      std::string_view line;
      while (lines_.next(line)) {
        if (!trimBlank(line).empty()) {
          fail(lineRef(long(lines_.lineNumber())), "point data", "the end of the file after the " + declared,
               "more data: " + quote(trimBlank(line), 30));
        }
      }
      return;
    }
    constexpr std::size_t kMaxTrailingBlanks = 64;  // a stray line end some writers append
    const std::uint64_t start = source_.offset();
    const std::uint64_t extra = source_.remaining();
    if (extra == 0) return;
    const std::string_view tail = source_.peek(std::size_t(std::min<std::uint64_t>(extra, kMaxTrailingBlanks)));
    if (extra > kMaxTrailingBlanks || tail.find_first_not_of(" \t\r\n") != std::string_view::npos) {
      fail("byte " + std::to_string(start), "point data", "the end of the file after the " + declared,
           std::to_string(extra) + " more bytes");
    }
  }

  void decompress() {
    const std::string where = "byte " + std::to_string(header_.data_offset);
    std::string_view head = source_.peek(8);
    if (head.size() < 8) fail(where, "binary_compressed sizes", "two uint32 sizes", "the end of the file");
    std::uint32_t sizes[2];
    std::memcpy(sizes, head.data(), 8);  // little endian, as PCL writes it (x86)
    source_.consume(8);
    const std::uint64_t expected = header_.points * header_.record_bytes;
    if (sizes[1] != expected) {
      fail(where, "uncompressed size", std::to_string(expected) + " bytes (POINTS x point size)",
           std::to_string(sizes[1]));
    }
    if (sizes[0] > source_.remaining()) {
      fail(where, "compressed size", "at most the " + std::to_string(source_.remaining()) +
           " bytes left in the file", std::to_string(sizes[0]));
    }
    // LZF expands at most ~ 88x (3 bytes for 264): a larger claim is not this format.
    if (expected > 100 * std::uint64_t(sizes[0]) + 1024) {
      fail(where, "uncompressed size", "at most 100 x the compressed size", std::to_string(sizes[1]));
    }
    std::string_view data = source_.peek(sizes[0]);
    unpacked_.resize(std::size_t(expected));
    if (auto why = lzfDecompress(data.data(), sizes[0], unpacked_.data(), unpacked_.size())) {
      fail(where, "binary_compressed data", "a valid LZF stream", *why);
    }
    source_.consume(sizes[0]);
  }

  void decodeBinary(PointCloud& out, std::size_t first, std::size_t n) {
    const std::size_t stride = header_.record_bytes;
    const RecordStreamResult r = decodeRecordStream(source_, stride, slots_, false, out, first, n);
    if (r.bad) report(*r.bad);
    if (r.done < n) {
      fail("point " + std::to_string(chunk_first_ + r.done) + " (byte " + std::to_string(source_.offset()) + ")",
           "point data", "a complete point of " + std::to_string(stride) + " bytes", "the end of the file");
    }
  }

  void decodeAscii(PointCloud& out, std::size_t first, std::size_t n) {
    chunk_lines_.resize(n);
    std::string_view line;
    std::string why;
    std::size_t values = 0;
    for (const PcdField& f : header_.fields) values += f.count;
    for (std::size_t i = 0; i < n; ++i) {
      do {
        if (!lines_.next(line)) {
          fail(lineRef(long(lines_.lineNumber() + 1)), "point data",
               std::to_string(header_.points) + " point lines as POINTS declares",
               "the end of the file after " + std::to_string(chunk_first_ + i));
        }
      } while (trimBlank(line).empty());
      chunk_lines_[i] = lines_.lineNumber();
      splitBlank(line, tokens_);
      if (tokens_.size() != values) {
        fail(placeOf(i), "point", std::to_string(values) + " values (the COUNTs of the fields)",
             std::to_string(tokens_.size()));
      }
      std::size_t t = 0;
      for (std::size_t fi = 0; fi < header_.fields.size(); ++fi) {
        const int slot = field_slot_[fi];
        if (slot >= 0) {
          const FieldSlot& s = slots_[std::size_t(slot)];
          const std::string_view tok = tokens_[t];
          if (s.field == PointField::kRgbPacked) {
            storePackedRgb(tok, out, first + i, i);
          } else if (!storeTextValue(s.field, s.type, tok, out, first + i, why)) {
            fail(placeOf(i), header_.fields[fi].name, why, quote(tok));
          }
        }
        t += header_.fields[fi].count;
      }
    }
  }

  // PCL writes packed rgb in ascii as the uint32 integer; older files print the float.
  void storePackedRgb(std::string_view tok, PointCloud& out, std::size_t k, std::size_t i) {
    std::uint32_t bits = 0;
    if (parseNumber(tok, bits) != ParseStatus::kOk) {
      float f;
      if (parseNumber(tok, f) != ParseStatus::kOk) {
        fail(placeOf(i), "rgb", "a packed colour (uint32 or float bits)", quote(tok));
      }
      std::memcpy(&bits, &f, 4);
    }
    out.colors[k] = Rgb8{std::uint8_t(bits >> 16), std::uint8_t(bits >> 8), std::uint8_t(bits)};
  }

  ByteSource source_;
  LineReader lines_;
  std::string file_;
  PcdHeader header_;
  std::vector<FieldSlot> slots_;
  std::vector<int> field_slot_;  // per header field: slot index or -1
  bool organized_ = false;
  std::uint64_t left_ = 0, next_ = 0, chunk_first_ = 0;
  std::vector<std::uint64_t> chunk_lines_;
  std::vector<std::string_view> tokens_;
  std::vector<char> unpacked_;
  bool trailing_checked_ = false;
};

}  // namespace

std::unique_ptr<PointDecoder> openPcdDecoder(const std::filesystem::path& file) {
  return std::make_unique<PcdDecoder>(file);
}

}  // namespace twin::pointio
