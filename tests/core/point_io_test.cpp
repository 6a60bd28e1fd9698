// Round trips of every point format and variant, exact to the bit for what the format can hold,
// plus streaming (chunked reads equal whole reads), cropping against brute force, statistics and
// non-finite handling.
#include "twin/core/point_io.h"

#include <gtest/gtest.h>

#include <limits>
#include <numeric>
#include <tuple>

#include "point_test_clouds.h"
#include "test_paths.h"
#include "twin/core/error.h"

namespace twin {
namespace {

using test::expectSameCloud;
using test::makeCloud;

struct Variant {
  const char* name;
  const char* ext;
  bool binary;
  bool big_endian;
  bool compressed;
  bool double_coordinates;
};

const Variant kFullVariants[] = {
    {"ply_ascii", ".ply", false, false, false, false},
    {"ply_ascii_double", ".ply", false, false, false, true},
    {"ply_le", ".ply", true, false, false, false},
    {"ply_le_double", ".ply", true, false, false, true},
    {"ply_be", ".ply", true, true, false, false},
    {"ply_be_double", ".ply", true, true, false, true},
    {"pcd_ascii", ".pcd", false, false, false, false},
    {"pcd_ascii_double", ".pcd", false, false, false, true},
    {"pcd_binary", ".pcd", true, false, false, false},
    {"pcd_binary_double", ".pcd", true, false, false, true},
    {"pcd_compressed", ".pcd", true, false, true, false},
    {"pcd_compressed_double", ".pcd", true, false, true, true},
};

PointWriteOptions optionsOf(const Variant& v) {
  PointWriteOptions o;
  o.binary = v.binary;
  o.big_endian = v.big_endian;
  o.compressed = v.compressed;
  o.double_coordinates = v.double_coordinates;
  return o;
}

// Every attribute subset that matters: none, each alone, all.
std::vector<PointAttributes> attributeSets() {
  std::vector<PointAttributes> sets(7);
  sets[1].colors = true;
  sets[2].intensity = true;
  sets[3].grid_index = true;
  sets[4].labels = true;
  sets[5].instances = true;
  sets[6] = test::allAttributes();
  return sets;
}

TEST(PointIo, PlyAndPcdRoundTripEveryVariantAndAttributeSet) {
  const auto dir = test::scratchDir();
  std::uint64_t seed = 1;
  for (const Variant& v : kFullVariants) {
    for (const PointAttributes& a : attributeSets()) {
      SCOPED_TRACE(std::string(v.name) + " colors=" + std::to_string(a.colors) + " intensity=" +
                   std::to_string(a.intensity) + " grid=" + std::to_string(a.grid_index) +
                   " labels=" + std::to_string(a.labels) + " instances=" + std::to_string(a.instances));
      const PointCloud cloud = makeCloud(300, a, ++seed);
      const auto file = dir / (std::string(v.name) + std::to_string(seed) + v.ext);
      writePointCloud(file, cloud, optionsOf(v));
      PointReadStats stats;
      const PointCloud back = readPointCloud(file, {}, &stats);
      expectSameCloud(cloud, back);
      EXPECT_EQ(stats.points_in_file, cloud.size());
      EXPECT_EQ(stats.points_kept, cloud.size());
      EXPECT_EQ(stats.bytes, std::filesystem::file_size(file));
      const auto reader = openPointReader(file);
      EXPECT_EQ(reader->info().double_coordinates, v.double_coordinates);
      EXPECT_EQ(*reader->info().declared_points, cloud.size());
      EXPECT_TRUE(reader->info().attributes == a);
    }
  }
}

TEST(PointIo, XyzRoundTripHoldsPositionsColorsAndIntensity) {
  const auto dir = test::scratchDir();
  for (const char* ext : {".xyz", ".txt", ".csv"}) {
    for (int mask = 0; mask < 4; ++mask) {
      PointAttributes a;
      a.colors = mask & 1;
      a.intensity = mask & 2;
      SCOPED_TRACE(std::string(ext) + " mask " + std::to_string(mask));
      const PointCloud cloud = makeCloud(200, a, std::uint64_t(mask) + 50);
      const auto file = dir / (std::string("c") + std::to_string(mask) + ext);
      writePointCloud(file, cloud);
      expectSameCloud(cloud, readPointCloud(file));
    }
  }
}

// A PTX cloud: grids needed, intensity always present; one scan with a non-rigid registration.
PointCloud ptxCloud(bool colors) {
  PointAttributes a;
  a.colors = colors;
  a.intensity = true;
  a.grid_index = true;
  PointCloud c = makeCloud(1000, a, colors ? 7 : 8);
  Eigen::Affine3d scaled = Eigen::Affine3d(c.scans[1].T_world_scanner.matrix());
  scaled.linear() = scaled.linear() * Eigen::Vector3d(1.0, 1.0, 2.0).asDiagonal();
  c.scans[1].registration = scaled;
  return c;
}

// PTX holds no point order of its own: points come back scan by scan, column by column.
PointCloud inPtxOrder(const PointCloud& c) {
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::tuple(c.scan_index[a], c.col[a], c.row[a]) < std::tuple(c.scan_index[b], c.col[b], c.row[b]);
  });
  return c.select(order);
}

