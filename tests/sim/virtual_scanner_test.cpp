// The virtual scanner against analytic geometry: a scanner inside a large axis-aligned room, whose
// walls are at known distances, so every noise-free range has a closed form.
#include "sim/virtual_scanner.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "twin/core/error.h"

namespace twin::sim {
namespace {

// An axis-aligned box with outward CCW faces (12 triangles).
Mesh boxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

// Inverts the box faces: seen from inside, the room's walls face the scanner.
Mesh roomMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Mesh m = boxMesh(lo, hi);
  for (auto& t : m.triangles) std::swap(t.y(), t.z());
  return m;
}

ScannerStation smallStation() {
  ScannerStation s;
  s.name = "s1";
  s.azimuth_min_deg = -30;
  s.azimuth_max_deg = 30;
  s.elevation_min_deg = -20;
  s.elevation_max_deg = 20;
  s.step_deg = 0.5;
  return s;
}

// Distance from the origin along `dir` to the inside of the box [lo, hi] (origin inside).
double rayToRoom(const Eigen::Vector3d& dir, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double t = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (dir[k] > 1e-12) t = std::min(t, hi[k] / dir[k]);
    if (dir[k] < -1e-12) t = std::min(t, lo[k] / dir[k]);
  }
  return t;
}

TEST(VirtualScanner, NoiseFreeRangesMatchTheRoomGeometry) {
  const Eigen::Vector3d lo(-4, -5, -1.5), hi(6, 7, 2.5);
  ScanSurface room{roomMesh(lo, hi), PointLabel::kEnvironment, 7, {}};
  VirtualScanner scanner({room});
  ScannerStation station = smallStation();
  VirtualScanParams params;
  params.noise_free = true;
  const VirtualScanResult res = scanner.scan(station, params);

  ASSERT_EQ(station.rows(), 81);
  ASSERT_EQ(station.cols(), 121);
  EXPECT_EQ(res.rays, 81 * 121);
  EXPECT_EQ(res.hits, res.rays);  // a closed room returns every ray
  EXPECT_EQ(res.back_face_hits, 0);
  ASSERT_EQ(res.cloud.scans.size(), 1u);
  const ScanGrid& grid = res.cloud.scans[0];
  EXPECT_EQ(grid.rows, 81);
  EXPECT_EQ(grid.cols, 121);
  double worst = 0;
  for (std::size_t i = 0; i < res.cloud.size(); ++i) {
    const int r = res.cloud.row[i], c = res.cloud.col[i];
    EXPECT_EQ(grid.pointAt(r, c), int(i));
    const double az = (-30 + 0.5 * c) * M_PI / 180, el = (-20 + 0.5 * r) * M_PI / 180;
    const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Eigen::Vector3d expected = rayToRoom(dir, lo, hi) * dir;
    worst = std::max(worst, (res.cloud.positions[i].cast<double>() - expected).norm());
    EXPECT_EQ(res.cloud.label[i], int(PointLabel::kEnvironment));
    EXPECT_EQ(res.cloud.instance[i], 7);
  }
  EXPECT_LT(worst, 2e-5);  // float precision at a few metres
}

