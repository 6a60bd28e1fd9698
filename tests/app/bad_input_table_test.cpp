// The bad-input table (issue 10): every kind of broken file HarnessTwin meets, run through the `twin`
// command as a user would. Each case must end with exit status 2 and exactly one line on stderr,
//   twin: error: <file>:<place>: <field>: expected ..., found ...
// whose file and place the case names (a regex per case; the place is a line, byte, vertex, point,
// element or the output path's field), with nothing on stdout and nothing new in the case's folder:
// no output file, no temporary, no half-written folder, the inputs byte for byte as they were.
//
// Inputs are small files in tests/data/bad_input/ where the text reads best as a file (URDFs, PCD and
// PTX headers, programs, cells) and generators below where bytes matter (binary PLY/STL, BOMs,
// CR-only line ends, deep nesting). Cases that exposed reader defects when the table was written are
// marked "fixed:" (the reader was corrected, the case keeps it so).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "bad_input_files.h"
#include "test_paths.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;

// Every regular file under `dir` (relative path -> bytes): the state a failed command must not touch.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    files[rel + (e.is_directory() ? "/" : "")] = e.is_regular_file() ? readFileBytes(e.path()) : "";
  }
  return files;
}

// Regex-escapes a literal (paths and file names in the expected message).
std::string escapeRegex(const std::string& s) {
  static const std::string special = R"(\^$.|?*+()[]{})";
  std::string out;
  for (char c : s) {
    if (special.find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string substitute(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [key, value] : vars) {
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size())) {
      s.replace(at, key.size(), value);
    }
  }
  return s;
}

// Convert `in` (in the case folder) to {dir}/out.<ext>; the output must not appear.
BadInputCase convertCase(std::string name, std::string in, std::function<void(const CaseContext&)> make,
                         std::string place, std::string out_ext = "xyz") {
  return {name, std::move(make), "convert {dir}/" + in + " {dir}/out." + out_ext, in, std::move(place),
          {"{dir}/out." + out_ext}};
}
// Convert a file of tests/data/bad_input.
BadInputCase convertData(std::string name, std::string in, std::string place, std::string out_ext = "ply") {
  return {name, {}, "convert {data}/" + in + " {dir}/out." + out_ext, in, std::move(place), {"{dir}/out." + out_ext}};
}
// `twin info` on a file of tests/data/bad_input (programs with its one-joint robot).
BadInputCase infoData(std::string name, std::string in, std::string place, std::string extra = "") {
  return {name, {}, "info {data}/" + in + extra, in, std::move(place)};
}
BadInputCase programData(std::string name, std::string in, std::string place) {
  return infoData(std::move(name), std::move(in), std::move(place), " --robot {data}/robot_one_joint.urdf");
}
// `twin info robot.urdf` whose link shows the mesh `file` written by `make`; the message names the
// mesh file and its place, then the URDF element (line 4) that referenced it.
BadInputCase meshCase(std::string name, std::string file, std::string bytes, std::string place, std::string detail) {
  return {name,
          [file, bytes](const CaseContext& c) {
            writeBytes(c.dir / file, bytes);
            urdfWithMesh(c.dir, file);
          },
          // Run from the case folder: the URDF's path in the place stays short enough not to be cut.
          "info robot.urdf", file, place + R"(, referenced by robot\.urdf line 4, .*: )" + detail};
}

// The byte after `vertices` records of a binaryPlyHeader(count) file.
std::string bytesAfter(const std::string& count, int vertices) {
  return std::to_string(binaryPlyHeader(count).size() + 12 * std::size_t(vertices));
}
const std::string kBinaryPcd =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
// `twin synth` on synthCell(from -> to); the output folder must not appear.
BadInputCase synthCase(std::string name, std::string from, std::string to, std::string place,
                       std::function<void(const CaseContext&)> more = {}) {
  return {name,
          [from, to, more](const CaseContext& c) {
            writeBytes(c.dir / "cell.yaml", synthCell(from, to));
            if (more) more(c);
          },
          "synth {dir}/cell.yaml --out {dir}/out", "cell.yaml", std::move(place), {"{dir}/out"}};
}

std::string repeatLine(const std::string& line, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += line;
  return out;
}

