// Files as other programs write them: PLY with faces, list properties, diffuse_* or 16-bit or float
// colours, scalar_intensity, CRLF / CR-only line ends and a BOM; PCL's PCD conventions (packed rgb
// as float bits or as the ascii integer, organized clouds with NaN holes, "_" padding, COUNT > 1,
// binary_compressed with back-references); XYZ/CSV with header rows, blanks around commas and
// 0..1 colours. Expected values are written out by hand from the bytes in each test.
#include <gtest/gtest.h>

#include <cmath>

#include "point_test_clouds.h"
#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/internal/lzf.h"
#include "twin/core/point_io.h"

namespace twin {
namespace {

using test::rawBytes;

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

const char* kAsciiPly =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "obj_info scanner X\n"
    "element material 2\n"
    "property list uchar float values\n"
    "element vertex 3\n"
    "property double x\n"
    "property double y\n"
    "property double z\n"
    "property float nx\n"
    "property list uchar int neighbours\n"
    "property uchar diffuse_red\n"
    "property uchar diffuse_green\n"
    "property uchar diffuse_blue\n"
    "property float scalar_Intensity\n"
    "element face 1\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "3 0.5 0.25 1\n"
    "0\n"
    "1.5 -2 3e2 0.1 2 7 8 255 0 17 0.75\n"
    "0.1 0.2 0.3 0 0 1 2 3 -4.5\n"
    "-1 -2 -3 1 3 1 2 3 4 5 6 1e-3\n"
    "3 0 1 2\n";

void expectAsciiPlyContent(const PointCloud& c) {
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3f(1.5f, -2.0f, 300.0f));
  EXPECT_EQ(c.positions[1], Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(c.positions[2], Eigen::Vector3f(-1.0f, -2.0f, -3.0f));
  EXPECT_EQ(c.colors[0], (Rgb8{255, 0, 17}));
  EXPECT_EQ(c.colors[1], (Rgb8{1, 2, 3}));
  EXPECT_EQ(c.colors[2], (Rgb8{4, 5, 6}));
  EXPECT_EQ(c.intensity, (std::vector<float>{0.75f, -4.5f, 1e-3f}));
  EXPECT_FALSE(c.hasGridIndex());
}

TEST(PointIoForeign, AsciiPlyWithOtherElementsListsAndAliases) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "a.ply", kAsciiPly);
  expectAsciiPlyContent(readPointCloud(dir / "a.ply"));
}

TEST(PointIoForeign, LineEndsAndBomDoNotMatter) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "crlf.ply", replaceAll(kAsciiPly, "\n", "\r\n"));
  test::writeBytes(dir / "cr.ply", replaceAll(kAsciiPly, "\n", "\r"));
  test::writeBytes(dir / "bom.ply", "\xEF\xBB\xBF" + std::string(kAsciiPly));
  for (const char* f : {"crlf.ply", "cr.ply", "bom.ply"}) {
    SCOPED_TRACE(f);
    expectAsciiPlyContent(readPointCloud(dir / f));
  }
  test::writeBytes(dir / "cr.xyz", "1 2 3\r4 5 6\r\n7 8 9");
  EXPECT_EQ(readPointCloud(dir / "cr.xyz").size(), 3u);
}

// Binary: a face element before the vertices, a list property inside them (variable-size records,
// staging path), 16-bit colours, int intensity, both endiannesses; and CR-only header lines
// followed by data that starts with '\n' bytes.
std::string binaryPly(bool be, const std::string& eol) {
  std::string h = "ply" + eol + "format " + (be ? "binary_big_endian" : "binary_little_endian") + " 1.0" + eol +
                  "element face 1" + eol + "property list uchar int vertex_indices" + eol +
                  "element vertex 2" + eol + "property float x" + eol + "property float y" + eol +
                  "property float z" + eol + "property list uint8 uint16 junk" + eol +
                  "property uint16 red" + eol + "property uint16 green" + eol + "property uint16 blue" + eol +
                  "property int intensity" + eol + "end_header" + eol;
  std::string d;
  // The face: 10 indices, so the data starts with byte 0x0a ('\n') right after "end_header\r".
  d += char(10);
  for (int i = 0; i < 10; ++i) d += rawBytes(std::int32_t(i), be);
  // Vertex 0: x = 0x0000000a, another '\n' byte.
  d += rawBytes(1.40129846e-44f, be) + rawBytes(2.0f, be) + rawBytes(3.0f, be) + char(1) + rawBytes(std::uint16_t(9), be) +
       rawBytes(std::uint16_t(65535), be) + rawBytes(std::uint16_t(256), be) + rawBytes(std::uint16_t(0x7f00), be) +
       rawBytes(std::int32_t(-7), be);
  d += rawBytes(-4.0f, be) + rawBytes(5.0f, be) + rawBytes(6.5f, be) + char(0) + rawBytes(std::uint16_t(0), be) +
       rawBytes(std::uint16_t(255), be) + rawBytes(std::uint16_t(1000), be) + rawBytes(std::int32_t(123456), be);
  return h + d;
}