TEST(PointIo, PtxRoundTripKeepsGridsPosesAndPoints) {
  const auto dir = test::scratchDir();
  for (bool colors : {false, true}) {
    const PointCloud cloud = ptxCloud(colors);
    const auto file = dir / (colors ? "rgb.ptx" : "plain.ptx");
    writePointCloud(file, cloud);
    PointReadStats stats;
    const PointCloud back = readPointCloud(file, {}, &stats);
    expectSameCloud(inPtxOrder(cloud), back);
    ASSERT_TRUE(back.scans[1].registration.has_value());
    EXPECT_TRUE(back.scans[1].registration->matrix() == cloud.scans[1].registration->matrix());
    // Every cell is a line: 12 + 10 cells, the empty ones counted as missing.
    EXPECT_EQ(stats.points_in_file, 22u);
    EXPECT_EQ(stats.missing_cells, 22u - cloud.size());
  }
}

TEST(PointIo, PtxWithoutIntensityWritesHalfAndNeedsGrids) {
  const auto dir = test::scratchDir();
  PointAttributes a;
  a.grid_index = true;
  PointCloud cloud = makeCloud(10, a, 3);
  writePointCloud(dir / "a.ptx", cloud);
  const PointCloud back = readPointCloud(dir / "a.ptx");
  ASSERT_EQ(back.size(), cloud.size());
  for (float i : back.intensity) EXPECT_EQ(i, 0.5f);
  PointCloud free_points = makeCloud(10, {}, 3);
  EXPECT_THROW(writePointCloud(dir / "b.ptx", free_points), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "b.ptx"));
}

TEST(PointIo, ChunkedReadingEqualsWholeReading) {
  const auto dir = test::scratchDir();
  const PointCloud cloud = makeCloud(300, test::allAttributes(), 99);
  const PointCloud big = makeCloud(5000, {}, 98);
  for (const Variant& v : kFullVariants) {
    for (const PointCloud* c : {&cloud, &big}) {
      const auto file = dir / (std::string(v.name) + std::to_string(c->size()) + v.ext);
      writePointCloud(file, *c, optionsOf(v));
      PointReadOptions o;
      o.chunk_points = 7;
      auto reader = openPointReader(file, o);
      PointCloud chunk, joined;
      std::size_t chunks = 0;
      while (reader->next(chunk)) {
        EXPECT_LE(chunk.size(), 7u);
        EXPECT_GE(chunk.size(), 1u);
        EXPECT_EQ(chunk.scans.size(), c->scans.size());
        chunk.scans.clear();
        joined.append(chunk);
        ++chunks;
      }
      EXPECT_TRUE(chunk.empty());
      EXPECT_EQ(chunks, (c->size() + 6) / 7);
      joined.scans = reader->info().scans;
      joined.rebuildGrids();
      expectSameCloud(*c, joined);
    }
  }
}

TEST(PointIo, CropWhileReadingEqualsBruteForce) {
  const auto dir = test::scratchDir();
  const PointCloud cloud = makeCloud(300, test::allAttributes(), 5);
  PointCloud dense_cloud = makeCloud(20000, {}, 6);
  for (auto& p : dense_cloud.positions) p *= 1e-3f;  // within +-1 m
  const PointCloud& dense = dense_cloud;
  const CropRegion regions[] = {
      CropRegion::makeBox(Eigen::Vector3d(-0.5, -0.2, -1.0), Eigen::Vector3d(0.4, 0.6, 0.3)),
      CropRegion::makeSphere(Eigen::Vector3d(0.1, -0.1, 0.2), 0.45),
      CropRegion::makeBox(Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)),
  };
  for (const Variant& v : {kFullVariants[0], kFullVariants[2], kFullVariants[4], kFullVariants[6],
                           kFullVariants[8], kFullVariants[10]}) {
    for (const PointCloud* c : {&cloud, &dense}) {
      const auto file = dir / (std::string(v.name) + std::to_string(c->size()) + v.ext);
      writePointCloud(file, *c, optionsOf(v));
      for (const CropRegion& r : regions) {
        PointReadOptions o;
        o.crop = r;
        o.chunk_points = 333;
        PointReadStats stats;
        const PointCloud got = readPointCloud(file, o, &stats);
        // Brute force: every point tested with the region's own formula, written out here.
        std::vector<std::size_t> keep;
        for (std::size_t i = 0; i < c->size(); ++i) {
          const Eigen::Vector3d p = c->positions[i].cast<double>();
          const bool in = r.kind == CropRegion::Kind::kBox
                              ? (p.array() >= r.box.min().array()).all() && (p.array() <= r.box.max().array()).all()
                              : (p - r.center).norm() <= r.radius;
          if (in) keep.push_back(i);
        }
        expectSameCloud(c->select(keep), got);
        EXPECT_EQ(stats.cropped_out, c->size() - keep.size());
        EXPECT_EQ(stats.points_in_file, stats.points_kept + stats.cropped_out);
        if (c == &dense) {
          EXPECT_GT(keep.size(), 100u);
          if (r.radius > 0) {
            EXPECT_LT(keep.size(), c->size());
          }
        }
      }
    }
  }
}

