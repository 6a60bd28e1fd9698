// Bad point files: each one is an InputError whose message names the file and the place (line,
// byte, vertex, point), and nothing is read past it.
#include <gtest/gtest.h>

#include "point_test_clouds.h"
#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"

namespace twin {
namespace {

using test::rawBytes;

struct BadCase {
  std::string name;
  std::string ext;
  std::string bytes;
  std::vector<std::string> must_contain;  // besides the file name
};

std::string plyHead(const std::string& format, const std::string& body) {
  return "ply\nformat " + format + " 1.0\n" + body + "end_header\n";
}

std::string floats(std::initializer_list<float> v, bool be = false) {
  std::string s;
  for (float f : v) s += rawBytes(f, be);
  return s;
}

std::string pcdHead(const std::string& fields, const std::string& size, const std::string& type,
                    const std::string& count, int width, int height, int points, const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type +
         "\nCOUNT " + count + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

const std::string kXyzFloat = "property float x\nproperty float y\nproperty float z\n";
const std::string kPtxIdentity = "1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
const std::string kPtxHeader1x2 = "1\n2\n0 0 0\n" + kPtxIdentity;  // 1 column, 2 rows

std::vector<BadCase> cases() {
  std::vector<BadCase> c;
  // --- PLY header
  c.push_back({"ply_empty", ".ply", "", {"line 1", "magic"}});
  c.push_back({"ply_magic", ".ply", "plx\nformat ascii 1.0\nend_header\n", {"line 1", "'plx'"}});
  c.push_back({"ply_format", ".ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", {"line 2", "binary_middle_endian"}});
  c.push_back({"ply_version", ".ply", "ply\nformat ascii 2.0\nend_header\n", {"line 2", "version"}});
  c.push_back({"ply_negative_count", ".ply", plyHead("ascii", "element vertex -5\n" + kXyzFloat), {"line 3", "-5"}});
  c.push_back({"ply_text_count", ".ply", plyHead("ascii", "element vertex 12abc\n" + kXyzFloat), {"line 3", "12abc"}});
  c.push_back({"ply_overflow_count", ".ply", plyHead("binary_little_endian", "element vertex 99999999999999999999999\n" + kXyzFloat),
               {"line 3", "out of range"}});
  c.push_back({"ply_count_times_stride_overflows", ".ply",
               plyHead("binary_little_endian", "element vertex 4611686018427387904\n" + kXyzFloat), {"line 3", "64 bits"}});
  c.push_back({"ply_absurd_count", ".ply", plyHead("binary_little_endian", "element vertex 1000000000000\n" + kXyzFloat) + floats({1, 2, 3}),
               {"vertex 1 (byte", "1000000000000 vertices"}});
  c.push_back({"ply_absurd_ascii_count", ".ply", plyHead("ascii", "element vertex 1000000000\n" + kXyzFloat) + "1 2 3\n",
               {"line 3", "1000000000"}});
  {
    std::string body = plyHead("binary_little_endian", "element vertex 10\n" + kXyzFloat);
    const std::size_t data = body.size();
    for (int i = 0; i < 9; ++i) body += floats({float(i), 1, 2});
    body += floats({9, 1});  // vertex 9 lacks its z
    c.push_back({"ply_truncated_binary", ".ply", body, {"vertex 9 (byte " + std::to_string(data + 9 * 12) + ")", "ends at byte"}});
  }
  c.push_back({"ply_missing_x", ".ply", plyHead("ascii", "element vertex 1\nproperty float y\nproperty float z\n") + "1 2\n",
               {"line 3", "no x"}});
  c.push_back({"ply_unknown_type", ".ply", plyHead("ascii", "element vertex 1\nproperty float128 x\n"), {"line 4", "float128"}});
  c.push_back({"ply_property_first", ".ply", plyHead("ascii", "property float x\nelement vertex 1\n"), {"line 3", "element line"}});
  c.push_back({"ply_no_end_header", ".ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + kXyzFloat, {"end_header", "end of the file"}});
  c.push_back({"ply_no_vertex", ".ply", plyHead("ascii", "element face 0\nproperty list uchar int vertex_indices\n"), {"vertex"}});
  c.push_back({"ply_float_row", ".ply", plyHead("ascii", "element vertex 1\n" + kXyzFloat + "property int scan\nproperty float row\nproperty int col\n"),
               {"line 8", "integer type"}});
  c.push_back({"ply_list_x", ".ply", plyHead("ascii", "element vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\n"),
               {"line 4", "a list"}});
  c.push_back({"ply_partial_colour", ".ply", plyHead("ascii", "element vertex 1\n" + kXyzFloat + "property uchar red\nproperty uchar green\n"),
               {"line 3", "red, green and blue"}});
  c.push_back({"ply_two_x", ".ply", plyHead("ascii", "element vertex 1\n" + kXyzFloat + "property float x\n"), {"line 7", "unique property"}});
  c.push_back({"ply_bad_scan_comment", ".ply", plyHead("ascii", "comment twin_scan 0 3\nelement vertex 0\n" + kXyzFloat),
               {"line 3", "twin_scan"}});
  // --- PLY data
  c.push_back({"ply_ascii_text_value", ".ply", plyHead("ascii", "element vertex 2\n" + kXyzFloat) + "1 2 3\n4 abc 6\n",
               {"line 9 (vertex 1)", "'abc'"}});
  c.push_back({"ply_ascii_value_count", ".ply", plyHead("ascii", "element vertex 2\n" + kXyzFloat) + "1 2 3\n4 5 6 7\n",
               {"line 9 (vertex 1)", "4 values"}});
  c.push_back({"ply_ascii_short", ".ply", plyHead("ascii", "element vertex 3\n" + kXyzFloat) + "1 2 3\n4 5 6\n",
               {"line 10", "after 2"}});
  c.push_back({"ply_ascii_colour_range", ".ply",
               plyHead("ascii", "element vertex 1\n" + kXyzFloat + "property uchar red\nproperty uchar green\nproperty uchar blue\n") + "1 2 3 10 300 20\n",
               {"line 11 (vertex 0)", "'300'", "0..255"}});
  c.push_back({"ply_ascii_float_range", ".ply", plyHead("ascii", "element vertex 1\n" + kXyzFloat) + "1 1e39 3\n",
               {"line 8 (vertex 0)", "float range"}});
  c.push_back({"ply_binary_negative_row", ".ply",
               plyHead("binary_little_endian", "element vertex 2\n" + kXyzFloat + "property int scan\nproperty int row\nproperty int col\n") +
                   floats({1, 2, 3}) + rawBytes(0) + rawBytes(0) + rawBytes(0) + floats({1, 2, 3}) + rawBytes(0) + rawBytes(-4) + rawBytes(0),
               {"vertex 1 (byte", "row", "-4"}});
  c.push_back({"ply_binary_outside_declared_grid", ".ply",
               plyHead("binary_big_endian", "comment twin_scan 0 2 2 1 0 0 0 0 1 0 0 0 0 1 0\nelement vertex 2\n" + kXyzFloat +
                                               "property int scan\nproperty int row\nproperty int col\n") +
                   floats({1, 2, 3}, true) + rawBytes(0, true) + rawBytes(1, true) + rawBytes(1, true) +
                   floats({1, 2, 3}, true) + rawBytes(0, true) + rawBytes(2, true) + rawBytes(0, true),
               {"vertex 1 (byte", "row 2"}});
  c.push_back({"ply_two_points_one_cell", ".ply",
               plyHead("ascii", "element vertex 3\n" + kXyzFloat + "property int scan\nproperty int row\nproperty int col\n") +
                   "1 2 3 0 0 0\n1 2 3 0 1 0\n4 5 6 0 0 0\n",
               {"kept points 0 and 2", "scan 0 row 0 col 0 twice"}});
  c.push_back({"ply_binary_float_colour", ".ply",
               plyHead("binary_little_endian", "element vertex 1\n" + kXyzFloat + "property float red\nproperty float green\nproperty float blue\n") +
                   floats({1, 2, 3, 0.5f, 1.5f, 0}),
               {"vertex 0 (byte", "0..1"}});
  // --- PCD
  c.push_back({"pcd_size_count", ".pcd", pcdHead("x y z", "4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n",
               {"line 4", "3 sizes", "found 2"}});
  c.push_back({"pcd_type_letter", ".pcd", pcdHead("x y z", "4 4 4", "F F X", "1 1 1", 1, 1, 1, "ascii"), {"line 5", "'X'"}});
  c.push_back({"pcd_type_size", ".pcd", pcdHead("x y z", "4 4 2", "F F F", "1 1 1", 1, 1, 1, "ascii"), {"line 5", "F with 2"}});
  c.push_back({"pcd_points", ".pcd", pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 3, 2, 5, "ascii"), {"line 10", "WIDTH x HEIGHT = 6"}});
  c.push_back({"pcd_no_x", ".pcd", pcdHead("a y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n", {"line 3", "no x"}});
  c.push_back({"pcd_data_kind", ".pcd", pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "binary_foo"), {"line 11", "binary_foo"}});
  c.push_back({"pcd_ascii_values", ".pcd", pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, 2, "ascii") + "1 2 3\n4 5\n",
               {"line 13 (point 1)", "found 2"}});
  c.push_back({"pcd_ascii_bad_number", ".pcd", pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3,5\n",
               {"line 12 (point 0)", "'3,5'"}});
  {
    std::string body = pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 3, 1, 3, "binary");
    const std::size_t data = body.size();
    body += floats({1, 2, 3, 4, 5, 6, 7, 8});
    c.push_back({"pcd_truncated_binary", ".pcd", body, {"point 2 (byte " + std::to_string(data + 24) + ")", "ends at byte"}});
  }
  c.push_back({"pcd_compressed_size", ".pcd",
               pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "binary_compressed") + rawBytes(std::uint32_t(13)) +
                   rawBytes(std::uint32_t(24)) + std::string(13, '\0'),
               {"uncompressed size", "12 bytes"}});
  c.push_back({"pcd_compressed_corrupt", ".pcd",
               pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "binary_compressed") + rawBytes(std::uint32_t(3)) +
                   rawBytes(std::uint32_t(12)) + std::string("\x02\x01\x02", 3),
               {"LZF", "overruns the input"}});
  c.push_back({"pcd_compressed_backref", ".pcd",
               pcdHead("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "binary_compressed") + rawBytes(std::uint32_t(4)) +
                   rawBytes(std::uint32_t(12)) + std::string("\x00\x07\x20\x05", 4),
               {"LZF", "before the start"}});
  // --- PTX
  c.push_back({"ptx_short_scan_eof", ".ptx", kPtxHeader1x2 + "1 2 3 0.5\n", {"line 12 (end of file)", "1 columns x 2 rows = 2"}});
  c.push_back({"ptx_short_scan_then_header", ".ptx", kPtxHeader1x2 + "1 2 3 0.5\n" + kPtxHeader1x2 + "1 2 3 0.5\n4 5 6 0.5\n",
               {"line 12", "found 1 numbers", "fewer point lines"}});
  c.push_back({"ptx_long_scan", ".ptx", kPtxHeader1x2 + "1 2 3 0.5\n4 5 6 0.5\n7 8 9 0.5\n", {"line 13", "more point lines"}});
  c.push_back({"ptx_singular", ".ptx", "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 0 0\n0 0 0 1\n1 2 3 0.5\n",
               {"line 7-10", "singular"}});
  c.push_back({"ptx_nan_matrix", ".ptx", "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 nan 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 0.5\n",
               {"line 8", "'nan'"}});
  c.push_back({"ptx_projective", ".ptx", "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0.5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 0.5\n",
               {"line 7-10", "projective"}});
  c.push_back({"ptx_columns_text", ".ptx", "two\n1\n", {"line 1", "'two'"}});
  c.push_back({"ptx_point_columns", ".ptx", kPtxHeader1x2 + "1 2 3 0.5 1\n4 5 6 0.5 1\n", {"line 11", "4 or 7 numbers"}});
  c.push_back({"ptx_colour", ".ptx", kPtxHeader1x2 + "1 2 3 0.5 1 2 3\n4 5 6 0.5 1 256 3\n", {"line 12", "'256'"}});
  c.push_back({"ptx_empty", ".ptx", "", {"line 1", "empty file"}});
  // --- XYZ
  c.push_back({"xyz_decimal_comma_first", ".xyz", "1,5 2,5 3,5\n", {"line 1", "decimal comma"}});
  c.push_back({"xyz_decimal_comma_later", ".xyz", "1.5 2.5 3.5\n1,5 2,5 3,5\n", {"line 2", "decimal comma"}});
  c.push_back({"xyz_out_of_range", ".xyz", "1 2 3\n# c\n4 1e400 6\n", {"line 3", "out of range"}});
  c.push_back({"xyz_float_overflow", ".txt", "1 2 3\n4 5 1e39\n", {"line 2", "float range"}});
  c.push_back({"xyz_mixed_counts", ".xyz", "1 2 3\n4 5 6\n7 8 9 10\n", {"line 3", "3 fields like line 1"}});
  c.push_back({"xyz_five_columns", ".csv", "1,2,3,4,5\n", {"line 1", "3, 4, 6 or 7"}});
  c.push_back({"xyz_colour_range", ".xyz", "1 2 3 10 20 30\n1 2 3 10 256 30\n", {"line 2", "0..255"}});
  c.push_back({"xyz_float_colour_range", ".xyz", "1 2 3 0.5 0.5 0.5\n1 2 3 0.5 1.5 0.5\n", {"line 2", "0..1"}});
  c.push_back({"xyz_int_mode_float", ".xyz", "1 2 3 10 20 30\n1 2 3 10 20.5 30\n", {"line 2", "'20.5'"}});
  c.push_back({"xyz_header_name", ".csv", "x,y,q\n1,2,3\n", {"line 1", "'q'"}});
  return c;
}

TEST(PointIoBadInput, EveryCaseIsAnInputErrorNamingFileAndPlace) {
  const auto dir = test::scratchDir();
  for (const BadCase& bad : cases()) {
    SCOPED_TRACE(bad.name);
    const auto file = dir / (bad.name + bad.ext);
    test::writeBytes(file, bad.bytes);
    try {
      readPointCloud(file);
      ADD_FAILURE() << bad.name << ": no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), file.string());
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      for (const std::string& s : bad.must_contain) EXPECT_NE(what.find(s), std::string::npos) << "'" << s << "' not in: " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos);
    }
  }
}

TEST(PointIoBadInput, MissingFilesFoldersAndExtensions) {
  const auto dir = test::scratchDir();
  EXPECT_THROW(readPointCloud(dir / "missing.ply"), InputError);
  std::filesystem::create_directory(dir / "folder.ply");
  try {
    readPointCloud(dir / "folder.ply");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("folder"), std::string::npos) << e.what();
  }
  test::writeBytes(dir / "scan.e57", "x");
  EXPECT_THROW(readPointCloud(dir / "scan.e57"), InputError);
}

}  // namespace
}  // namespace twin