TEST(PointIoForeign, BinaryPlyWithListsSixteenBitColoursBothEndians) {
  const auto dir = test::scratchDir();
  for (bool be : {false, true}) {
    for (const char* eol : {"\n", "\r\n", "\r"}) {
      SCOPED_TRACE(std::string(be ? "be " : "le ") + (eol[0] == '\r' ? (eol[1] ? "crlf" : "cr") : "lf"));
      const auto file = dir / "b.ply";
      test::writeBytes(file, binaryPly(be, eol));
      PointReadStats stats;
      const PointCloud c = readPointCloud(file, {}, &stats);
      ASSERT_EQ(c.size(), 2u);
      EXPECT_EQ(c.positions[0], Eigen::Vector3f(1.40129846e-44f, 2, 3));  // 0x0000000a
      EXPECT_EQ(c.positions[1], Eigen::Vector3f(-4, 5, 6.5f));
      EXPECT_EQ(c.colors[0], (Rgb8{255, 1, 0x7f}));  // 16-bit colours keep their high byte
      EXPECT_EQ(c.colors[1], (Rgb8{0, 0, 3}));
      EXPECT_EQ(c.intensity, (std::vector<float>{-7.0f, 123456.0f}));
      EXPECT_EQ(stats.bytes, std::filesystem::file_size(file));
    }
  }
}

TEST(PointIoForeign, PlyFloatColoursAreZeroToOne) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "f.ply",
                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "property float red\nproperty float green\nproperty double blue\nend_header\n1 2 3 1 0.5 0\n");
  EXPECT_EQ(readPointCloud(dir / "f.ply").colors[0], (Rgb8{255, 128, 0}));
}

TEST(PointIoForeign, PlyGridIndicesWithoutCommentsGetJustLargeEnoughGrids) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "g.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "property int scan\nproperty int row\nproperty int col\nend_header\n"
                   "1 1 1 1 4 2\n2 2 2 0 0 0\n3 3 3 1 0 7\n");
  const PointCloud c = readPointCloud(dir / "g.ply");
  c.checkConsistent();
  ASSERT_EQ(c.scans.size(), 2u);
  EXPECT_EQ(c.scans[0].rows, 1);
  EXPECT_EQ(c.scans[0].cols, 1);
  EXPECT_EQ(c.scans[1].rows, 5);
  EXPECT_EQ(c.scans[1].cols, 8);
  EXPECT_EQ(c.scans[1].pointAt(4, 2), 0);
  EXPECT_EQ(c.scans[1].pointAt(0, 7), 2);
  EXPECT_EQ(c.scans[0].pointAt(0, 0), 1);
}

TEST(PointIoForeign, PcdAsPclWritesIt) {
  const auto dir = test::scratchDir();
  // PCL ascii: rgb as the uint32 integer (PCL >= 1.8) or as the float; "_" padding; a COUNT 3
  // field that is skipped; intensity last.
  std::string rgb_float;
  {
    const std::uint32_t bits = 0x00102030;
    float f;
    std::memcpy(&f, &bits, 4);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", double(f));
    rgb_float = buf;
  }
  test::writeBytes(dir / "a.pcd",
                   "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z _ rgb normal intensity\n"
                   "SIZE 4 4 4 1 4 4 4\nTYPE F F F U F F F\nCOUNT 1 1 1 4 1 3 1\nWIDTH 2\nHEIGHT 1\n"
                   "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                   "1 2 3 0 0 0 0 16711935 0 0 1 0.5\n"
                   "4 5 6 0 0 0 0 " + rgb_float + " 0 1 0 7\n");
  const PointCloud c = readPointCloud(dir / "a.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(c.colors[0], (Rgb8{255, 0, 255}));  // 16711935 = 0xff00ff
  EXPECT_EQ(c.colors[1], (Rgb8{0x10, 0x20, 0x30}));
  EXPECT_EQ(c.intensity, (std::vector<float>{0.5f, 7.0f}));

  // Binary with the same layout: padding bytes, packed float rgb, 3 normals.
  std::string bin = "VERSION .7\nFIELDS x y z _ rgb normal intensity\nSIZE 4 4 4 1 4 4 4\nTYPE F F F U F F F\n"
                    "COUNT 1 1 1 4 1 3 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n";
  const std::uint32_t bits = 0x00abcdef;
  float packed;
  std::memcpy(&packed, &bits, 4);
  bin += rawBytes(1.0f) + rawBytes(2.0f) + rawBytes(3.0f) + std::string(4, 'x') + rawBytes(packed) +
         rawBytes(0.0f) + rawBytes(0.0f) + rawBytes(1.0f) + rawBytes(9.0f);
  test::writeBytes(dir / "b.pcd", bin);
  const PointCloud b = readPointCloud(dir / "b.pcd");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.colors[0], (Rgb8{0xab, 0xcd, 0xef}));
  EXPECT_EQ(b.intensity[0], 9.0f);
}

