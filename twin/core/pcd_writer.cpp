// PCD point writer (v0.7): FIELDS x y z [rgb] [intensity] [scan row col] [label] [instance], an
// unorganized cloud (HEIGHT 1), the scan grids as "# twin_scan" comments. rgb is PCL's packed float
// (TYPE F, bits 0x00RRGGBB), written in ascii as the uint32 integer as PCL does (the float would be
// a denormal that short decimal text cannot carry). binary_compressed stores the fields one after
// the other and LZF-compresses the block, as PCL's writer does.
#include <cstring>
#include <ostream>

#include "twin/core/error.h"
#include "twin/core/internal/lzf.h"
#include "twin/core/internal/point_binary_records.h"
#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_scan_pose.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {
namespace {

std::uint32_t packRgb(const Rgb8& c) {
  return std::uint32_t(c[0]) << 16 | std::uint32_t(c[1]) << 8 | std::uint32_t(c[2]);
}

struct OutField {
  const char* name;
  char type;
  int size;
};

std::vector<OutField> outFields(const PointCloud& c, bool dbl) {
  std::vector<OutField> f;
  for (const char* axis : {"x", "y", "z"}) f.push_back({axis, 'F', dbl ? 8 : 4});
  if (c.hasColors()) f.push_back({"rgb", 'F', 4});
  if (c.hasIntensity()) f.push_back({"intensity", 'F', 4});
  if (c.hasGridIndex()) {
    for (const char* n : {"scan", "row", "col"}) f.push_back({n, 'I', 4});
  }
  if (c.hasLabels()) f.push_back({"label", 'I', 4});
  if (c.hasInstances()) f.push_back({"instance", 'I', 4});
  return f;
}

// Field `fi` of point i, little endian, at p; returns the end.
char* putField(char* p, const PointCloud& c, const OutField& f, std::size_t i, bool dbl) {
  const std::string_view n = f.name;
  if (n == "x" || n == "y" || n == "z") {
    const float v = c.positions[i][n[0] - 'x'];
    return dbl ? putScalar(p, double(v), false) : putScalar(p, v, false);
  }
  if (n == "rgb") return putScalar(p, packRgb(c.colors[i]), false);
  if (n == "intensity") return putScalar(p, c.intensity[i], false);
  if (n == "scan") return putScalar(p, c.scan_index[i], false);
  if (n == "row") return putScalar(p, c.row[i], false);
  if (n == "col") return putScalar(p, c.col[i], false);
  if (n == "label") return putScalar(p, c.label[i], false);
  return putScalar(p, c.instance[i], false);
}

}  // namespace

void writePcd(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file) {
  const bool dbl = options.double_coordinates;
  const std::vector<OutField> fields = outFields(cloud, dbl);
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\n# written by HarnessTwin\n";
  for (std::size_t s = 0; s < cloud.scans.size(); ++s) {
    h += "# ";
    h += formatScanComment(s, cloud.scans[s]);
    h += '\n';
  }
  std::string names = "FIELDS", sizes = "SIZE", types = "TYPE", counts = "COUNT";
  std::size_t stride = 0;
  for (const OutField& f : fields) {
    (names += ' ') += f.name;
    (sizes += ' ') += std::to_string(f.size);
    (types += ' ') += f.type;
    counts += " 1";
    stride += std::size_t(f.size);
  }
  const std::string n = std::to_string(cloud.size());
  h += "VERSION 0.7\n" + names + "\n" + sizes + "\n" + types + "\n" + counts + "\nWIDTH " + n +
       "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA ";
  h += !options.binary ? "ascii\n" : options.compressed ? "binary_compressed\n" : "binary\n";
  out.write(h.data(), std::streamsize(h.size()));

  if (!options.binary) {
    TextBuffer text(out);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      char* p = text.reserve(256);
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (k > 0) *p++ = ' ';
        const std::string_view name = fields[k].name;
        if (name == "x" || name == "y" || name == "z") {
          const float v = cloud.positions[i][name[0] - 'x'];
          p = dbl ? formatNumber(p, double(v)) : formatNumber(p, v);
        } else if (name == "rgb") {
          p = formatNumber(p, std::int64_t(packRgb(cloud.colors[i])));
        } else if (name == "intensity") {
          p = formatNumber(p, cloud.intensity[i]);
        } else {
          char bytes[4];
          putField(bytes, cloud, fields[k], i, dbl);
          std::int32_t v;
          std::memcpy(&v, bytes, 4);
          p = formatNumber(p, std::int64_t(v));
        }
      }
      *p++ = '\n';
      text.commit(p);
    }
    text.flush();
    return;
  }
  if (!options.compressed) {
    const std::size_t per_block = std::max<std::size_t>(1, (1u << 20) / stride);
    std::vector<char> block(per_block * stride);
    for (std::size_t first = 0; first < cloud.size(); first += per_block) {
      const std::size_t m = std::min(per_block, cloud.size() - first);
      char* p = block.data();
      for (std::size_t i = first; i < first + m; ++i) {
        for (const OutField& f : fields) p = putField(p, cloud, f, i, dbl);
      }
      out.write(block.data(), std::streamsize(p - block.data()));
    }
    return;
  }
  // binary_compressed: the uncompressed block is limited by its uint32 size field.
  const std::uint64_t total = std::uint64_t(cloud.size()) * stride;
  if (total > 0xffffffffu) {
    throw InputError(file.string(), "", "points", "at most 4 GiB of point data for binary_compressed",
                     std::to_string(total) + " bytes (write binary instead)");
  }
  std::vector<char> soa(static_cast<std::size_t>(total));
  char* p = soa.data();
  for (const OutField& f : fields) {
    for (std::size_t i = 0; i < cloud.size(); ++i) p = putField(p, cloud, f, i, dbl);
  }
  const std::vector<char> packed = lzfCompress(soa.data(), soa.size());
  std::uint32_t sz[2] = {std::uint32_t(packed.size()), std::uint32_t(total)};
  char head[8];
  putScalar(head, sz[0], false);
  putScalar(head + 4, sz[1], false);
  out.write(head, 8);
  out.write(packed.data(), std::streamsize(packed.size()));
}

}  // namespace twin::pointio
