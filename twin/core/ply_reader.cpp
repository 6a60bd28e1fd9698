// PLY point reader: ascii, binary_little_endian and binary_big_endian vertex elements, streamed.
// Binary vertices of constant size are decoded straight from the read buffer by
// decodeRecords (memcpy loads, field by field); vertices with list properties go through a packed
// staging record first. Elements before the vertex element are skipped, those after it ignored.
#include <cstring>
#include <limits>

#include "twin/core/error.h"
#include "twin/core/internal/ply_header.h"
#include "twin/core/internal/ply_vertex_layout.h"
#include "twin/core/internal/point_byte_source.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

class PlyDecoder final : public PointDecoder {
 public:
  explicit PlyDecoder(const std::filesystem::path& path)
      : PointDecoder(path), source_(path), lines_(source_), file_(path.string()) {
    header_ = readPlyHeader(lines_, source_, file_);
    findVertexElement();
    layout_ = plyVertexLayout(*vertex_, file_);
    swap_ = header_.encoding == PlyEncoding::kBinaryBigEndian;
    info_.format = PointFormat::kPly;
    info_.encoding = plyEncodingName(header_.encoding);
    info_.attributes = layout_.attributes;
    info_.double_coordinates = layout_.double_coordinates;
    info_.declared_points = vertex_->count;
    info_.scans = header_.scans;
    info_.grids_declared = header_.grids_declared;
    info_.file_bytes = source_.fileSize();
    left_ = vertex_->count;
    skipElementsBeforeVertex();
    checkVertexCountAgainstFileSize();
    if (!layout_.fixed) staging_.resize(layout_.stride);
  }

