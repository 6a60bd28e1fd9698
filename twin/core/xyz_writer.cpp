// XYZ / TXT / CSV point writer: "x y z [r g b] [intensity]" per line, colours as 0..255 integers,
// numbers in round-trip precision. .csv files get commas and a header row of column names (which
// xyz_reader.cpp understands); .xyz and .txt get blanks and no header, as most tools expect.
#include <algorithm>
#include <cctype>
#include <ostream>

#include "twin/core/internal/point_decoder.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {

void writeXyz(std::ostream& out, const PointCloud& cloud, const PointWriteOptions& options,
              const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  const bool csv = ext == ".csv";
  const char sep = csv ? ',' : ' ';
  TextBuffer text(out);
  if (csv) {
    std::string header = "x,y,z";
    if (cloud.hasColors()) header += ",red,green,blue";
    if (cloud.hasIntensity()) header += ",intensity";
    text.append(header + "\n");
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    char* p = text.reserve(160);
    const Eigen::Vector3f& q = cloud.positions[i];
    for (int a = 0; a < 3; ++a) {
      if (a > 0) *p++ = sep;
      p = formatNumber(p, q[a]);
    }
    if (cloud.hasColors()) {
      for (std::uint8_t ch : cloud.colors[i]) {
        *p++ = sep;
        p = formatNumber(p, std::int64_t(ch));
      }
    }
    if (cloud.hasIntensity()) {
      *p++ = sep;
      p = formatNumber(p, cloud.intensity[i]);
    }
    *p++ = '\n';
    text.commit(p);
  }
  text.flush();
}

}  // namespace twin::pointio