// `twin fit` on a cell (robots on line 4) whose one scan, scan.xyz, holds `points`; the output
// folder must not appear.
BadInputCase fitCase(std::string name, std::string points, std::string place) {
  return {name,
          [points](const CaseContext& c) {
            writeBytes(c.dir / "scan.xyz", points);
            writeBytes(c.dir / "cell.yaml", "cell: degenerate_scan\nscans: [scan.xyz]\nrobots:\n  - name: r1\n    urdf: " +
                                                (sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string() + "\n");
          },
          "fit {dir}/cell.yaml --out {dir}/out", "cell.yaml", std::move(place), {"{dir}/out"}};
}

const char* kRoute = "route: [[0, -0.37, 0.3], [-0.03, -0.37, 0.9]]";
const std::string kProgramCr = "program: p\rsteps:\r  - ptp: {j1: 10}\r  - ptp: {j1: 80}\r";

std::vector<BadInputCase> badInputCases() {
  auto text = [](std::string file, std::string bytes) {
    return [file, bytes](const CaseContext& c) { writeBytes(c.dir / file, bytes); };
  };
  const std::string one_vertex = "0 0 0\n";
  std::vector<BadInputCase> t = {
      // --- PLY vertex counts: absurd, negative, not a number, count x stride beyond 64 bits, > 2^64.
      convertCase("ply_count_absurd", "in.ply", text("in.ply", binaryPlyHeader("1000000000000") + plyVertices(3)),
                  R"(vertex 3 \(byte )" + bytesAfter("1000000000000", 3) +
                      R"(\): vertex data: expected 1000000000000 vertices of 12 bytes)"),
      convertCase("ply_count_negative", "in.ply", text("in.ply", binaryPlyHeader("-5") + plyVertices(3)),
                  R"(line 3: element vertex count: .*'-5' \(negative\))"),
      convertCase("ply_count_not_a_number", "in.ply", text("in.ply", binaryPlyHeader("many") + plyVertices(3)),
                  R"(line 3: element vertex count: .*'many' \(not a number\))"),
      convertCase("ply_count_times_stride_overflows", "in.ply",
                  text("in.ply", binaryPlyHeader("4611686018427387904") + plyVertices(3)),
                  R"(line 3: element vertex count: expected a count whose data size fits in 64 bits)"),
      convertCase("ply_count_beyond_2_64", "in.ply", text("in.ply", binaryPlyHeader("99999999999999999999")),
                  R"(line 3: element vertex count: .*\(out of range\))"),
      // --- PLY header and data disagreeing.
      convertCase("ply_header_larger_than_data", "in.ply", text("in.ply", binaryPlyHeader("10") + plyVertices(5)),
                  R"(vertex 5 \(byte )" + bytesAfter("10", 5) + R"(\): vertex data: expected 10 vertices .*after 5 whole)"),
      // fixed: extra vertices after the declared ones were ignored.
      convertCase("ply_header_smaller_than_data", "in.ply", text("in.ply", binaryPlyHeader("3") + plyVertices(5)),
                  R"(byte )" + bytesAfter("3", 3) +
                      R"(: vertex data: expected the end of the file after the 3 vertices .*24 more bytes)"),
      convertCase("ply_ascii_header_smaller_than_data", "in.ply",
                  text("in.ply", asciiPly(2, "1 2 3\n4 5 6\n7 8 9\n")),
                  R"(line 10: vertex data: expected the end of the file after the 2 vertices)"),
      convertCase("ply_truncated_binary_record", "in.ply",
                  text("in.ply", binaryPlyHeader("4") + plyVertices(4).substr(0, 41)),
                  R"(vertex 3 \(byte )" + bytesAfter("4", 3) + R"(\): vertex data: .*the file ends at byte )" +
                      std::to_string(binaryPlyHeader("4").size() + 41)),
      // fixed: a short line left the missing properties at 0.
      convertCase("ply_ascii_line_missing_a_value", "in.ply", text("in.ply", asciiPly(2, "1 2 3\n4 5\n")),
                  R"(line 9 \(vertex 1\): vertex: expected the values of the 3 properties, found 2 values \(no z\))"),
      convertCase("ply_missing_x", "in.ply",
                  text("in.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\n"
                                 "end_header\n1 2\n"),
                  R"(line 3: element vertex: expected properties x, y and z, found no x)"),
      convertCase("ply_cr_only_line_ends", "in.ply",
                  text("in.ply", asciiPly(2, "1 2 3\r4 x 6\r", "\r")), R"(line 9 \(vertex 1\): y: )"),
      convertCase("ply_bom", "in.ply", text("in.ply", "\xEF\xBB\xBF" + asciiPly(2, "1 2 3\n4 5 six\n")),
                  R"(line 9 \(vertex 1\): z: )"),
      // --- PCD header lists of different lengths, WIDTH x HEIGHT != POINTS, data beyond POINTS.
      convertData("pcd_size_count_differs", "pcd_size_count.pcd", R"(line 4: SIZE: expected 3 sizes)"),
      convertData("pcd_type_count_differs", "pcd_type_count.pcd", R"(line 5: TYPE: expected 3 types)"),
      convertData("pcd_count_count_differs", "pcd_count_count.pcd", R"(line 6: COUNT: expected 3 counts)"),
      convertData("pcd_width_height_not_points", "pcd_width_height.pcd",
                  R"(line 9: POINTS: expected WIDTH x HEIGHT = 6, found 5)"),
      // fixed: points after the declared ones were ignored.
      convertCase("pcd_points_smaller_than_data", "in.pcd", text("in.pcd", kBinaryPcd + plyVertices(3)),
                  "byte " + std::to_string(kBinaryPcd.size() + 24) +
                      R"(: point data: expected the end of the file after the 2 points as POINTS \(line 8\))",
                  "ply"),
      convertCase("pcd_cr_only_line_ends", "in.pcd",
                  text("in.pcd", "VERSION 0.7\rFIELDS x y z\rSIZE 4 4\rTYPE F F F\rWIDTH 1\rPOINTS 1\rDATA ascii\r1 2 3\r"),
                  R"(line 3: SIZE: expected 3 sizes)", "ply"),
      // --- PTX: rows x cols against the point lines, singular and NaN registration matrices.
      convertData("ptx_fewer_lines_than_rows_x_cols", "ptx_fewer_lines.ptx",
                  R"(line 16 \(end of file\): scan 0 point 5: expected scan 0 .* 2 columns x 3 rows = 6 point lines)"),
      convertData("ptx_more_lines_than_rows_x_cols", "ptx_more_lines.ptx",
                  R"(line 17: scan 1 column count: .*more point lines than scan 0)"),
      convertData("ptx_singular_transform", "ptx_singular.ptx",
                  R"(line 7-10: scan 0 registration matrix: expected an invertible rigid or affine transform)"),
      convertData("ptx_nan_transform", "ptx_nan_matrix.ptx",
                  R"(line 9: scan 0 registration matrix row 3: expected a finite number, found 'nan')"),
      // --- XYZ: decimal commas, mixed delimiters, a coordinate beyond float, a BOM.
      convertData("xyz_decimal_comma", "xyz_decimal_comma.xyz", R"(line 1: y: .*'5 2' \(a decimal comma\?)"),
      convertData("xyz_mixed_delimiters", "xyz_mixed_delimiters.xyz",
                  R"(line 2: columns: expected 3 fields like line 1, found 1 fields with commas)"),
      convertData("xyz_1e400", "xyz_overflow.xyz", R"(line 2: z: .*'1e400' \(out of range\))"),
      convertCase("xyz_bom", "in.xyz", text("in.xyz", "\xEF\xBB\xBF" "1 2 3\n4 5 six\n"), R"(line 2: z: )", "ply"),
      // --- Degenerate clouds and point lists: scans the fit cannot use, point lists of a cell. (The
      // same clouds are valid to convert and describe: DegenerateClouds below.)
      fitCase("fit_scan_empty", "", R"(line 2: scans: expected scans with points)"),
      fitCase("fit_scan_all_nan", "nan nan nan\nnan nan nan\n", R"(line 2: scans: expected scans with points)"),
      fitCase("fit_scan_one_point", "1 0 1\n", R"(line 4: robots\.r1\.base: .*found 1 scan points)"),
      fitCase("fit_scan_two_points", "1 0 1\n1 0 1.5\n", R"(line 4: robots\.r1\.base: .*found 2 scan points)"),
      fitCase("fit_scan_identical_points", repeatLine("0 0 1\n", 8), R"(line 4: robots\.r1\.base: .*found 8 scan points)"),
      fitCase("fit_scan_collinear_points", "0 0 0\n0 0 0.5\n0 0 1\n0 0 1.5\n0 0 2\n",
              R"(line 4: robots\.r1\.base: .*found 5 scan points)"),
      // fixed: "nan nan nan" on the first line was taken for a header of column names.
      {"cloud_all_nan_rejected", {}, "convert --reject-non-finite {data}/cloud_all_nan.xyz {dir}/out.ply",
       "cloud_all_nan.xyz", R"(line 1: coordinates: expected finite x y z, found nan nan nan)", {"{dir}/out.ply"}},
      {"cloud_empty_to_ptx", text("in.xyz", ""), "convert {dir}/in.xyz {dir}/out.ptx", "{dir}/out.ptx",
       R"( scans: expected at least one scan grid)", {"{dir}/out.ptx"}},
      {"cloud_one_point_to_ptx", text("in.xyz", one_vertex), "convert {dir}/in.xyz {dir}/out.ptx", "{dir}/out.ptx",
       R"( scans: expected at least one scan grid)", {"{dir}/out.ptx"}},
      synthCase("route_of_one_point", kRoute, "route: [[0, -0.37, 0.3]]",
                R"(line 7: harnesses\[0\]\.route: expected a route of at least 2 waypoints, found 1)"),
      synthCase("route_of_identical_points", kRoute, "route: [[0, -0.37, 0.3], [0, -0.37, 0.3], [0, -0.37, 0.3]]",
                R"(line 7: harnesses\[0\]\.route\[1\]: expected waypoints at least 0\.1 mm apart)"),
      synthCase("station_on_its_target_point", "look_at: [0.3, 0, 1.2]", "look_at: [3.0, -2.0, 1.5]",
                R"(line 12: scanner_stations\[0\]\.look_at: )"),
      // --- Meshes: binary STL size, NaN, zero-area and no triangles; OBJ indices; line ends and BOM.
      meshCase("stl_size_not_84_plus_50n", "m.stl", binaryStl({{{0, 0, 0, 1, 0, 0, 0, 1, 0}}}, 1, "xyz"), "byte 80",
               R"(binary STL size: expected 84 \+ 50 \* 1 = 134 bytes .*found 137 bytes)"),
      meshCase("stl_count_lies", "m.stl", binaryStl({{{0, 0, 0, 1, 0, 0, 0, 1, 0}}}, 1000), "byte 80",
               R"(binary STL size: expected 84 \+ 50 \* 1000 = 50084 bytes)"),
      // fixed (both): assimp's message had no line, and it leaked its mesh on these (sanitizer job).
      meshCase("stl_ascii_truncated", "m.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
               "line 5", "facet: expected endfacet for the facet from line 2, found the end of the file"),
      meshCase("stl_ascii_four_vertices", "m.stl",
               "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"
               "endloop\nendfacet\nendsolid t\n",
               "line 7", "vertex: expected 3 vertices per facet \\(from line 2\\), found a fourth"),
      meshCase("stl_nan_vertex", "m.stl",
               binaryStl({{{0, 0, 0, 1, 0, 0, 0, 1, 0}}, {{0, 0, 0, 1, 0, 0, NAN, 1, 0}}}),
               R"(facet 1 \(byte 170\))", "vertex 2: expected finite coordinates"),
      // fixed (all three): "no triangles" and "zero-area only" named no place in the mesh file.
      meshCase("stl_zero_area_triangles_only", "m.stl",
               binaryStl({{{0, 0, 0, 1, 0, 0, 2, 0, 0}}, {{0, 0, 0, 0, 0, 0, 0, 1, 0}}}), "triangles 0-1",
               "triangles: expected at least one triangle of non-zero area"),
      meshCase("obj_collinear_vertices", "m.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n", "triangle 0",
               "triangles: expected at least one triangle of non-zero area, found 1 zero-area"),
      meshCase("obj_no_triangles", "m.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n", R"(byte 22 \(end of file\))",
               "triangles: expected at least one triangle, found none"),
      meshCase("stl_no_triangles", "m.stl", binaryStl({}), "byte 80", "triangle count: expected at least 1"),
      meshCase("obj_face_index_zero", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "line 4",
               "vertex index: expected an index from 1"),
      meshCase("obj_face_index_out_of_range", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4",
               "vertex index: expected 1\\.\\.3 or -1\\.\\.-3, found '4'"),
      meshCase("obj_nan_vertex", "m.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "line 3",
               "vertex coordinate: expected a finite number"),
      // fixed (fuzz/mesh_fuzz.cpp): NUL bytes after an unreadable mtllib crashed assimp's parser.
      meshCase("obj_nul_byte", "m.obj", std::string("mtllib a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \0\n", 43), "line 5, byte 41",
               "OBJ text: expected text without NUL bytes"),
      // fixed: with \r-only line ends the face checks never ran; assimp's message had no line.
      meshCase("obj_cr_only_face_index_zero", "m.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 0\r", "line 4",
               "vertex index: expected an index from 1"),
      // fixed: a BOM hid the first vertex from the index check, which then refused valid faces.
      meshCase("obj_bom_face_index_out_of_range", "m.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
               "line 4", "vertex index: expected 1\\.\\.3 or -1\\.\\.-3, found '4'"),
      {"eval_harness_mesh_nan_vertex",
       [](const CaseContext& c) {
         evalRunWithHarnessMesh(c.dir, binaryStl({{{0, 0, 0, 1, 0, 0, 0, 1, 0}}, {{0, 0, 0, 1, 0, 0, 0, NAN, 0}}}));
       },
       "eval {dir}/out --truth {dir}/truth --json {dir}/report.json", "h.stl", R"(facet 1 \(byte 170\): vertex 2: )",
       {"{dir}/report.json"}},
      synthCase("synth_environment_mesh_zero_area", "  - {name: post,",
                "  - {name: part, mesh: {file: part.obj}}\n  - {name: post,",
                R"(line 10: environment\[1\]\.mesh\.file: expected a readable mesh, found \S*part\.obj:triangle 0)",
                [](const CaseContext& c) { writeBytes(c.dir / "part.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"); }),
      // --- URDF structure and numbers.
      infoData("urdf_two_roots", "urdf_two_roots.urdf", R"(line 4, <link name="c">: parent: expected one root link)"),
      infoData("urdf_cycle", "urdf_cycle.urdf", R"(line 9, <joint name="j2">: <child link>: .*the cycle a -> b -> c -> a)"),
      infoData("urdf_unknown_parent", "urdf_unknown_parent.urdf",
               R"(line 9, <joint name="j2"> <parent>: link: .*'no_such_link' \(no such link\))"),
      infoData("urdf_missing_limits", "urdf_missing_limit.urdf", R"(line 4, <joint name="j1">: <limit>: )"),
      infoData("urdf_inf_limit", "urdf_inf_limit.urdf",
               R"(line 8, <joint name="j1"> <limit>: lower: expected a finite number, found '-inf')"),
      // Decimal commas as a German-locale exporter writes them, read with a German locale set.
      {"urdf_german_locale_numbers", {}, "info {data}/urdf_decimal_comma.urdf", "urdf_decimal_comma.urdf",
       R"(line 9, <joint name="j1"> <limit>: lower: .*'-1,5' \(a decimal comma)", {},
       "LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8"},
      {"urdf_bom_and_cr_only_line_ends",
       text("r.urdf", "\xEF\xBB\xBF<robot name=\"r\">\r  <link name=\"a\"/>\r  <link name=\"b\"/>\r</robot>\r"),
       "info {dir}/r.urdf", "r.urdf", R"(line 3, <link name="b">: parent: )"},
      // --- Mesh URIs escaping their root.
      infoData("uri_package_dot_dot", "uri_package_dotdot.urdf", R"(line 5, .*<mesh>: .*\('\.\.' components)"),
      infoData("uri_absolute", "uri_absolute.urdf", R"(line 5, .*<mesh>: .*'/etc/hostname' \(outside )"),
      infoData("uri_file_scheme", "uri_file_scheme.urdf", R"(line 5, .*<mesh>: .*'file:///etc/hostname' \(outside )"),
      infoData("uri_percent_encoded_dots", "uri_percent_dots.urdf", R"(line 5, .*<mesh>: .*percent-encoded '%2e')"),
      // --- YAML: nesting, types, duplicate keys, line ends.
      {"yaml_nested_100000_levels",
       text("cell.yaml", "cell: c\nrobots:\n  - {name: r1, urdf: r.urdf}\nstages:\n  fit: " +
                             std::string(100000, '[') + std::string(100000, ']') + "\n"),
       "info {dir}/cell.yaml", "cell.yaml", R"(line 5: YAML: expected at most 64 levels of nesting)"},
      infoData("yaml_nested_70_maps", "cell_nested_70.yaml", R"(line 6: stages\.fit\.a\.a.*: expected at most 64 levels)"),
      infoData("yaml_wrong_type_seed", "cell_wrong_type_seed.yaml", R"(line 2: seed: expected a non-negative integer)"),
      infoData("yaml_wrong_type_robots", "cell_wrong_type_robots.yaml", R"(line 2: robots: expected a list)"),
      infoData("yaml_duplicate_key", "cell_duplicate_key.yaml",
               R"(line 5: robots\[0\]\.urdf: expected each key once \(first at line 4\))"),
      // fixed: yaml-cpp read a CR-only file as one line.
      {"yaml_cr_only_line_ends", text("p.yaml", kProgramCr), "info {dir}/p.yaml --robot {data}/robot_one_joint.urdf",
       "p.yaml", R"(line 4: steps\[1\]\.ptp\.j1: expected a value within the limits)"},
      // --- Programs: NaN, unknown joints, time going back, no rows.
      programData("program_yaml_nan", "program_nan.yaml", R"(line 3: steps\[0\]\.ptp\.j1: expected a finite number)"),
      programData("program_yaml_unknown_joint", "program_unknown_joint.yaml",
                  R"(line 4: steps\[1\]\.ptp\.j7: .*the unknown joint 'j7')"),
      programData("program_yaml_zero_steps", "program_zero_steps.yaml", R"(line 2: steps: expected at least one step)"),
      programData("program_csv_nan", "program_nan.csv", R"(line 3: j1: expected a finite number)"),
      programData("program_csv_unknown_joint", "program_unknown_joint.csv",
                  R"(line 1: column 3: .*the unknown joint 'j7')"),
      programData("program_csv_time_backwards", "program_backwards.csv", R"(line 4: time: expected a time later)"),
      programData("program_csv_zero_rows", "program_zero_rows.csv",
                  R"(line 2: rows: expected at least one data row)"),
      // fixed (both): CR-only line ends made one line; a BOM made the first column "\xEF\xBB\xBFtime".
      {"program_csv_cr_only_line_ends", text("p.csv", "time,j1\r0,0\r1,0.1\r0.5,0.2\r"),
       "info {dir}/p.csv --robot {data}/robot_one_joint.urdf", "p.csv", R"(line 4: time: expected a time later)"},
      {"program_csv_bom", text("p.csv", "\xEF\xBB\xBFtime,j1\n0,0\n1,0.1\n0.5,0.2\n"),
       "info {dir}/p.csv --robot {data}/robot_one_joint.urdf", "p.csv", R"(line 4: time: expected a time later)"},
      // --- Outputs: a folder that cannot be written, a full disk, the output being an input.
      {"output_folder_not_writable", text("in.xyz", one_vertex), "convert {dir}/in.xyz {unwritable}/out.ply",
       "{unwritable}/out.ply", R"( output( folder)?: expected (a writable folder|an existing folder))",
       {"{unwritable}/out.ply"}},
      // Renaming a finished temporary over a device would replace it: refused before writing.
      {"output_on_a_full_disk",
       [](const CaseContext& c) {
         writeBytes(c.dir / "in.xyz", "0 0 0\n");
         std::filesystem::create_symlink("/dev/full", c.dir / "full.ply");
       },
       "convert {dir}/in.xyz {dir}/full.ply", "{dir}/full.ply",
       R"( output path: expected a regular file \(or none yet\), found a device)"},
      {"output_equal_to_input", text("in.xyz", one_vertex), "convert {dir}/in.xyz {dir}/./in.xyz",
       "{dir}/./in.xyz", R"( output path: expected a file other than the inputs)"},
      {"synth_output_folder_not_writable", [](const CaseContext& c) { writeBytes(c.dir / "cell.yaml", synthCell()); },
       "synth {dir}/cell.yaml --out {unwritable}/out", "{unwritable}/out", R"( output folder: expected a)",
       {"{unwritable}/out"}},
      {"synth_output_equal_to_input", [](const CaseContext& c) { writeBytes(c.dir / "cell.yaml", synthCell()); },
       "synth {dir}/cell.yaml --out {dir}/cell.yaml", "{dir}/cell.yaml", R"( output folder: expected a folder)"},
      {"eval_report_on_a_full_disk",
       [](const CaseContext& c) { evalRunWithHarnessMesh(c.dir, binaryStl({{{0, 0, 0, 1, 0, 0, 0, 1, 0}}})); },
       "eval {dir}/out --truth {dir}/truth --json /dev/full", "/dev/full", R"( output path: expected a regular file)"},
      {"eval_report_equal_to_input",
       [](const CaseContext& c) { evalRunWithHarnessMesh(c.dir, binaryStl({{{0, 0, 0, 1, 0, 0, 0, 1, 0}}})); },
       "eval {dir}/out --truth {dir}/truth --json {dir}/out/twin.json", "{dir}/out/twin.json",
       R"( output path: expected a file other than the inputs)"},
  };
  return t;
}

// Test names in ctest: the case name, not gtest's dump of the struct.
void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name; }

