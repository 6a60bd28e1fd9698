// Shared helpers of the point I/O tests: seeded random clouds with any set of attributes and grid
// scans, exact comparison of clouds, and raw file helpers for hand-made inputs.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "twin/core/point_cloud.h"

namespace twin::test {

inline void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(out.good()) << p;
}

inline std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

template <typename T>
std::string rawBytes(T v, bool big_endian = false) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  if (big_endian) std::reverse(s.begin(), s.end());
  return s;
}

// Two scans (3 x 4 and 2 x 5 cells) with a rigid pose each, or none; points fill a random subset
// of the cells (grid), or are free. Coordinates span 1e-3 .. 1e3 m with random mantissas, so that
// printing with too few digits would show.
inline PointCloud makeCloud(std::size_t n, const PointAttributes& a, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> mag(-3.0f, 3.0f), unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> byte(0, 255), small(-3, 20);
  PointCloud c;
  if (a.grid_index) {
    ScanGrid s0, s1;
    s0.rows = 3;
    s0.cols = 4;
    s0.T_world_scanner = Eigen::Translation3d(1.5, -2.25, 0.75) *
                         Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
    s1.rows = 2;
    s1.cols = 5;
    s1.T_world_scanner = Eigen::Translation3d(-10.0, 4.0, 1.0) *
                         Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ());
    c.scans = {s0, s1};
    // Distinct cells, shuffled; n is capped by the 22 cells.
    std::vector<std::array<int, 3>> cells;
    for (int s = 0; s < 2; ++s) {
      for (int r = 0; r < c.scans[std::size_t(s)].rows; ++r) {
        for (int col = 0; col < c.scans[std::size_t(s)].cols; ++col) cells.push_back({s, r, col});
      }
    }
    std::shuffle(cells.begin(), cells.end(), rng);
    if (n > cells.size()) n = cells.size();
    for (std::size_t i = 0; i < n; ++i) {
      c.scan_index.push_back(cells[i][0]);
      c.row.push_back(cells[i][1]);
      c.col.push_back(cells[i][2]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p;
    for (int k = 0; k < 3; ++k) p[k] = unit(rng) * std::pow(10.0f, mag(rng));
    c.positions.push_back(p);
    if (a.colors) c.colors.push_back(Rgb8{std::uint8_t(byte(rng)), std::uint8_t(byte(rng)), std::uint8_t(byte(rng))});
    if (a.intensity) c.intensity.push_back(std::abs(unit(rng)));
    if (a.labels) c.label.push_back(small(rng));
    if (a.instances) c.instance.push_back(small(rng) * 1000);
  }
  c.rebuildGrids();
  return c;
}

inline PointAttributes allAttributes() {
  PointAttributes a;
  a.colors = a.intensity = a.grid_index = a.labels = a.instances = true;
  return a;
}

// Bit-exact comparison of everything two clouds hold (grids: sizes, poses and cells).
inline void expectSameCloud(const PointCloud& want, const PointCloud& got) {
  ASSERT_EQ(want.size(), got.size());
  EXPECT_TRUE(want.attributes() == got.attributes());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(0, std::memcmp(want.positions[i].data(), got.positions[i].data(), 12))
        << "point " << i << ": " << want.positions[i].transpose() << " vs " << got.positions[i].transpose();
  }
  EXPECT_EQ(want.colors, got.colors);
  EXPECT_EQ(want.intensity, got.intensity);
  EXPECT_EQ(want.scan_index, got.scan_index);
  EXPECT_EQ(want.row, got.row);
  EXPECT_EQ(want.col, got.col);
  EXPECT_EQ(want.label, got.label);
  EXPECT_EQ(want.instance, got.instance);
  ASSERT_EQ(want.scans.size(), got.scans.size());
  for (std::size_t s = 0; s < want.scans.size(); ++s) {
    EXPECT_EQ(want.scans[s].rows, got.scans[s].rows);
    EXPECT_EQ(want.scans[s].cols, got.scans[s].cols);
    // A non-rigid registration's rigid part is recomputed (polar decomposition): equal to rounding.
    const bool same_pose =
        want.scans[s].registration
            ? (want.scans[s].T_world_scanner.matrix() - got.scans[s].T_world_scanner.matrix()).cwiseAbs().maxCoeff() < 1e-12
            : want.scans[s].T_world_scanner.matrix() == got.scans[s].T_world_scanner.matrix();
    EXPECT_TRUE(same_pose)
        << "scan " << s << "\n" << want.scans[s].T_world_scanner.matrix() << "\nvs\n"
        << got.scans[s].T_world_scanner.matrix();
    EXPECT_EQ(want.scans[s].registration.has_value(), got.scans[s].registration.has_value());
    EXPECT_EQ(want.scans[s].cell_to_point, got.scans[s].cell_to_point);
  }
}

}  // namespace twin::test
