// Leica PTX writer: one block per ScanGrid (header as described in ptx_reader.cpp), points column by
// column in the scanner frame (world points mapped back through the inverse registration and
// printed with round-trip precision, so that reading them back gives the same floats), "0 0 0 0.5"
// (and "0 0 0" colour) in cells without a point.
#include <ostream>

#include "twin/core/error.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

void putNumbers(TextBuffer& text, std::initializer_list<double> values) {
  char* p = text.reserve(40 * values.size() + 2);
  bool first = true;
  for (double v : values) {
    if (!first) *p++ = ' ';
    first = false;
    p = formatNumber(p, v);
  }
  *p++ = '\n';
  text.commit(p);
}

}  // namespace

void writePtx(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file) {
  const std::string f = file.string();
  if (cloud.scans.empty()) {
    throw InputError(f, "", "scans", "at least one scan grid (PTX stores grid scans)", "none");
  }
  if (!cloud.empty() && !cloud.hasGridIndex()) {
    throw InputError(f, "", "points", "scan/row/col of every point (PTX stores grid scans)",
                     "a cloud without grid indices");
  }
  // Points per cell, from the grid indices (cell_to_point may be unbuilt).
  std::vector<std::vector<std::int32_t>> cells(cloud.scans.size());
  for (std::size_t s = 0; s < cloud.scans.size(); ++s) {
    const ScanGrid& g = cloud.scans[s];
    if (g.rows <= 0 || g.cols <= 0) {
      throw InputError(f, "scan " + std::to_string(s), "grid size", "at least 1 x 1",
                       std::to_string(g.rows) + " x " + std::to_string(g.cols));
    }
    cells[s].assign(std::size_t(g.cellCount()), ScanGrid::kEmpty);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto s = std::size_t(cloud.scan_index[i]);
    std::int32_t& cell = cells[s][std::size_t(cloud.row[i]) * std::size_t(cloud.scans[s].cols) +
                                  std::size_t(cloud.col[i])];
    if (cell != ScanGrid::kEmpty) {
      throw InputError(f, "point " + std::to_string(i), "scan/row/col", "one point per grid cell",
                       "the cell of point " + std::to_string(cell));
    }
    cell = std::int32_t(i);
  }

  TextBuffer text(out);
  const bool colors = cloud.hasColors();
  for (std::size_t s = 0; s < cloud.scans.size(); ++s) {
    const ScanGrid& g = cloud.scans[s];
    const Eigen::Affine3d a = g.worldFromScanner();
    const Eigen::Affine3d inv = a.inverse(Eigen::Affine);
    const Eigen::Matrix4d m = a.matrix();
    text.append(std::to_string(g.cols) + "\n" + std::to_string(g.rows) + "\n");
    putNumbers(text, {m(0, 3), m(1, 3), m(2, 3)});
    for (int c = 0; c < 3; ++c) putNumbers(text, {m(0, c), m(1, c), m(2, c)});
    // Row-vector matrix: file line r is column r of the column-vector matrix.
    for (int c = 0; c < 4; ++c) putNumbers(text, {m(0, c), m(1, c), m(2, c), m(3, c)});
    for (std::int32_t col = 0; col < g.cols; ++col) {
      for (std::int32_t row = 0; row < g.rows; ++row) {
        const std::int32_t i = cells[s][std::size_t(row) * std::size_t(g.cols) + std::size_t(col)];
        if (i == ScanGrid::kEmpty) {
          text.append(colors ? "0 0 0 0.5 0 0 0\n" : "0 0 0 0.5\n");
          continue;
        }
        const Eigen::Vector3d q = inv * cloud.positions[std::size_t(i)].cast<double>();
        char* p = text.reserve(160);
        for (int k = 0; k < 3; ++k) {
          p = formatNumber(p, q[k]);
          *p++ = ' ';
        }
        p = formatNumber(p, cloud.hasIntensity() ? cloud.intensity[std::size_t(i)] : 0.5f);
        if (colors) {
          for (std::uint8_t ch : cloud.colors[std::size_t(i)]) {
            *p++ = ' ';
            p = formatNumber(p, std::int64_t(ch));
          }
        }
        *p++ = '\n';
        text.commit(p);
      }
    }
  }
  text.flush();
}

}  // namespace twin::pointio
