// XYZ / TXT / CSV point reader: one point per line, "x y z", "x y z intensity", "x y z r g b" or
// "x y z r g b intensity", decided by the column count of the first data line (or by a header line
// of column names such as "x,y,z,red,green,blue,intensity", also with a leading "//" as
// CloudCompare writes it). Lines starting with '#' are comments.
//
// Delimiters: if the first data line has a comma, fields are separated by commas (blanks around
// them allowed); otherwise by blanks. Every data line must have the same column count as the first,
// which turns decimal commas ("1,5 2,5 3,5") into an error naming the line instead of silently
// shifted columns. Colours are 0..255 integers, or 0..1 floats if the first data line writes them
// with a decimal point or exponent.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "twin/core/error.h"
#include "twin/core/internal/point_byte_source.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

enum class Column { kX, kY, kZ, kR, kG, kB, kIntensity, kIgnore };

bool looksInteger(std::string_view s) {
  s = withoutPlus(s);
  if (!s.empty() && s[0] == '-') s.remove_prefix(1);
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::optional<Column> columnOfName(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (n == "x") return Column::kX;
  if (n == "y") return Column::kY;
  if (n == "z") return Column::kZ;
  if (n == "r" || n == "red") return Column::kR;
  if (n == "g" || n == "green") return Column::kG;
  if (n == "b" || n == "blue") return Column::kB;
  if (n == "i" || n == "intensity" || n == "scalar_intensity") return Column::kIntensity;
  return std::nullopt;
}

class XyzDecoder final : public PointDecoder {
 public:
  explicit XyzDecoder(const std::filesystem::path& path)
      : PointDecoder(path), source_(path), lines_(source_), file_(path.string()) {
    info_.format = PointFormat::kXyz;
    info_.encoding = "ascii";
    info_.file_bytes = source_.fileSize();
    if (!nextDataLine()) return;  // an empty file is an empty cloud
    comma_ = line_.find(',') != std::string_view::npos;
    split();
    if (isHeaderLine()) {
      readHeaderLine();
      if (!nextDataLine()) {
        setAttributes();
        return;
      }
      if ((line_.find(',') != std::string_view::npos) != comma_) {
        fail(lineRef(long(lines_.lineNumber())), "delimiter", comma_ ? "commas like the header line" : "blanks like the header line", "the other kind");
      }
      split();
    } else {
      layoutFromCount();
    }
    if (tokens_.size() != columns_.size()) mismatch(header_line_);
    first_data_line_ = lines_.lineNumber();
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (columns_[c] == Column::kR || columns_[c] == Column::kG || columns_[c] == Column::kB) {
        if (!looksInteger(tokens_[c])) float_colors_ = true;
      }
    }
    setAttributes();
    pending_ = true;
  }

  std::size_t decode(PointCloud& out, std::size_t first, std::size_t max_points) override {
    // Grown as points arrive: a small file does not pay for a full chunk.
    std::size_t room = 0;
    std::size_t n = 0;
    while (n < max_points) {
      if (n == room) {
        room = std::min(max_points, std::max<std::size_t>(4096, 2 * room));
        out.resize(first + room, info_.attributes);
        chunk_lines_.resize(room);
      }
      if (!pending_) {
        if (!nextDataLine()) break;
        split();
      }
      pending_ = false;
      if (tokens_.size() != columns_.size()) mismatch(first_data_line_);
      chunk_lines_[n] = lines_.lineNumber();
      for (std::size_t c = 0; c < columns_.size(); ++c) store(columns_[c], tokens_[c], out, first + n);
      ++n;
    }
    out.resize(first + n, info_.attributes);
    return n;
  }

  std::string placeOf(std::size_t i) const override { return lineRef(long(chunk_lines_[i])); }
  std::uint64_t bytesConsumed() const override { return source_.offset(); }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& field,
                         const std::string& expected, const std::string& found) const {
    throw InputError(file_, where, field, expected, found);
  }

  // Column names start with a letter or "//"; "nan" and "inf" do too but are numbers (an all-NaN
  // first point, as PCL exports invalid points, must not be read as a header).
  bool isHeaderLine() const {
    if (tokens_.empty() || tokens_[0].empty()) return false;
    if (tokens_[0].substr(0, 2) == "//") return true;
    double v;
    return std::isalpha(static_cast<unsigned char>(tokens_[0][0])) &&
           parseNumber(tokens_[0], v) != ParseStatus::kOk;
  }

  bool nextDataLine() {
    while (lines_.next(line_)) {
      const std::string_view t = trimBlank(line_);
      if (!t.empty() && t[0] != '#') return true;
    }
    return false;
  }

  void split() {
    if (comma_) {
      splitComma(line_, tokens_);
    } else {
      splitBlank(line_, tokens_);
    }
  }

  void readHeaderLine() {
    header_line_ = lines_.lineNumber();
    bool seen[7] = {};
    for (std::string_view name : tokens_) {
      if (name.substr(0, 2) == "//") name.remove_prefix(2);
      const std::optional<Column> c = columnOfName(trimBlank(name));
      if (!c) fail(lineRef(long(header_line_)), "column name", "x, y, z, r/red, g/green, b/blue or intensity", quote(name));
      if (seen[int(*c)]) fail(lineRef(long(header_line_)), "column name", "each column once", "a second " + quote(name));
      seen[int(*c)] = true;
      columns_.push_back(*c);
    }
    if (!seen[0] || !seen[1] || !seen[2]) fail(lineRef(long(header_line_)), "columns", "x, y and z", "not all of them");
    if ((seen[3] || seen[4] || seen[5]) && !(seen[3] && seen[4] && seen[5])) {
      fail(lineRef(long(header_line_)), "columns", "r, g and b together", "only some of them");
    }
  }

  void layoutFromCount() {
    header_line_ = lines_.lineNumber();
    const std::size_t n = tokens_.size();
    if (n != 3 && n != 4 && n != 6 && n != 7) {
      fail(lineRef(long(header_line_)), "columns", "3, 4, 6 or 7 (x y z [r g b] [intensity])",
           std::to_string(n) + (comma_ ? " comma-separated fields" : " fields"));
    }
    columns_ = {Column::kX, Column::kY, Column::kZ};
    if (n >= 6) columns_.insert(columns_.end(), {Column::kR, Column::kG, Column::kB});
    if (n == 4 || n == 7) columns_.push_back(Column::kIntensity);
  }

  void setAttributes() {
    for (Column c : columns_) {
      if (c == Column::kR) info_.attributes.colors = true;
      if (c == Column::kIntensity) info_.attributes.intensity = true;
    }
  }

  [[noreturn]] void mismatch(std::uint64_t reference_line) const {
    std::string found = std::to_string(tokens_.size()) + " fields";
    if (!comma_ && line_.find(',') != std::string_view::npos) found += " with commas (decimal commas?)";
    if (comma_) found += " (a decimal comma?)";
    fail(lineRef(long(lines_.lineNumber())), "columns",
         std::to_string(columns_.size()) + (comma_ ? " comma-separated" : "") + " fields like " +
             lineRef(long(reference_line)),
         found);
  }

  void store(Column c, std::string_view tok, PointCloud& chunk, std::size_t n) {
    auto bad = [&](const char* field, const std::string& expected, ParseStatus st) {
      std::string found;
      if (comma_ && std::any_of(tok.begin(), tok.end(), isBlank)) {
        found = quote(tok) + " (a decimal comma? this file separates fields with commas)";
      } else {
        found = st == ParseStatus::kOk ? quote(tok) : describeBadNumber(tok, st);
      }
      fail(lineRef(long(lines_.lineNumber())), field, expected, found);
    };
    switch (c) {
      case Column::kX:
      case Column::kY:
      case Column::kZ: {
        float v;
        const ParseStatus st = parseNumber(tok, v);
        if (st != ParseStatus::kOk) bad(c == Column::kX ? "x" : c == Column::kY ? "y" : "z", "a coordinate within float range", st);
        chunk.positions[n][int(c)] = v;
        return;
      }
      case Column::kR:
      case Column::kG:
      case Column::kB: {
        const int ch = int(c) - int(Column::kR);
        if (float_colors_) {
          double v;
          const ParseStatus st = parseNumber(tok, v);
          if (st != ParseStatus::kOk || !(v >= 0.0 && v <= 1.0)) bad("colour", "a colour in 0..1 (as on the first data line)", st);
          chunk.colors[n][std::size_t(ch)] = std::uint8_t(std::lround(v * 255.0));
        } else {
          std::int64_t v;
          const ParseStatus st = parseNumber(tok, v);
          if (st != ParseStatus::kOk || v < 0 || v > 255) bad("colour", "an integer colour in 0..255 (as on the first data line)", st);
          chunk.colors[n][std::size_t(ch)] = std::uint8_t(v);
        }
        return;
      }
      case Column::kIntensity: {
        float v;
        const ParseStatus st = parseNumber(tok, v);
        if (st != ParseStatus::kOk) bad("intensity", "a number within float range", st);
        chunk.intensity[n] = v;
        return;
      }
      case Column::kIgnore: return;
    }
  }

  ByteSource source_;
  LineReader lines_;
  std::string file_;
  std::string_view line_;
  std::vector<std::string_view> tokens_;
  std::vector<Column> columns_;
  std::vector<std::uint64_t> chunk_lines_;
  std::uint64_t header_line_ = 0, first_data_line_ = 0;
  bool comma_ = false;
  bool float_colors_ = false;
  bool pending_ = false;  // tokens_ hold the first data line, not yet decoded
};

}  // namespace

std::unique_ptr<PointDecoder> openXyzDecoder(const std::filesystem::path& file) {
  return std::make_unique<XyzDecoder>(file);
}

}  // namespace twin::pointio