TEST(VirtualScanner, StationPoseMovesTheBeamsRigidly) {
  const Eigen::Vector3d lo(-4, -5, -1.5), hi(6, 7, 2.5);
  ScanSurface room{roomMesh(lo, hi), PointLabel::kEnvironment, 0, {}};
  VirtualScanner scanner({room});
  ScannerStation station = smallStation();
  station.T_world_scanner = Eigen::Translation3d(1.0, -0.5, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  VirtualScanParams params;
  params.noise_free = true;
  const VirtualScanResult res = scanner.scan(station, params);
  const Eigen::Vector3d o = station.T_world_scanner.translation();
  for (std::size_t i = 0; i < res.cloud.size(); i += 37) {
    const int r = res.cloud.row[i], c = res.cloud.col[i];
    const double az = (-30 + 0.5 * c) * M_PI / 180, el = (-20 + 0.5 * r) * M_PI / 180;
    const Eigen::Vector3d dir_local(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Eigen::Vector3d dir = station.T_world_scanner.linear() * dir_local;
    const Eigen::Vector3d expected = o + rayToRoom(dir, lo - o, hi - o) * dir;
    EXPECT_LT((res.cloud.positions[i].cast<double>() - expected).norm(), 2e-5);
  }
}

TEST(VirtualScanner, RangeNoiseFollowsTheSigmaModel) {
  // A wall 10 m in front: the spread of ranges about the truth must match a + b*r.
  ScanSurface wall{boxMesh({10, -20, -20}, {11, 20, 20}), PointLabel::kEnvironment, 0, {}};
  VirtualScanner scanner({wall});
  ScannerStation station = smallStation();
  station.step_deg = 0.1;
  VirtualScanParams params;
  params.noise.mixed_pixel_probability = 0;
  params.seed = 3;
  const VirtualScanResult res = scanner.scan(station, params);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < res.cloud.size(); ++i) {
    const int r = res.cloud.row[i], c = res.cloud.col[i];
    const double az = (-30 + 0.1 * c) * M_PI / 180, el = (-20 + 0.1 * r) * M_PI / 180;
    const double truth = 10.0 / (std::cos(el) * std::cos(az));
    const double err = res.cloud.positions[i].cast<double>().norm() - truth;
    sum += err;
    sum2 += err * err;
  }
  const double n = double(res.cloud.size());
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  // Expected sigma at ~10.5 m mean range: 0.0005 + 0.0001 * 10.5 = 1.55 mm.
  EXPECT_NEAR(sigma, 0.00155, 0.00012);
  EXPECT_NEAR(mean, 0.0, 0.0001);
}

TEST(VirtualScanner, MixedPixelsOnlyAtDepthEdgesAndLabelledNoise) {
  // A pole in front of a wall: mixed pixels may appear only next to the pole's silhouette.
  ScanSurface wall{boxMesh({10, -20, -20}, {11, 20, 20}), PointLabel::kEnvironment, 0, {}};
  ScanSurface pole{boxMesh({4, -0.1, -5}, {4.2, 0.1, 5}), PointLabel::kLink, 1, {}};
  VirtualScanner scanner({wall, pole});
  ScannerStation station = smallStation();
  station.step_deg = 0.2;
  VirtualScanParams params;
  params.noise.mixed_pixel_probability = 1.0;
  const VirtualScanResult res = scanner.scan(station, params);
  EXPECT_GT(res.mixed_pixels, 0);
  const double edge_az = std::atan2(0.1, 4.0) * 180 / M_PI;  // pole silhouette at +-1.43 deg
  for (std::size_t i = 0; i < res.cloud.size(); ++i) {
    if (res.cloud.label[i] != int(PointLabel::kNoise)) continue;
    const double az = -30 + 0.2 * res.cloud.col[i];
    EXPECT_LT(std::abs(std::abs(az) - edge_az), 0.45) << "mixed pixel away from the silhouette at az " << az;
  }
}

TEST(VirtualScanner, SameSeedSameCloudWithAnyThreadCount) {
  ScanSurface wall{boxMesh({10, -20, -20}, {11, 20, 20}), PointLabel::kEnvironment, 0, {}};
  ScanSurface pole{boxMesh({4, -0.1, -5}, {4.2, 0.1, 5}), PointLabel::kLink, 1, {}};
  VirtualScanner scanner({wall, pole});
  ScannerStation station = smallStation();
  station.step_deg = 0.25;
  VirtualScanParams params;
  params.noise.angular_jitter_deg = 0.005;
  params.seed = 99;
  VirtualScanResult one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = scanner.scan(station, params);
  }
  two = scanner.scan(station, params);
  ASSERT_EQ(one.cloud.size(), two.cloud.size());
  for (std::size_t i = 0; i < one.cloud.size(); ++i) {
    ASSERT_EQ(one.cloud.positions[i], two.cloud.positions[i]);
    ASSERT_EQ(one.cloud.intensity[i], two.cloud.intensity[i]);
  }
  params.seed = 100;
  const VirtualScanResult other = scanner.scan(station, params);
  EXPECT_NE(other.cloud.positions[0], one.cloud.positions[0]);
}

TEST(VirtualScanner, StationInsideAnObjectSeesBackFaces) {
  ScanSurface block{boxMesh({-1, -1, -1}, {1, 1, 1}), PointLabel::kEnvironment, 0, {}};
  VirtualScanner scanner({block});
  ScannerStation station = smallStation();
  station.min_range_m = 0.1;
  VirtualScanParams params;
  params.noise_free = true;
  const VirtualScanResult res = scanner.scan(station, params);
  EXPECT_EQ(res.back_face_hits, res.hits);
  EXPECT_GT(res.hits, 0);
}

TEST(VirtualScanner, RejectsImpossibleStations) {
  ScanSurface wall{boxMesh({10, -20, -20}, {11, 20, 20}), PointLabel::kEnvironment, 0, {}};
  VirtualScanner scanner({wall});
  ScannerStation s = smallStation();
  s.step_deg = 0;
  EXPECT_THROW(scanner.scan(s, {}), InputError);
  s = smallStation();
  s.elevation_max_deg = 120;
  EXPECT_THROW(scanner.scan(s, {}), InputError);
}

}  // namespace
}  // namespace twin::sim
