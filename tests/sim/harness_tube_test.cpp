// The synthetic harness tube (sim/harness_geometry.h) against brute force: the mean distance of a
// polygon's perimeter from its centre by dense sampling, and a smooth straight tube whose cross
// section, cut by a plane between two rings, has the nominal mean radius (not the 0.8 % less of a
// 20-gon with its corners on the circle).
#include "sim/harness_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace twin::sim {
namespace {

TEST(HarnessTube, PolygonMeanRadiusMatchesDenseSamplingOfThePerimeter) {
  for (const int n : {3, 4, 7, 20, 64}) {
    double sum = 0.0;
    const int per_side = 20000;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d a(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n));
      const Eigen::Vector2d b(std::cos(2 * M_PI * (k + 1) / n), std::sin(2 * M_PI * (k + 1) / n));
      for (int i = 0; i < per_side; ++i) sum += (a + (b - a) * ((i + 0.5) / per_side)).norm();
    }
    EXPECT_NEAR(polygonMeanRadius(n), sum / (n * per_side), 1e-8) << n << " sides";
  }
  EXPECT_NEAR(polygonMeanRadius(20), 0.99180, 1e-5);
  EXPECT_THROW(polygonMeanRadius(2), std::invalid_argument);
}

TEST(HarnessTube, SmoothTubeCrossSectionHasTheNominalMeanRadius) {
  const double radius = 0.025;
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i <= 10; ++i) path.push_back(Eigen::Vector3d(0.01 * i, 0, 0));
  const Mesh tube = irregularTube(path, std::vector<double>(path.size(), radius), 0.0, 1, 20);
  // The section of the side wall by the plane x = 0.045 (between rings), sampled along each cut.
  double sum = 0.0, length = 0.0;
  for (const auto& t : tube.triangles) {
    std::vector<Eigen::Vector3d> cut;
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& p = tube.vertices[std::size_t(t[std::size_t(e)])];
      const Eigen::Vector3d& q = tube.vertices[std::size_t(t[std::size_t((e + 1) % 3)])];
      const double dp = p.x() - 0.045, dq = q.x() - 0.045;
      if ((dp < 0) != (dq < 0)) cut.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    if (cut.size() != 2) continue;
    const double l = (cut[1] - cut[0]).norm();
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector3d s = cut[0] + (cut[1] - cut[0]) * ((i + 0.5) / 1000);
      sum += Eigen::Vector2d(s.y(), s.z()).norm() * l / 1000;
    }
    length += l;
  }
  ASSERT_GT(length, 0.1);  // the whole perimeter, about 2 pi r
  EXPECT_NEAR(sum / length, radius, 1e-7);
}

}  // namespace
}  // namespace twin::sim