class BadInputTable : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInputTable, ExitTwoOneLineNamingFileAndPlaceNoOutput) {
  const BadInputCase& c = GetParam();
  const fs::path dir = scratchDir();
  const fs::path logs = dir.parent_path() / (dir.filename().string() + ".logs");
  fs::remove_all(logs);
  fs::create_directories(logs);
  CaseContext ctx{dir, sourceDir() / "tests/data/bad_input"};
  if (c.make) c.make(ctx);

  // A folder the command may not write into. Root writes into a read-only folder anyway (CI runs
  // as root), so there the target lies below a regular file, where no folder can be created.
  std::string unwritable;
  if (::geteuid() == 0) {
    std::ofstream(dir / "plain_file") << "a file, not a folder\n";
    unwritable = (dir / "plain_file" / "sub").string();
  } else {
    fs::create_directories(dir / "read_only");
    fs::permissions(dir / "read_only", fs::perms::owner_read | fs::perms::owner_exec);
    unwritable = (dir / "read_only").string();
  }
  const std::map<std::string, std::string> vars = {
      {"{dir}", dir.string()}, {"{data}", ctx.data.string()}, {"{unwritable}", unwritable}};

  const auto before = snapshot(dir);
  const std::string args = substitute(c.args, vars);
  const std::string cmd = "cd " + dir.string() + " && " + (c.env.empty() ? "" : "env " + c.env + " ") +
                          twinBinary().string() + " -q " + args +
                          " > " + (logs / "stdout.txt").string() + " 2> " + (logs / "stderr.txt").string();
  const int rc = std::system(cmd.c_str());
  const std::string err = readFileBytes(logs / "stderr.txt");
  const std::string out = readFileBytes(logs / "stdout.txt");

