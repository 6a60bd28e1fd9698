// Leica PTX reader. A PTX file is a sequence of scans; each scan is a 10-line header
//
//   columns / rows / scanner position (3) / scanner x, y, z axes (3 lines of 3) /
//   4x4 registration matrix (4 lines of 4, row-vector convention: [x y z 1] * M)
//
// followed by columns x rows point lines, column after column, "x y z intensity [r g b]" in the
// scanner frame; "0 0 0" marks a cell without a return. The matrix convention follows PDAL's
// readers.ptx (its complex-transform.ptx sample: the last matrix line is the translation and
// equals the scanner position line; the first three equal the axis lines), so world = M^T * [p 1].
#include <algorithm>
#include <cmath>
#include <limits>

#include "twin/core/error.h"
#include "twin/core/internal/point_byte_source.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_scan_pose.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

constexpr const char* kPointForm = "4 or 7 numbers (x y z intensity [r g b])";

class PtxDecoder final : public PointDecoder {
 public:
  explicit PtxDecoder(const std::filesystem::path& path)
      : PointDecoder(path), source_(path), lines_(source_), file_(path.string()) {
    info_.format = PointFormat::kPtx;
    info_.encoding = "ascii";
    info_.attributes.intensity = true;
    info_.attributes.grid_index = true;
    info_.grids_declared = true;
    info_.double_coordinates = true;
    info_.file_bytes = source_.fileSize();
    if (!readScanHeader()) fail(lineRef(1), "scan header", "a PTX scan header", "an empty file");
    // The first point line fixes the columns of the whole file (colours or not). At the end of the
    // file decode() reports the missing points.
    if (nextContentLine()) {
      splitBlank(line_, tokens_);
      if (tokens_.size() != 4 && tokens_.size() != 7) {
        fail(lineRef(long(lines_.lineNumber())), pointWhat(), kPointForm,
             std::to_string(tokens_.size()) + " numbers");
      }
      columns_ = tokens_.size();
      pending_ = true;
    }
    info_.attributes.colors = columns_ == 7;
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
      if (cells_left_ == 0 && !readScanHeader()) break;
      if (!pending_) {
        if (!nextContentLine()) {
          fail(lineRef(long(lines_.lineNumber() + 1)) + " (end of file)", pointWhat(),
               scanSizeText() + " point lines",
               std::to_string(cell_) + " point lines before the file ends");
        }
        splitBlank(line_, tokens_);
      }
      pending_ = false;
      if (decodePoint(out, first + n, n)) ++n;
    }
    out.resize(first + n, info_.attributes);
    return n;
  }

  std::string placeOf(std::size_t i) const override {
    return lineRef(long(chunk_lines_[i]));
  }

  std::uint64_t bytesConsumed() const override { return source_.offset(); }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& field,
                         const std::string& expected, const std::string& found) const {
    throw InputError(file_, where, field, expected, found);
  }

  bool nextContentLine() {
    while (lines_.next(line_)) {
      if (!trimBlank(line_).empty()) return true;
    }
    return false;
  }

  std::string pointWhat() const {
    return "scan " + std::to_string(scan_) + " point " + std::to_string(cell_);
  }
  std::string scanSizeText() const {
    const ScanGrid& g = info_.scans[std::size_t(scan_)];
    return "scan " + std::to_string(scan_) + " (header at " + lineRef(long(header_line_)) +
           ") declares " + std::to_string(g.cols) + " columns x " + std::to_string(g.rows) +
           " rows = " + std::to_string(g.cellCount());
  }

  // Reads `count` numbers from the next line into v; `what` names the header line.
  void headerNumbers(double* v, std::size_t count, const std::string& what) {
    if (!nextContentLine()) {
      fail(lineRef(long(lines_.lineNumber() + 1)) + " (end of file)", what,
           std::to_string(count) + " numbers", "the end of the file inside a scan header");
    }
    splitBlank(line_, tokens_);
    if (tokens_.size() != count) {
      std::string found = std::to_string(tokens_.size()) + " numbers";
      if (scan_ >= 0 && (tokens_.size() == 4 || tokens_.size() == 7) && count == 1) {
        found += " (more point lines than " + scanSizeText() + "?)";
      }
      fail(lineRef(long(lines_.lineNumber())), what, std::to_string(count) + " numbers", found);
    }
    for (std::size_t i = 0; i < count; ++i) {
      const ParseStatus st = parseNumber(tokens_[i], v[i]);
      if (st != ParseStatus::kOk || !std::isfinite(v[i])) {
        fail(lineRef(long(lines_.lineNumber())), what, "a finite number",
             st == ParseStatus::kOk ? quote(tokens_[i]) : describeBadNumber(tokens_[i], st));
      }
    }
  }

  // False at the end of the file (before any header line).
  bool readScanHeader() {
    if (!nextContentLine()) return false;
    pending_header_line_ = true;
    const int next_scan = scan_ + 1;
    const std::string s = "scan " + std::to_string(next_scan);
    const std::uint64_t header_line = lines_.lineNumber();  // header_line_ still names the last scan
    double cols = 0, rows = 0, pos[3], axes[9], m[16];
    readCount(cols, s + " column count");
    readCount(rows, s + " row count");
    if (cols * rows > double(std::numeric_limits<std::int32_t>::max())) {
      fail(lineRef(long(header_line)), s + " grid size", "columns x rows < 2^31",
           std::to_string(std::int64_t(cols)) + " x " + std::to_string(std::int64_t(rows)));
    }
    headerNumbers(pos, 3, s + " scanner position");
    for (int a = 0; a < 3; ++a) headerNumbers(axes + 3 * a, 3, s + " scanner axis " + "xyz"[a]);
    const std::uint64_t matrix_line = lines_.lineNumber() + 1;
    for (int r = 0; r < 4; ++r) headerNumbers(m + 4 * r, 4, s + " registration matrix row " + std::to_string(r + 1));
    // Row-vector file matrix M -> column-vector world_from_scanner = M^T.
    Eigen::Matrix4d world_from_scanner;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) world_from_scanner(c, r) = m[4 * r + c];
    }
    ScanGrid grid;
    grid.cols = std::int32_t(cols);
    grid.rows = std::int32_t(rows);
    if (auto why = setScanPose(world_from_scanner, grid)) {
      fail(lineRef(long(matrix_line)) + "-" + std::to_string(matrix_line + 3), s + " registration matrix",
           "an invertible rigid or affine transform", *why);
    }
    // The position and axis lines should repeat the matrix; say so when they do not.
    double worst = 0;
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(pos[i] - world_from_scanner(i, 3)) /
                                  std::max(1.0, std::abs(pos[i])));
      for (int a = 0; a < 3; ++a) worst = std::max(worst, std::abs(axes[3 * a + i] - world_from_scanner(i, a)));
    }
    if (worst > 1e-4) {
      info_.notes.push_back(s + " (" + lineRef(long(header_line)) +
                            "): the scanner position/axis lines differ from the registration "
                            "matrix; the matrix is applied to the points");
    }
    info_.scans.push_back(std::move(grid));
    scan_ = next_scan;
    header_line_ = header_line;
    cell_ = 0;
    cells_left_ = std::uint64_t(cols) * std::uint64_t(rows);
    rows_ = std::uint64_t(rows);
    A_ = world_from_scanner;
    return true;
  }

  // Column/row counts: positive integers with rows x cols < 2^31. The first already sits in line_
  // when pending_header_line_ is set.
  void readCount(double& v, const std::string& what) {
    if (!pending_header_line_ && !nextContentLine()) {
      fail(lineRef(long(lines_.lineNumber() + 1)) + " (end of file)", what, "an integer",
           "the end of the file inside a scan header");
    }
    pending_header_line_ = false;
    splitBlank(line_, tokens_);
    std::int64_t n = 0;
    std::string found;
    if (tokens_.size() != 1) {
      found = std::to_string(tokens_.size()) + " numbers";
      if (scan_ >= 0 && (tokens_.size() == 4 || tokens_.size() == 7)) {
        found += " (more point lines than " + scanSizeText() + "?)";
      }
    } else if (parseNumber(tokens_[0], n) != ParseStatus::kOk || n <= 0 || n > (1 << 24)) {
      found = quote(tokens_[0]);
    }
    if (!found.empty()) {
      fail(lineRef(long(lines_.lineNumber())), what, "one integer in 1..16777216", found);
    }
    v = double(n);
  }

  // Point k of `out`, raw point n of this decode.
  bool decodePoint(PointCloud& out, std::size_t k_out, std::size_t n) {
    const std::uint64_t line = lines_.lineNumber();
    if (tokens_.size() != columns_) {
      std::string expected = columns_ == 0 ? kPointForm : std::to_string(columns_) + " numbers like the first point line";
      std::string found = std::to_string(tokens_.size()) + " numbers";
      if (tokens_.size() == 1) found += " (fewer point lines than " + scanSizeText() + "?)";
      fail(lineRef(long(line)), pointWhat(), expected, found);
    }
    double p[3];
    for (int a = 0; a < 3; ++a) {
      const ParseStatus st = parseNumber(tokens_[std::size_t(a)], p[a]);
      if (st != ParseStatus::kOk) fail(lineRef(long(line)), pointWhat() + ' ' + "xyz"[a], "a number", describeBadNumber(tokens_[std::size_t(a)], st));
    }
    const std::uint64_t k = cell_++;
    --cells_left_;
    if (p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0) {
      ++missing_cells_;
      return false;
    }
    float intensity;
    const ParseStatus st = parseNumber(tokens_[3], intensity);
    if (st != ParseStatus::kOk) fail(lineRef(long(line)), pointWhat() + " intensity", "a number", describeBadNumber(tokens_[3], st));
    const Eigen::Vector3d w = A_.topLeftCorner<3, 3>() * Eigen::Vector3d(p[0], p[1], p[2]) + A_.block<3, 1>(0, 3);
    for (int a = 0; a < 3; ++a) {
      if (std::isfinite(w[a]) && std::abs(w[a]) > double(std::numeric_limits<float>::max())) {
        fail(lineRef(long(line)), pointWhat(), "world coordinates within float range", std::to_string(w[a]));
      }
    }
    out.positions[k_out] = w.cast<float>();
    out.intensity[k_out] = intensity;
    out.scan_index[k_out] = scan_;
    out.row[k_out] = std::int32_t(k % rows_);
    out.col[k_out] = std::int32_t(k / rows_);
    if (columns_ == 7) {
      for (int c = 0; c < 3; ++c) {
        std::int64_t v = -1;
        if (parseNumber(tokens_[std::size_t(4 + c)], v) != ParseStatus::kOk || v < 0 || v > 255) {
          fail(lineRef(long(line)), pointWhat() + " colour", "an integer in 0..255", quote(tokens_[std::size_t(4 + c)]));
        }
        out.colors[k_out][std::size_t(c)] = std::uint8_t(v);
      }
    }
    chunk_lines_[n] = line;
    return true;
  }

  ByteSource source_;
  LineReader lines_;
  std::string file_;
  std::string_view line_;
  std::vector<std::string_view> tokens_;
  std::vector<std::uint64_t> chunk_lines_;
  int scan_ = -1;
  std::uint64_t header_line_ = 0;
  std::uint64_t cell_ = 0, cells_left_ = 0, rows_ = 1;
  std::size_t columns_ = 0;
  bool pending_ = false;              // tokens_ hold the first point line, not yet decoded
  bool pending_header_line_ = false;  // line_ holds the first header line
  Eigen::Matrix4d A_ = Eigen::Matrix4d::Identity();
};

}  // namespace

std::unique_ptr<PointDecoder> openPtxDecoder(const std::filesystem::path& file) {
  return std::make_unique<PtxDecoder>(file);
}

}  // namespace twin::pointio
