// The Leica PTX samples of PDAL's readers.ptx tests (shared/assets/scans/ptx_samples, see its
// SOURCE.txt) read right: counts, grids, registrations and points, checked against an independent
// little parser written here from the format description (stream-based, row-vector matrix), and
// against the values PDAL's own tests assert.
#include <gtest/gtest.h>

#include <fstream>
#include <locale>
#include <sstream>

#include "point_test_clouds.h"
#include "test_paths.h"
#include "twin/core/point_io.h"

namespace twin {
namespace {

std::filesystem::path sample(const std::string& name) {
  return test::sharedAssets() / "scans" / "ptx_samples" / name;
}

struct OraclePoint {
  Eigen::Vector3f p;
  float intensity;
  int r = -1, g = -1, b = -1;
  int scan, row, col;
};
struct OracleScan {
  int rows, cols;
  Eigen::Matrix4d row_vector_matrix;
};
struct Oracle {
  std::vector<OracleScan> scans;
  std::vector<OraclePoint> points;
  std::size_t missing = 0;
};

// Reads the file with streams: per scan cols, rows, 4 skipped lines, the 4x4 matrix M, then
// cols*rows point lines; world = [x y z 1] * M.
Oracle parseWithStreams(const std::filesystem::path& file) {
  std::ifstream in(file);
  in.imbue(std::locale::classic());
  Oracle o;
  std::string line;
  auto nextLine = [&]() -> std::istringstream {
    if (!std::getline(in, line)) line.clear();  // getline leaves `line` alone at the end
    std::istringstream ss(line);
    ss.imbue(std::locale::classic());
    return ss;
  };
  for (;;) {
    OracleScan s{};
    if (!(nextLine() >> s.cols)) break;
    nextLine() >> s.rows;
    for (int i = 0; i < 4; ++i) nextLine();
    for (int r = 0; r < 4; ++r) {
      auto ss = nextLine();
      for (int c = 0; c < 4; ++c) ss >> s.row_vector_matrix(r, c);
    }
    const int scan = int(o.scans.size());
    o.scans.push_back(s);
    for (int k = 0; k < s.rows * s.cols; ++k) {
      auto ss = nextLine();
      double x, y, z;
      OraclePoint p{};
      ss >> x >> y >> z >> p.intensity;
      if (!(ss >> p.r >> p.g >> p.b)) p.r = p.g = p.b = -1;
      if (x == 0 && y == 0 && z == 0) {
        ++o.missing;
        continue;
      }
      const Eigen::RowVector4d w = Eigen::RowVector4d(x, y, z, 1.0) * s.row_vector_matrix;
      p.p = Eigen::Vector3f(float(w[0]), float(w[1]), float(w[2]));
      p.scan = scan;
      p.row = k % s.rows;
      p.col = k / s.rows;
      o.points.push_back(p);
    }
  }
  return o;
}

void expectMatchesOracle(const std::string& name) {
  SCOPED_TRACE(name);
  const auto file = sample(name);
  ASSERT_TRUE(std::filesystem::exists(file)) << "shared assets missing: " << file;
  const Oracle o = parseWithStreams(file);
  PointReadStats stats;
  const PointCloud c = readPointCloud(file, {}, &stats);
  c.checkConsistent();
  ASSERT_EQ(c.size(), o.points.size());
  EXPECT_EQ(stats.missing_cells, o.missing);
  EXPECT_EQ(stats.points_kept, o.points.size());
  EXPECT_EQ(stats.points_in_file, o.points.size() + o.missing);
  ASSERT_EQ(c.scans.size(), o.scans.size());
  for (std::size_t s = 0; s < o.scans.size(); ++s) {
    EXPECT_EQ(c.scans[s].rows, o.scans[s].rows);
    EXPECT_EQ(c.scans[s].cols, o.scans[s].cols);
    const Eigen::Matrix4d world_from_scanner = o.scans[s].row_vector_matrix.transpose();
    EXPECT_LT((c.scans[s].worldFromScanner().matrix() - world_from_scanner).cwiseAbs().maxCoeff(), 1e-5);
  }
  for (std::size_t i = 0; i < c.size(); ++i) {
    const OraclePoint& p = o.points[i];
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(c.positions[i][k], p.p[k]) << "point " << i;
    EXPECT_EQ(c.intensity[i], p.intensity);
    EXPECT_EQ(c.scan_index[i], p.scan);
    EXPECT_EQ(c.row[i], p.row);
    EXPECT_EQ(c.col[i], p.col);
    EXPECT_EQ(c.scans[std::size_t(p.scan)].pointAt(p.row, p.col), std::int32_t(i));
    if (p.r >= 0) {
      ASSERT_TRUE(c.hasColors());
      EXPECT_EQ(c.colors[i], (Rgb8{std::uint8_t(p.r), std::uint8_t(p.g), std::uint8_t(p.b)}));
    } else {
      EXPECT_FALSE(c.hasColors());
    }
  }
  // The scanner position and axis lines of every sample agree with its matrix: nothing noted.
  auto reader = openPointReader(file);
  PointCloud chunk;
  while (reader->next(chunk)) {
  }
  EXPECT_EQ(reader->info().notes.size(), 0u);
}

TEST(PtxSamples, EverySampleMatchesAnIndependentParse) {
  for (const char* name : {"1.2-with-color.ptx", "complex-transform.ptx", "multiple-and-transform.ptx",
                           "no-color.ptx"}) {
    expectMatchesOracle(name);
  }
}

TEST(PtxSamples, WithColorAsPdalReadsIt) {
  const PointCloud c = readPointCloud(sample("1.2-with-color.ptx"));
  ASSERT_EQ(c.size(), 15u * 71u);
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_EQ(c.scans[0].cols, 15);
  EXPECT_EQ(c.scans[0].rows, 71);
  EXPECT_TRUE(c.scans[0].T_world_scanner.matrix() == Eigen::Matrix4d::Identity());
  EXPECT_FALSE(c.scans[0].registration.has_value());
  // PDAL's PtxReader.Basic (coordinates as float: 0.06 m steps at 6e5 m).
  EXPECT_EQ(c.positions[0], Eigen::Vector3f(637012.24f, 849028.31f, 431.66f));
  EXPECT_EQ(c.colors[0], (Rgb8{68, 77, 88}));
  EXPECT_FLOAT_EQ(c.intensity[0], 0.034912f);
  EXPECT_EQ(c.positions[489], Eigen::Vector3f(635770.47f, 851464.67f, 422.28f));
  EXPECT_EQ(c.colors[489], (Rgb8{105, 85, 114}));
  // Point 489 is column 489 / 71 = 6, row 489 % 71 = 63.
  EXPECT_EQ(c.col[489], 6);
  EXPECT_EQ(c.row[489], 63);
}

TEST(PtxSamples, ComplexTransformRegistersTheFourValidCells) {
  PointReadStats stats;
  const PointCloud c = readPointCloud(sample("complex-transform.ptx"), {}, &stats);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(stats.missing_cells, 8u);  // SOURCE.txt: 8 of 12 cells are "0 0 0" placeholders
  const ScanGrid& g = c.scans.at(0);
  EXPECT_EQ(g.cols, 2);
  EXPECT_EQ(g.rows, 6);
  EXPECT_FALSE(g.registration.has_value());  // rigid to the 6 decimals of the file
  EXPECT_TRUE(g.T_world_scanner.translation() == Eigen::Vector3d(-3.028748, -3.819741, -1.384333));
  // The scanner axes (lines 4-6) are the columns of the rotation.
  const Eigen::Matrix3d axes_as_columns = (Eigen::Matrix3d() << 0.999979, 0.003613, 0.005359,
                                           -0.003604, 0.999992, -0.001650,
                                           -0.005365, 0.001630, 0.999984).finished();
  EXPECT_LT((g.T_world_scanner.linear() - axes_as_columns).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((g.T_world_scanner.linear().transpose() * g.T_world_scanner.linear() -
             Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // PDAL's DisardEmptyWithComplexTransform: first valid point.
  EXPECT_NEAR(c.positions[0].x(), -3.034408, 2e-6);
  EXPECT_NEAR(c.positions[0].y(), -3.173781, 2e-6);
  EXPECT_NEAR(c.positions[0].z(), -1.823750, 2e-6);
  EXPECT_EQ(c.colors[0], (Rgb8{33, 38, 24}));
  EXPECT_FLOAT_EQ(c.intensity[0], 0.494911f);
  // Lines 5-8 of the 12 hold the points: column 0 rows 4, 5 and column 1 rows 0, 1.
  EXPECT_EQ(g.pointAt(4, 0), 0);
  EXPECT_EQ(g.pointAt(5, 0), 1);
  EXPECT_EQ(g.pointAt(0, 1), 2);
  EXPECT_EQ(g.pointAt(1, 1), 3);
  int empty = 0;
  for (std::int32_t p : g.cell_to_point) empty += p == ScanGrid::kEmpty;
  EXPECT_EQ(empty, 8);
}

TEST(PtxSamples, MultipleScansInOneFileWithAScalingRegistration) {
  const PointCloud c = readPointCloud(sample("multiple-and-transform.ptx"));
  ASSERT_EQ(c.size(), 8u);
  ASSERT_EQ(c.scans.size(), 2u);
  EXPECT_EQ(c.scans[0].cols, 2);
  EXPECT_EQ(c.scans[0].rows, 2);
  EXPECT_EQ(c.scans[1].cols, 4);
  EXPECT_EQ(c.scans[1].rows, 1);
  // Scan 0: z scaled by 2 and shifted: kept whole as the registration; its rigid part is the shift.
  ASSERT_TRUE(c.scans[0].registration.has_value());
  Eigen::Matrix4d want = Eigen::Matrix4d::Identity();
  want(2, 2) = 2.0;
  want.block<3, 1>(0, 3) = Eigen::Vector3d(600000.0, 800000.0, 400.0);
  EXPECT_TRUE(c.scans[0].registration->matrix() == want);
  EXPECT_TRUE(c.scans[0].T_world_scanner.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(c.scans[0].T_world_scanner.translation() == Eigen::Vector3d(600000.0, 800000.0, 400.0));
  EXPECT_FALSE(c.scans[1].registration.has_value());
  // PDAL's MultipleClouds: both scans hold the same four points once registered.
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.scan_index[std::size_t(i)], 0);
    EXPECT_EQ(c.scan_index[std::size_t(i) + 4], 1);
    for (int k = 0; k < 3; ++k) {
      EXPECT_FLOAT_EQ(c.positions[std::size_t(i)][k], c.positions[std::size_t(i) + 4][k]);
    }
  }
  EXPECT_FALSE(c.hasColors());
}

TEST(PtxSamples, NoColorHasIntensityOnly) {
  const PointCloud c = readPointCloud(sample("no-color.ptx"));
  ASSERT_EQ(c.size(), 15u);
  EXPECT_FALSE(c.hasColors());
  EXPECT_EQ(c.scans.at(0).cols, 15);
  EXPECT_EQ(c.scans.at(0).rows, 1);
  EXPECT_EQ(c.positions[14], Eigen::Vector3f(635795.24f, 849310.43f, 426.61f));
  EXPECT_FLOAT_EQ(c.intensity[14], 0.035645f);
}

TEST(PtxSamples, CropWhileReadingEqualsFilteringAfterwards) {
  const auto file = sample("1.2-with-color.ptx");
  const PointCloud all = readPointCloud(file);
  const Eigen::Vector3d lo(636000, 849500, 400), hi(637000, 851000, 440);
  const CropRegion box = CropRegion::makeBox(lo, hi);
  const CropRegion sphere = CropRegion::makeSphere(Eigen::Vector3d(637000, 851000, 430), 1200);
  for (const CropRegion& r : {box, sphere}) {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Eigen::Vector3d p = all.positions[i].cast<double>();
      const bool in = r.kind == CropRegion::Kind::kBox
                          ? (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()
                                 : (p - r.center).squaredNorm() <= r.radius * r.radius;
      if (in) keep.push_back(i);
    }
    ASSERT_GT(keep.size(), 20u);
    ASSERT_LT(keep.size(), all.size() - 20);
    PointReadOptions o;
    o.crop = r;
    o.chunk_points = 100;
    PointReadStats stats;
    test::expectSameCloud(all.select(keep), readPointCloud(file, o, &stats));
    EXPECT_EQ(stats.cropped_out, all.size() - keep.size());
  }
}

TEST(PtxSamples, WritingWhatWasReadReadsBackTheSame) {
  const auto dir = test::scratchDir();
  for (const char* name : {"1.2-with-color.ptx", "complex-transform.ptx", "multiple-and-transform.ptx"}) {
    const PointCloud c = readPointCloud(sample(name));
    writePointCloud(dir / name, c);
    test::expectSameCloud(c, readPointCloud(dir / name));
    writePointCloud(dir / (std::string(name) + ".ply"), c);
    test::expectSameCloud(c, readPointCloud(dir / (std::string(name) + ".ply")));
  }
}

TEST(PtxSamples, AHeaderWhosePoseLinesDisagreeWithTheMatrixIsNoted) {
  const auto dir = test::scratchDir();
  test::writeBytes(dir / "n.ptx",
                   "1\n1\n5 5 5\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 0.5\n");
  auto reader = openPointReader(dir / "n.ptx");
  PointCloud chunk;
  ASSERT_TRUE(reader->next(chunk));
  EXPECT_EQ(chunk.positions[0], Eigen::Vector3f(1, 2, 3));  // the matrix (identity) is applied
  ASSERT_EQ(reader->info().notes.size(), 1u);
  EXPECT_NE(reader->info().notes[0].find("scan 0"), std::string::npos);
}

}  // namespace
}  // namespace twin