  EXPECT_TRUE(WIFEXITED(rc)) << "twin died by a signal: " << cmd;
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 2) << cmd << "\n" << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // ^twin: error: [path/]<file>:<place>: ... with the file named by its path or its name.
  const std::string file = substitute(c.file, vars);
  const std::regex expected("^twin: error: (\\S*/)?" + escapeRegex(file) + ":" + substitute(c.place, vars));
  EXPECT_TRUE(std::regex_search(err, expected)) << "message: " << err << "expected: " << file << ":" << c.place;
  EXPECT_EQ(out, "") << "stdout must stay empty on bad input";

  for (const std::string& p : c.must_not_exist) {
    EXPECT_FALSE(fs::exists(substitute(p, vars))) << substitute(p, vars);
  }
  EXPECT_EQ(snapshot(dir), before) << "the command changed its folder (output, temporary or input)";

  if (::geteuid() != 0) fs::permissions(dir / "read_only", fs::perms::owner_all);
  fs::remove_all(logs);
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputTable, ::testing::ValuesIn(badInputCases()),
                         [](const ::testing::TestParamInfo<BadInputCase>& info) { return info.param.name; });

// The degenerate clouds of the issue that are not bad input: converting and describing them must
// work and keep every coordinate (round trip XYZ -> PLY -> XYZ against the numbers written).
TEST(DegenerateClouds, ConvertExactlyAndDescribe) {
  const fs::path dir = scratchDir();
  const std::vector<std::pair<std::string, std::vector<Eigen::Vector3f>>> clouds = {
      {"empty", {}},
      {"one_point", {{0.5f, -1.25f, 2.0f}}},
      {"two_points", {{0.5f, -1.25f, 2.0f}, {1e-7f, 3e7f, -0.1f}}},
      {"identical", std::vector<Eigen::Vector3f>(5, Eigen::Vector3f(1.1f, 2.2f, 3.3f))},
      {"collinear", {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {-3.5f, -3.5f, -3.5f}}},
  };
  for (const auto& [name, points] : clouds) {
    std::string xyz;
    for (const auto& p : points) {
      for (int k = 0; k < 3; ++k) {
        char buf[32];
        xyz += std::string(buf, std::to_chars(buf, buf + sizeof buf, p[k]).ptr) + (k < 2 ? " " : "\n");
      }
    }
    writeBytes(dir / (name + ".xyz"), xyz);
    const std::string base = twinBinary().string() + " -q ";
    const fs::path ply = dir / (name + ".ply"), back = dir / (name + "_back.xyz");
    ASSERT_EQ(std::system((base + "convert " + (dir / (name + ".xyz")).string() + " " + ply.string()).c_str()), 0) << name;
    ASSERT_EQ(std::system((base + "convert " + ply.string() + " " + back.string()).c_str()), 0) << name;
    ASSERT_EQ(std::system((base + "info " + ply.string() + " > /dev/null").c_str()), 0) << name;
    const PointCloud cloud = readPointCloud(back);
    ASSERT_EQ(cloud.size(), points.size()) << name;
    for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(cloud.positions[i], points[i]) << name << " " << i;
  }
}