TEST(PointIoForeign, OrganizedPcdBecomesAGridPosedAtTheViewpoint) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "o.pcd",
                   "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 2\n"
                   "VIEWPOINT 1 2 3 0.70710678118654757 0 0 0.70710678118654757\nPOINTS 6\nDATA ascii\n"
                   "0 0 1\nnan nan nan\n0 0 3\n0 0 4\n0 0 5\nnan nan nan\n");
  PointReadStats stats;
  const PointCloud c = readPointCloud(dir / "o.pcd", {}, &stats);
  c.checkConsistent();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(stats.non_finite_dropped, 2u);
  ASSERT_EQ(c.scans.size(), 1u);
  const ScanGrid& g = c.scans[0];
  EXPECT_EQ(g.rows, 2);
  EXPECT_EQ(g.cols, 3);
  EXPECT_TRUE(g.T_world_scanner.translation() == Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(g.T_world_scanner.linear().isApprox(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_EQ(g.pointAt(0, 0), 0);
  EXPECT_EQ(g.pointAt(0, 1), ScanGrid::kEmpty);
  EXPECT_EQ(g.pointAt(0, 2), 1);
  EXPECT_EQ(g.pointAt(1, 0), 2);
  EXPECT_EQ(g.pointAt(1, 1), 3);
  EXPECT_EQ(g.pointAt(1, 2), ScanGrid::kEmpty);
}

TEST(PointIoForeign, PcdBinaryCompressedWithHandMadeLzf) {
  const auto dir = test::scratchDir();
  // Two points x y z, stored field by field: x0 x1 y0 y1 z0 z1 with x0 = x1 = y0 = y1 = 1.0f and
  // z = 2, 3. LZF: a 4-byte literal (1.0f), then a back-reference of 12 bytes at distance 4
  // (ctrl (12-2)=7+3 -> len code 7 with extra byte 3, offset 3), then an 8-byte literal.
  std::string lzf;
  lzf += char(3) + rawBytes(1.0f);
  lzf += char(7 << 5) + std::string(1, char(3)) + std::string(1, char(3));
  lzf += char(7) + rawBytes(2.0f) + rawBytes(3.0f);
  std::vector<char> out(24);
  ASSERT_FALSE(pointio::lzfDecompress(lzf.data(), lzf.size(), out.data(), out.size()).has_value());
  std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                    "POINTS 2\nDATA binary_compressed\n" +
                    rawBytes(std::uint32_t(lzf.size())) + rawBytes(std::uint32_t(24)) + lzf;
  test::writeBytes(dir / "c.pcd", pcd);
  const PointCloud c = readPointCloud(dir / "c.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3f(1, 1, 2));
  EXPECT_EQ(c.positions[1], Eigen::Vector3f(1, 1, 3));
}

TEST(PointIoForeign, LzfRoundTripsRepetitiveAndRandomData) {
  std::mt19937_64 rng(3);
  for (int kind = 0; kind < 3; ++kind) {
    std::vector<char> data(100000);
    for (std::size_t i = 0; i < data.size(); ++i) {
      data[i] = kind == 0 ? char(rng()) : kind == 1 ? char(i % 7) : char((i / 1000) & 1 ? rng() % 3 : 0);
    }
    const std::vector<char> packed = pointio::lzfCompress(data.data(), data.size());
    if (kind == 1) {
      EXPECT_LT(packed.size(), data.size() / 20);
    }
    std::vector<char> back(data.size());
    ASSERT_FALSE(pointio::lzfDecompress(packed.data(), packed.size(), back.data(), back.size()).has_value());
    EXPECT_EQ(back, data);
    // One byte short of output: an error, not a write past the end.
    std::vector<char> small(data.size() - 1);
    EXPECT_TRUE(pointio::lzfDecompress(packed.data(), packed.size(), small.data(), small.size()).has_value());
  }
}

TEST(PointIoForeign, XyzHeaderRowsCommaBlanksAndUnitColours) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "a.csv", "//X,Y,Z,R,G,B,Intensity\n1.5 , 2 ,3,255,0,128,0.25\n# note\n\n-1,-2,-3,1,2,3,1e-3\n");
  PointCloud c = readPointCloud(dir / "a.csv");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3f(1.5f, 2, 3));
  EXPECT_EQ(c.colors[0], (Rgb8{255, 0, 128}));
  EXPECT_EQ(c.intensity[1], 1e-3f);
  // Columns in another order, named.
  test::writeBytes(dir / "b.csv", "intensity,z,y,x\n7,3,2,1\n");
  c = readPointCloud(dir / "b.csv");
  EXPECT_EQ(c.positions[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.intensity[0], 7.0f);
  // 0..1 colours, decided by the first data line; blanks and tabs; a leading '+'.
  test::writeBytes(dir / "c.txt", "1\t2  3 0.5 1 0\n+4 5 6 1 0 0.2\n");
  c = readPointCloud(dir / "c.txt");
  EXPECT_EQ(c.colors[0], (Rgb8{128, 255, 0}));
  EXPECT_EQ(c.colors[1], (Rgb8{255, 0, 51}));
  EXPECT_EQ(c.positions[1].x(), 4.0f);
  EXPECT_FALSE(c.hasIntensity());
}

}  // namespace
}  // namespace twin