TEST(PointIo, NonFiniteCoordinatesAreDroppedAndCountedOrRejected) {
  const auto dir = test::scratchDir();
  PointCloud cloud = makeCloud(50, test::allAttributes(), 17);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  cloud.positions[3].x() = nan;
  cloud.positions[10].z() = inf;
  cloud.positions[11].y() = -inf;
  std::vector<std::size_t> finite;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (i != 3 && i != 10 && i != 11) finite.push_back(i);
  }
  const PointCloud want = cloud.select(finite);
  for (const Variant& v : {kFullVariants[0], kFullVariants[2], kFullVariants[4], kFullVariants[6],
                           kFullVariants[8], kFullVariants[10]}) {
    SCOPED_TRACE(v.name);
    const auto file = dir / (std::string(v.name) + v.ext);
    writePointCloud(file, cloud, optionsOf(v));
    PointReadStats stats;
    expectSameCloud(want, readPointCloud(file, {}, &stats));
    EXPECT_EQ(stats.non_finite_dropped, 3u);
    EXPECT_EQ(stats.points_in_file, cloud.size());
    PointReadOptions strict;
    strict.reject_non_finite = true;
    try {
      readPointCloud(file, strict);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      // The first bad point is vertex/point 3: line 3 + header lines in text, byte offset in binary.
      const bool named = what.find("vertex 3") != std::string::npos ||
                         what.find("point 3") != std::string::npos;
      EXPECT_TRUE(named) << what;
    }
  }
  // XYZ text: "nan" on line 2.
  test::writeBytes(dir / "n.xyz", "1 2 3\nnan 2 3\n4 5 inf\n7 8 9\n");
  PointReadStats stats;
  EXPECT_EQ(readPointCloud(dir / "n.xyz", {}, &stats).size(), 2u);
  EXPECT_EQ(stats.non_finite_dropped, 2u);
  PointReadOptions strict;
  strict.reject_non_finite = true;
  try {
    readPointCloud(dir / "n.xyz", strict);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

TEST(PointIo, ProgressReportsBytesUpToTheFileSize) {
  const auto dir = test::scratchDir();
  writePointCloud(dir / "p.ply", makeCloud(3000, {}, 2));
  PointReadOptions o;
  o.chunk_points = 1000;
  std::vector<std::uint64_t> done;
  std::uint64_t total = 0;
  readPointCloud(dir / "p.ply", o, nullptr, [&](std::uint64_t d, std::uint64_t t) {
    done.push_back(d);
    total = t;
  });
  ASSERT_EQ(done.size(), 3u);
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_EQ(done.back(), std::filesystem::file_size(dir / "p.ply"));
  EXPECT_EQ(total, std::filesystem::file_size(dir / "p.ply"));
}

TEST(PointIo, EmptyCloudsRoundTrip) {
  const auto dir = test::scratchDir();
  for (const Variant& v : kFullVariants) {
    const auto file = dir / (std::string(v.name) + v.ext);
    writePointCloud(file, PointCloud{}, optionsOf(v));
    EXPECT_TRUE(readPointCloud(file).empty()) << v.name;
  }
  writePointCloud(dir / "e.xyz", PointCloud{});
  EXPECT_TRUE(readPointCloud(dir / "e.xyz").empty());
}

TEST(PointIo, FormatFromExtension) {
  EXPECT_EQ(pointFormatFromExtension("a/b.PLY"), PointFormat::kPly);
  EXPECT_EQ(pointFormatFromExtension("b.pcd"), PointFormat::kPcd);
  EXPECT_EQ(pointFormatFromExtension("b.Ptx"), PointFormat::kPtx);
  EXPECT_EQ(pointFormatFromExtension("b.xyz"), PointFormat::kXyz);
  EXPECT_EQ(pointFormatFromExtension("b.txt"), PointFormat::kXyz);
  EXPECT_EQ(pointFormatFromExtension("b.csv"), PointFormat::kXyz);
  EXPECT_THROW(pointFormatFromExtension("b.e57"), InputError);
  EXPECT_THROW(pointFormatFromExtension("noext"), InputError);
}

TEST(PointIo, WriteIsAtomicAndOptionsAreChecked) {
  const auto dir = test::scratchDir();
  const PointCloud cloud = makeCloud(20, {}, 4);
  writePointCloud(dir / "keep.ply", cloud);
  const std::string before = test::readBytes(dir / "keep.ply");
  PointWriteOptions bad;
  bad.big_endian = true;
  bad.binary = false;
  EXPECT_THROW(writePointCloud(dir / "keep.ply", cloud, bad), InputError);
  PointWriteOptions compressed_ply;
  compressed_ply.compressed = true;
  EXPECT_THROW(writePointCloud(dir / "keep.ply", cloud, compressed_ply), InputError);
  EXPECT_EQ(before, test::readBytes(dir / "keep.ply"));
  // Only the target appears in the folder: no temporaries left behind.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace twin