// The same kinds of files without their fault: what the readers accept must stay accepted (BOMs,
// CR-only line ends, a first point of NaNs), and be read as written. `twin info --json` against
// counts known from the inputs.
TEST(BadInputCompanions, BomCrOnlyAndNanFilesAreReadAsWritten) {
  const fs::path dir = scratchDir();
  const fs::path data = sourceDir() / "tests/data/bad_input";
  auto info = [&](const std::string& args) {
    const fs::path out = dir / "info.json";
    const std::string cmd = twinBinary().string() + " -q info --json " + args + " > " + out.string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << args;
    return nlohmann::json::parse(readFileBytes(out), nullptr, false);
  };
  const std::string robot = " --robot " + (data / "robot_one_joint.urdf").string();
  for (const std::string& obj : {std::string("\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
                                 std::string("v 0 0 0\rv 1 0 0\rv 0 1 0\rv 1 1 0\rf 1 2 3\rf 2 4 3\r")}) {
    writeBytes(dir / "m.obj", obj);
    urdfWithMesh(dir, "m.obj");
    const auto j = info((dir / "robot.urdf").string());
    EXPECT_EQ(j["links"][0]["visual"]["triangles"], std::count(obj.begin(), obj.end(), 'f')) << obj;
  }
  for (const std::string& csv : {std::string("\xEF\xBB\xBFtime,j1\n0,0\n1,0.1\n2,0.2\n"),
                                 std::string("time,j1\r0,0\r1,0.1\r2,0.2\r")}) {
    writeBytes(dir / "p.csv", csv);
    EXPECT_EQ(info((dir / "p.csv").string() + robot)["source_samples"], 3) << csv;
  }
  writeBytes(dir / "p.yaml", "program: p\rsteps:\r  - ptp: {j1: 10}\r  - wait: 0.5\r  - ptp: {j1: -10}\r");
  const auto program = info((dir / "p.yaml").string() + robot);
  EXPECT_EQ(program["steps"]["ptp"], 2);
  EXPECT_EQ(program["steps"]["wait"], 1);
  writeBytes(dir / "n.xyz", "nan nan nan\n1 2 3\n");
  const auto xyz = info((dir / "n.xyz").string());
  EXPECT_EQ(xyz["points"], 1);
  EXPECT_EQ(xyz["non_finite_dropped"], 1);
  writeBytes(dir / "cr.ply", asciiPly(2, "1 2 3\r4 5 6\r", "\r"));
  EXPECT_EQ(info((dir / "cr.ply").string())["points"], 2);
}

TEST(BadInputTableSize, CoversAtLeastThirtyCasesWithUniqueNames) {
  const auto cases = badInputCases();
  EXPECT_GE(cases.size(), 30u);
  std::set<std::string> names;
  for (const auto& c : cases) EXPECT_TRUE(names.insert(c.name).second) << c.name;
}

}  // namespace
}  // namespace twin::test