  std::size_t decode(PointCloud& out, std::size_t first, std::size_t max_points) override {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(left_, max_points));
    chunk_first_ = next_;
    if (n == 0) {
      checkNothingAfterLastVertex();
      return 0;
    }
    out.resize(first + n, info_.attributes);
    if (header_.encoding == PlyEncoding::kAscii) {
      decodeAscii(out, first, n);
    } else if (layout_.fixed) {
      decodeFixed(out, first, n);
    } else {
      decodeVariable(out, first, n);
    }
    left_ -= n;
    next_ += n;
    return n;
  }

  std::string placeOf(std::size_t i) const override {
    const std::uint64_t v = chunk_first_ + i;
    if (header_.encoding == PlyEncoding::kAscii) {
      return lineRef(long(chunk_lines_[i])) + " (vertex " + std::to_string(v) + ")";
    }
    const std::uint64_t byte =
        layout_.fixed ? vertex_offset_ + v * layout_.stride : chunk_offsets_[i];
    return "vertex " + std::to_string(v) + " (byte " + std::to_string(byte) + ")";
  }

  std::uint64_t bytesConsumed() const override { return source_.offset(); }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& field,
                         const std::string& expected, const std::string& found) const {
    throw InputError(file_, where, field, expected, found);
  }

  void findVertexElement() {
    for (std::size_t e = 0; e < header_.elements.size(); ++e) {
      if (header_.elements[e].name == "vertex") {
        vertex_ = &header_.elements[e];
        vertex_index_ = e;
        return;
      }
    }
    fail("header", "element vertex", "an element vertex", "none");
  }

  // A variable-size binary record at the current position: its length, with its scalars copied
  // packed into `staging` (if given). `what` names the record in errors.
  std::size_t walkRecord(const PlyElement& e, char* staging, const std::string& what) {
    std::size_t pos = 0;
    auto need = [&](std::size_t bytes) -> const char* {
      std::string_view v = source_.peek(pos + bytes);
      if (v.size() < pos + bytes) {
        fail(what + " (byte " + std::to_string(source_.offset()) + ")", "element " + e.name,
             "a complete record", "the end of the file at byte " + std::to_string(source_.fileSize()));
      }
      return v.data() + pos;
    };
    for (const PlyProperty& p : e.properties) {
      if (!p.is_list) {
        const std::size_t size = scalarSize(p.type);
        const char* src = need(size);
        if (staging) {
          std::memcpy(staging, src, size);
          staging += size;
        }
        pos += size;
        continue;
      }
      const std::size_t csize = scalarSize(p.count_type);
      const char* cp = need(csize);
      std::uint64_t count = 0;
      bool negative = false;
      char bytes[8];
      for (std::size_t i = 0; i < csize; ++i) bytes[i] = swap_ ? cp[csize - 1 - i] : cp[i];
      switch (p.count_type) {
        case ScalarType::kInt8: { std::int8_t v; std::memcpy(&v, bytes, 1); negative = v < 0; count = std::uint64_t(v); break; }
        case ScalarType::kUint8: { std::uint8_t v; std::memcpy(&v, bytes, 1); count = v; break; }
        case ScalarType::kInt16: { std::int16_t v; std::memcpy(&v, bytes, 2); negative = v < 0; count = std::uint64_t(v); break; }
        case ScalarType::kUint16: { std::uint16_t v; std::memcpy(&v, bytes, 2); count = v; break; }
        case ScalarType::kInt32: { std::int32_t v; std::memcpy(&v, bytes, 4); negative = v < 0; count = std::uint64_t(v); break; }
        default: { std::uint32_t v; std::memcpy(&v, bytes, 4); count = v; break; }
      }
      if (negative) {
        fail(what + " (byte " + std::to_string(source_.offset() + pos) + ")", "list " + p.name,
             "a non-negative count", "a negative one");
      }
      pos += csize;
      const std::uint64_t item_bytes = count * scalarSize(p.type);  // count < 2^32: no overflow
      if (item_bytes > source_.remaining()) {
        fail(what + " (byte " + std::to_string(source_.offset() + pos) + ")", "list " + p.name,
             "a list within the file", std::to_string(count) + " items");
      }
      need(std::size_t(item_bytes));
      pos += std::size_t(item_bytes);
    }
    return pos;
  }

  void skipElementsBeforeVertex() {
    for (std::size_t e = 0; e < vertex_index_; ++e) {
      const PlyElement& el = header_.elements[e];
      if (header_.encoding == PlyEncoding::kAscii) {
        std::string_view line;
        for (std::uint64_t k = 0; k < el.count;) {
          if (!lines_.next(line)) {
            fail(lineRef(long(lines_.lineNumber())), "element " + el.name,
                 std::to_string(el.count) + " lines", "the end of the file after " + std::to_string(k));
          }
          if (!trimBlank(line).empty()) ++k;
        }
      } else if (el.fixedSize()) {
        const std::size_t rec = el.recordBytes();
        if (rec != 0 && el.count > source_.remaining() / rec) {
          fail("byte " + std::to_string(source_.offset()), "element " + el.name,
               std::to_string(el.count) + " records of " + std::to_string(rec) + " bytes",
               "only " + std::to_string(source_.remaining()) + " bytes left in the file");
        }
        std::uint64_t bytes = el.count * rec;
        while (bytes > 0) {
          const std::size_t step = std::size_t(std::min<std::uint64_t>(bytes, 1u << 22));
          source_.peek(step);
          source_.consume(step);
          bytes -= step;
        }
      } else {
        for (std::uint64_t k = 0; k < el.count; ++k) {
          source_.consume(walkRecord(el, nullptr, "element " + el.name + " record " + std::to_string(k)));
        }
      }
    }
    vertex_offset_ = source_.offset();
  }

  // Before reading anything: a vertex count the file cannot hold is an error now, not an
  // allocation or a late surprise (the byte and vertex where the data would run out are named).
  void checkVertexCountAgainstFileSize() {
    const std::uint64_t remaining = source_.fileSize() - vertex_offset_;
    if (header_.encoding == PlyEncoding::kAscii) {
      // Every property takes at least one character and one separator.
      const std::uint64_t min_bytes = 2 * std::max<std::size_t>(1, vertex_->properties.size());
      if (vertex_->count > remaining / min_bytes + 1) {
        fail(lineRef(long(vertex_->line)), "element vertex count",
             "at most " + std::to_string(remaining / min_bytes + 1) + " vertices in the " +
                 std::to_string(remaining) + " bytes after the header",
             std::to_string(vertex_->count));
      }
      return;
    }
    if (!layout_.fixed) {
      // Variable-size records: at least their scalars and list counts (walkRecord finds the rest).
      std::uint64_t min_bytes = 0;
      for (const PlyProperty& p : vertex_->properties) {
        min_bytes += scalarSize(p.is_list ? p.count_type : p.type);
      }
      if (min_bytes > 0 && vertex_->count > remaining / min_bytes) {
        fail(lineRef(long(vertex_->line)), "element vertex count",
             "at most " + std::to_string(remaining / min_bytes) + " vertices of at least " +
                 std::to_string(min_bytes) + " bytes in the " + std::to_string(remaining) +
                 " bytes after the header",
             std::to_string(vertex_->count));
      }
      return;
    }
    const std::uint64_t stride = layout_.stride;
    if (stride == 0 || vertex_->count > std::numeric_limits<std::uint64_t>::max() / stride) {
      fail(lineRef(long(vertex_->line)), "element vertex count",
           "a count whose data size fits in 64 bits", std::to_string(vertex_->count));
    }
    if (vertex_->count * stride > remaining) {
      const std::uint64_t whole = remaining / stride;
      fail("vertex " + std::to_string(whole) + " (byte " +
               std::to_string(vertex_offset_ + whole * stride) + ")",
           "vertex data",
           std::to_string(vertex_->count) + " vertices of " + std::to_string(stride) +
               " bytes as the header (" + lineRef(long(vertex_->line)) + ") declares",
           "the file ends at byte " + std::to_string(source_.fileSize()) + " after " +
               std::to_string(whole) + " whole vertices");
    }
  }

  // A header that declares fewer vertices than the file holds (a writer that patched the count
  // wrongly, two files concatenated): when the vertex element is the last one, nothing but blank
  // space may follow its data. Elements after the vertex element are not parsed, so their data
  // cannot be told from extra vertices and is left alone.
  void checkNothingAfterLastVertex() {
    if (trailing_checked_ || vertex_index_ + 1 != header_.elements.size()) return;
    trailing_checked_ = true;
    const std::string declared = std::to_string(vertex_->count) + " vertices as the header (" +
                                 lineRef(long(vertex_->line)) + ") declares";
    if (header_.encoding == PlyEncoding::kAscii) {
      std::string_view line;
      while (lines_.next(line)) {
        if (!trimBlank(line).empty()) {
          fail(lineRef(long(lines_.lineNumber())), "vertex data", "the end of the file after the " + declared,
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
    const bool blank = extra <= kMaxTrailingBlanks &&
                       tail.find_first_not_of(" \t\r\n") == std::string_view::npos;
    if (!blank) {
      fail("byte " + std::to_string(start), "vertex data", "the end of the file after the " + declared,
           std::to_string(extra) + " more bytes" +
               (layout_.fixed ? " (" + std::to_string(extra / layout_.stride) + " whole vertices of " +
                                    std::to_string(layout_.stride) + " bytes)"
                              : std::string()));
    }
  }

  void report(const BadValue& bad, std::size_t chunk_index) const {
    fail(placeOf(chunk_index), pointFieldName(bad.field), bad.expected, bad.found);
  }

  void decodeFixed(PointCloud& out, std::size_t first, std::size_t n) {
    const std::size_t stride = layout_.stride;
    const RecordStreamResult r = decodeRecordStream(source_, stride, layout_.slots, swap_, out, first, n);
    if (r.bad) report(*r.bad, r.bad->record);
    if (r.done < n) {
      fail("vertex " + std::to_string(chunk_first_ + r.done) + " (byte " + std::to_string(source_.offset()) + ")",
           "vertex data", "a complete vertex of " + std::to_string(stride) + " bytes",
           "the end of the file at byte " + std::to_string(source_.offset() + r.bytes_seen));
    }
  }

  void decodeVariable(PointCloud& out, std::size_t first, std::size_t n) {
    chunk_offsets_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      chunk_offsets_[i] = source_.offset();
      const std::size_t len = walkRecord(*vertex_, staging_.data(), "vertex " + std::to_string(chunk_first_ + i));
      if (auto bad = decodeRecords(staging_.data(), 1, layout_.slots, swap_, out, first + i)) {
        report(*bad, i);
      }
      source_.consume(len);
    }
  }

  void decodeAscii(PointCloud& out, std::size_t first, std::size_t n) {
    chunk_lines_.resize(n);
    std::string_view line;
    std::string why;
    for (std::size_t i = 0; i < n; ++i) {
      do {
        if (!lines_.next(line)) {
          fail(lineRef(long(lines_.lineNumber() + 1)), "vertex data",
               std::to_string(vertex_->count) + " vertex lines as the header declares",
               "the end of the file after " + std::to_string(chunk_first_ + i));
        }
      } while (trimBlank(line).empty());
      chunk_lines_[i] = lines_.lineNumber();
      splitBlank(line, tokens_);
      std::size_t t = 0;
      const auto& props = vertex_->properties;
      for (std::size_t p = 0; p < props.size(); ++p) {
        if (t >= tokens_.size()) {
          // A short line must not leave the missing properties at 0.
          fail(placeOf(i), "vertex", "the values of the " + std::to_string(props.size()) + " properties",
               std::to_string(tokens_.size()) + " values (no " + props[p].name + ")");
        }
        if (props[p].is_list) {
          std::uint64_t count = 0;
          if (parseNumber(tokens_[t], count) != ParseStatus::kOk) {
            fail(placeOf(i), "list " + props[p].name, "a list count", describeBadNumber(tokens_[t], ParseStatus::kNotANumber));
          }
          t += 1 + std::size_t(std::min<std::uint64_t>(count, tokens_.size()));
          continue;
        }
        const int slot = layout_.slot_of_property[p];
        if (slot >= 0) {
          const FieldSlot& s = layout_.slots[std::size_t(slot)];
          if (!storeTextValue(s.field, s.type, tokens_[t], out, first + i, why)) {
            fail(placeOf(i), props[p].name, why, quote(tokens_[t].substr(0, 40)));
          }
        }
        ++t;
      }
      if (t != tokens_.size()) {
        fail(placeOf(i), "vertex", "the values of the " + std::to_string(props.size()) + " properties",
             std::to_string(tokens_.size()) + " values");
      }
    }
  }

  ByteSource source_;
  LineReader lines_;
  std::string file_;
  PlyHeader header_;
  const PlyElement* vertex_ = nullptr;
  std::size_t vertex_index_ = 0;
  PlyVertexLayout layout_;
  bool swap_ = false;
  std::uint64_t vertex_offset_ = 0;
  std::uint64_t left_ = 0, next_ = 0, chunk_first_ = 0;
  std::vector<std::uint64_t> chunk_lines_, chunk_offsets_;
  std::vector<char> staging_;
  std::vector<std::string_view> tokens_;
  bool trailing_checked_ = false;
};

}  // namespace

std::unique_ptr<PointDecoder> openPlyDecoder(const std::filesystem::path& file) {
  return std::make_unique<PlyDecoder>(file);
}

}  // namespace twin::pointio
