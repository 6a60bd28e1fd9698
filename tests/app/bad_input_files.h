// Inputs of the bad-input table (bad_input_table_test.cpp): the case record and generators for the
// files whose bytes matter more than their text (binary PLY and STL, BOMs, CR-only line ends, deep
// nesting, folders of a run for `twin eval`, a small virtual cell for `twin synth`).
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "test_paths.h"
#include "twin/core/point_io.h"

namespace twin::test {

struct CaseContext {
  std::filesystem::path dir;   // the case's own empty folder ({dir} in args and patterns)
  std::filesystem::path data;  // tests/data/bad_input ({data})
};

struct BadInputCase {
  std::string name;  // test name: letters, digits, '_'
  std::function<void(const CaseContext&)> make;  // writes the inputs into ctx.dir (may be empty)
  std::string args;  // after `twin -q`, run in the case folder; {dir}, {data}, {unwritable} substituted
  std::string file;  // the file the message must name (a name, or a path with {dir}/{data})
  std::string place; // regex for what follows "<file>:": the place, then the field
  std::vector<std::string> must_not_exist = {};  // outputs that must not appear
  std::string env = {};  // environment for the command, e.g. "LC_ALL=de_DE.UTF-8"
};

inline void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// Little-endian float32 bytes, as binary_little_endian PLY and binary STL store them.
inline std::string floatsLE(const std::vector<float>& values) {
  std::string out;
  for (float v : values) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int b = 0; b < 4; ++b) out += char((u >> (8 * b)) & 0xff);
  }
  return out;
}

inline std::string uint32LE(std::uint32_t v) {
  std::string out;
  for (int b = 0; b < 4; ++b) out += char((v >> (8 * b)) & 0xff);
  return out;
}

// "ply / format binary_little_endian 1.0 / element vertex COUNT / x y z float / end_header": the
// vertex element is on line 3, the data starts at byte plyHeader("N").size().
inline std::string binaryPlyHeader(const std::string& count) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + count +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

// n vertices (i, 2i, 3i) of 12 bytes each.
inline std::string plyVertices(int n) {
  std::vector<float> v;
  for (int i = 0; i < n; ++i) v.insert(v.end(), {float(i), 2.0f * float(i), 3.0f * float(i)});
  return floatsLE(v);
}

// An ascii PLY with x y z; `body` holds the vertex lines (line 8 on), `end` the line ending.
inline std::string asciiPly(int count, const std::string& body, const std::string& end = "\n") {
  std::string h = "ply" + end + "format ascii 1.0" + end + "element vertex " + std::to_string(count) + end +
                  "property float x" + end + "property float y" + end + "property float z" + end +
                  "end_header" + end;
  return h + body;
}

struct StlFacet {
  float v[9];
};
// Binary STL: 80-byte header, the count (declared, may lie), 50 bytes per facet, then `extra`.
inline std::string binaryStl(const std::vector<StlFacet>& facets, std::uint32_t declared, const std::string& extra = "") {
  std::string out(80, ' ');
  out += uint32LE(declared);
  for (const StlFacet& f : facets) {
    out += floatsLE({0, 0, 1});
    out += floatsLE(std::vector<float>(f.v, f.v + 9));
    out += std::string(2, '\0');
  }
  return out + extra;
}
inline std::string binaryStl(const std::vector<StlFacet>& facets) {
  return binaryStl(facets, std::uint32_t(facets.size()));
}

// robot.urdf in `dir` whose only link shows `mesh` (the <mesh> element is on line 4).
inline void urdfWithMesh(const std::filesystem::path& dir, const std::string& mesh) {
  writeBytes(dir / "robot.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n    <visual>\n"
                                 "      <geometry><mesh filename=\"" + mesh + "\"/></geometry>\n"
                                 "    </visual>\n  </link>\n</robot>\n");
}

// A small virtual cell for `twin synth` (coarse station: the scan takes well under a second):
//   line 7: the static harness, line 9: the floor, line 10: the post, line 12: the station.
// `from` -> `to` replaces a piece to break it; `extra` is appended.
inline std::string synthCell(const std::string& from = "", const std::string& to = "", const std::string& extra = "") {
  std::string y = "cell: table_case\n"
                  "seed: 3\n"
                  "robots:\n"
                  "  - name: r1\n"
                  "    urdf: " + (sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string() + "\n"
                  "harnesses:\n"
                  "  - {name: arm, kind: static, robot: r1, link: link_2, radius_m: 0.025, route: [[0, -0.37, 0.3], [-0.03, -0.37, 0.9]]}\n"
                  "environment:\n"
                  "  - {name: floor, box: {size: [6, 6, 0.02]}, pose: {xyz: [0, 0, -0.01]}}\n"
                  "  - {name: post, cylinder: {radius: 0.1, length: 2}, pose: {xyz: [1.5, 1.5, 1]}}\n"
                  "scanner_stations:\n"
                  "  - {name: s1, pose: {xyz: [3.0, -2.0, 1.5]}, look_at: [0.3, 0, 1.2], azimuth_deg: [-35, 35], "
                  "elevation_deg: [-35, 30], step_deg: 1.0}\n";
  if (!from.empty()) {
    const auto at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) y.replace(at, from.size(), to);
  }
  return y + extra;
}

// A run folder `out` with a twin.json whose one harness has the mesh out/h.stl (`stl` bytes), and
// the truth it is scored against (harness.json, labels.ply with that harness's points): `twin
// eval out --truth truth` reads the mesh only because a truth harness matches and has points.
inline void evalRunWithHarnessMesh(const std::filesystem::path& dir, const std::string& stl) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "out");
  fs::create_directories(dir / "truth");
  const std::string branch = R"("branches": [{"centerline": [[0, 0, 0], [1, 0, 0]], "radius": [0.02, 0.02]}],
     "ends": [[0, 0, 0], [1, 0, 0]], "junctions": [])";
  writeBytes(dir / "out/twin.json", R"({"harnesses": [{"id": 0, "kind": "dynamic", "branched": false,
     )" + branch + R"(, "mesh": "h.stl"}]})" + "\n");
  writeBytes(dir / "truth/harness.json", R"({"harnesses": [{"id": 0, "name": "loop", "kind": "dynamic",
     "branched": false, )" + branch + "}]}\n");
  writeBytes(dir / "out/h.stl", stl);
  PointCloud labels;
  PointAttributes a;
  a.grid_index = a.labels = a.instances = true;
  labels.resize(4, a);
  for (int i = 0; i < 4; ++i) {
    labels.positions[std::size_t(i)] = Eigen::Vector3f(0.25f * float(i), 0.02f, 0.0f);
    labels.scan_index[std::size_t(i)] = 0;
    labels.row[std::size_t(i)] = 0;
    labels.col[std::size_t(i)] = i;
    labels.label[std::size_t(i)] = 3;  // dynamic harness
    labels.instance[std::size_t(i)] = 0;
  }
  ScanGrid grid;
  grid.rows = 1;
  grid.cols = 4;
  labels.scans = {grid};
  writePointCloud(dir / "truth/labels.ply", labels);
}

}  // namespace twin::test
