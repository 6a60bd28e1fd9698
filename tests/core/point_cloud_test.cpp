// PointCloud and its scan grids: cropping, selecting, appending and grid rebuilding against
// hand-computed expectations; consistency checks that catch broken invariants.
#include "twin/core/point_cloud.h"

#include <gtest/gtest.h>

#include "point_test_clouds.h"
#include "twin/core/error.h"

namespace twin {
namespace {

TEST(CropRegion, BoxAndSphereIncludeTheirBoundary) {
  const CropRegion box = CropRegion::makeBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(box.active());
  EXPECT_TRUE(box.contains(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(box.contains(Eigen::Vector3f(1, 2, 3)));
  EXPECT_FALSE(box.contains(Eigen::Vector3f(1.0001f, 1, 1)));
  EXPECT_FALSE(box.contains(Eigen::Vector3f(0.5f, -1e-7f, 1)));
  const CropRegion sphere = CropRegion::makeSphere(Eigen::Vector3d(1, 1, 1), 2.0);
  EXPECT_TRUE(sphere.contains(Eigen::Vector3f(3, 1, 1)));
  EXPECT_FALSE(sphere.contains(Eigen::Vector3f(3.0001f, 1, 1)));
  EXPECT_TRUE(CropRegion::none().contains(Eigen::Vector3f(1e30f, 0, 0)));
  EXPECT_FALSE(CropRegion::none().active());
  EXPECT_THROW(CropRegion::makeBox(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1)), InternalError);
  EXPECT_THROW(CropRegion::makeSphere(Eigen::Vector3d::Zero(), -1.0), InternalError);
}

PointCloud gridOfSix() {
  // One 2 x 3 scan; points at cells (0,0) (0,2) (1,1) (1,2) in this order.
  PointCloud c;
  ScanGrid g;
  g.rows = 2;
  g.cols = 3;
  c.scans.push_back(g);
  const int cells[4][2] = {{0, 0}, {0, 2}, {1, 1}, {1, 2}};
  for (int i = 0; i < 4; ++i) {
    c.positions.emplace_back(float(i), 0.f, 0.f);
    c.intensity.push_back(0.1f * float(i));
    c.scan_index.push_back(0);
    c.row.push_back(cells[i][0]);
    c.col.push_back(cells[i][1]);
  }
  c.rebuildGrids();
  return c;
}

TEST(PointCloud, RebuildGridsMapsCellsToPoints) {
  const PointCloud c = gridOfSix();
  c.checkConsistent();
  EXPECT_EQ(c.scans[0].cell_to_point, (std::vector<std::int32_t>{0, -1, 1, -1, 2, 3}));
  EXPECT_EQ(c.scans[0].pointAt(1, 1), 2);
}

TEST(PointCloud, SelectAndCropRebuildTheGrids) {
  const PointCloud c = gridOfSix();
  const PointCloud s = c.select({3, 0});
  s.checkConsistent();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.positions[0].x(), 3.0f);
  EXPECT_EQ(s.intensity, (std::vector<float>{0.3f, 0.0f}));
  EXPECT_EQ(s.scans[0].cell_to_point, (std::vector<std::int32_t>{1, -1, -1, -1, -1, 0}));
  const PointCloud k = c.cropped(CropRegion::makeBox(Eigen::Vector3d(0.5, -1, -1), Eigen::Vector3d(2.5, 1, 1)));
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k.scans[0].cell_to_point, (std::vector<std::int32_t>{-1, -1, 0, -1, 1, -1}));
  EXPECT_THROW(c.select({4}), InternalError);
}

TEST(PointCloud, AppendShiftsScansAndBuiltGrids) {
  PointCloud a = gridOfSix();
  const PointCloud b = gridOfSix();
  a.append(b);
  a.checkConsistent();
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(a.scans.size(), 2u);
  EXPECT_EQ(a.scan_index[5], 1);
  EXPECT_EQ(a.scans[1].cell_to_point, (std::vector<std::int32_t>{4, -1, 5, -1, 6, 7}));
  PointCloud empty;
  empty.append(b);  // an empty cloud takes the attributes
  EXPECT_TRUE(empty.hasIntensity());
  PointCloud no_intensity = test::makeCloud(3, {}, 1);
  EXPECT_THROW(no_intensity.append(b), InternalError);
}

TEST(PointCloud, BrokenInvariantsAreCaught) {
  PointCloud c = gridOfSix();
  c.row[1] = 2;  // outside the 2 rows
  EXPECT_THROW(c.checkConsistent(), InternalError);
  EXPECT_THROW(c.rebuildGrids(), InternalError);
  c = gridOfSix();
  c.col[1] = 0;  // same cell as point 0
  EXPECT_THROW(c.rebuildGrids(), InternalError);
  c = gridOfSix();
  c.intensity.pop_back();
  EXPECT_THROW(c.checkConsistent(), InternalError);
  c = gridOfSix();
  c.scans[0].cell_to_point[1] = 0;  // a cell naming a point of another cell
  EXPECT_THROW(c.checkConsistent(), InternalError);
}

TEST(PointCloud, ResizeKeepsExactlyTheNamedAttributes) {
  PointCloud c;
  PointAttributes a;
  a.colors = a.labels = true;
  c.resize(5, a);
  EXPECT_TRUE(c.attributes() == a);
  EXPECT_EQ(c.label, std::vector<std::int32_t>(5, 0));
  c.resize(2, PointAttributes{});
  EXPECT_FALSE(c.hasColors());
  EXPECT_EQ(c.size(), 2u);
  EXPECT_TRUE(test::makeCloud(10, test::allAttributes(), 2).attributes() == test::allAttributes());
}

TEST(PointCloud, BoundsAndLabels) {
  const PointCloud c = gridOfSix();
  const Eigen::AlignedBox3d b = c.bounds();
  EXPECT_EQ(b.min(), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(b.max(), Eigen::Vector3d(3, 0, 0));
  EXPECT_TRUE(PointCloud{}.bounds().isEmpty());
  EXPECT_STREQ(toString(PointLabel::kDynamicHarness), "dynamic_harness");
  EXPECT_STREQ(toString(PointLabel::kUnknown), "unknown");
}

TEST(ScanGrid, WorldFromScannerIsTheRegistrationWhenThereIsOne) {
  ScanGrid g;
  g.T_world_scanner.translation() = Eigen::Vector3d(1, 2, 3);
  EXPECT_TRUE(g.worldFromScanner().matrix() == g.T_world_scanner.matrix());
  Eigen::Affine3d scaled = Eigen::Affine3d::Identity();
  scaled.linear() = Eigen::Vector3d(1, 1, 2).asDiagonal();
  g.registration = scaled;
  EXPECT_TRUE(g.worldFromScanner().matrix() == scaled.matrix());
}

}  // namespace
}  // namespace twin
