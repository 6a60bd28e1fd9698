// PLY point writer: one vertex element with x y z (float or double), red green blue (uchar),
// intensity (float), scan row col label instance (int) as the cloud has them, and the scan grids
// as "comment twin_scan" lines. Ascii numbers are the shortest text that reads back to the same
// value; binary records are packed into 1 MiB blocks.
#include <ostream>

#include "twin/core/internal/point_binary_records.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_scan_pose.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

std::string plyHeader(const PointCloud& cloud, const PointWriteOptions& options) {
  std::string h = "ply\nformat ";
  h += !options.binary ? "ascii" : options.big_endian ? "binary_big_endian" : "binary_little_endian";
  h += " 1.0\ncomment written by HarnessTwin\n";
  for (std::size_t s = 0; s < cloud.scans.size(); ++s) {
    h += "comment " + formatScanComment(s, cloud.scans[s]) + "\n";
  }
  h += "element vertex " + std::to_string(cloud.size()) + "\n";
  const char* coord = options.double_coordinates ? "double" : "float";
  for (const char* axis : {"x", "y", "z"}) h += std::string("property ") + coord + " " + axis + "\n";
  if (cloud.hasColors()) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (cloud.hasIntensity()) h += "property float intensity\n";
  if (cloud.hasGridIndex()) h += "property int scan\nproperty int row\nproperty int col\n";
  if (cloud.hasLabels()) h += "property int label\n";
  if (cloud.hasInstances()) h += "property int instance\n";
  h += "end_header\n";
  return h;
}

void writeBinary(std::ostream& out, const PointCloud& c, const PointWriteOptions& o) {
  const bool be = o.big_endian;
  const bool dbl = o.double_coordinates;
  const std::size_t stride = (dbl ? 24 : 12) + (c.hasColors() ? 3 : 0) + (c.hasIntensity() ? 4 : 0) +
                             (c.hasGridIndex() ? 12 : 0) + (c.hasLabels() ? 4 : 0) +
                             (c.hasInstances() ? 4 : 0);
  const std::size_t per_block = std::max<std::size_t>(1, (1u << 20) / stride);
  std::vector<char> block(per_block * stride);
  for (std::size_t first = 0; first < c.size(); first += per_block) {
    const std::size_t n = std::min(per_block, c.size() - first);
    char* p = block.data();
    for (std::size_t i = first; i < first + n; ++i) {
      const Eigen::Vector3f& q = c.positions[i];
      for (int a = 0; a < 3; ++a) p = dbl ? putScalar(p, double(q[a]), be) : putScalar(p, q[a], be);
      if (c.hasColors()) {
        for (int ch = 0; ch < 3; ++ch) *p++ = char(c.colors[i][std::size_t(ch)]);
      }
      if (c.hasIntensity()) p = putScalar(p, c.intensity[i], be);
      if (c.hasGridIndex()) {
        p = putScalar(p, c.scan_index[i], be);
        p = putScalar(p, c.row[i], be);
        p = putScalar(p, c.col[i], be);
      }
      if (c.hasLabels()) p = putScalar(p, c.label[i], be);
      if (c.hasInstances()) p = putScalar(p, c.instance[i], be);
    }
    out.write(block.data(), std::streamsize(p - block.data()));
  }
}

void writeAscii(std::ostream& out, const PointCloud& c, const PointWriteOptions& o) {
  TextBuffer text(out);
  for (std::size_t i = 0; i < c.size(); ++i) {
    char* p = text.reserve(256);
    const Eigen::Vector3f& q = c.positions[i];
    for (int a = 0; a < 3; ++a) {
      if (a > 0) *p++ = ' ';
      p = o.double_coordinates ? formatNumber(p, double(q[a])) : formatNumber(p, q[a]);
    }
    auto putInt = [&](std::int64_t v) {
      *p++ = ' ';
      p = formatNumber(p, v);
    };
    if (c.hasColors()) {
      for (std::uint8_t ch : c.colors[i]) putInt(ch);
    }
    if (c.hasIntensity()) {
      *p++ = ' ';
      p = formatNumber(p, c.intensity[i]);
    }
    if (c.hasGridIndex()) {
      putInt(c.scan_index[i]);
      putInt(c.row[i]);
      putInt(c.col[i]);
    }
    if (c.hasLabels()) putInt(c.label[i]);
    if (c.hasInstances()) putInt(c.instance[i]);
    *p++ = '\n';
    text.commit(p);
  }
  text.flush();
}

}  // namespace

void writePly(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file) {
  const std::string header = plyHeader(cloud, options);
  out.write(header.data(), std::streamsize(header.size()));
  if (options.binary) {
    writeBinary(out, cloud, options);
  } else {
    writeAscii(out, cloud, options);
  }
}

}  // namespace twin::pointio
