// Colored ICP against plain point-to-plane ICP on a flat textured board: the geometry of a plane
// fixes only its height and tilt, so point-to-plane ICP started 2 cm and 5 deg off stays off in the
// plane (it "slides"), while the colour term pulls the texture into register. Clouds are sampled
// independently (different jitter and noise), as two scans of one board are.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reconstruction/colored_icp.h"
#include "reconstruction/point_to_plane_icp.h"

namespace twin {
namespace {

// A printed pattern of blobs and stripes, 4-12 cm across (what 4, 2, 1 cm voxels still see).
double texture(double x, double y) {
  double v = 0.55 + 0.2 * std::sin(2 * M_PI * x / 0.13 + 0.7) * std::cos(2 * M_PI * y / 0.17 - 0.3);
  const double blobs[4][3] = {{0.05, 0.08, 0.03}, {-0.11, -0.04, 0.04}, {0.12, -0.12, 0.025}, {-0.06, 0.13, 0.035}};
  for (const auto& b : blobs) v -= 0.3 * std::exp(-((x - b[0]) * (x - b[0]) + (y - b[1]) * (y - b[1])) / (b[2] * b[2]));
  return std::clamp(v, 0.0, 1.0);
}

// The board z = 0 over [-0.2, 0.2]^2, on a jittered 2.5 mm grid, depth noise 0.5 mm, colour noise
// 2 levels; positions mapped by T.
PointCloud board(std::uint64_t seed, const Eigen::Isometry3d& T) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.00125, 0.00125);
  std::normal_distribution<double> depth(0.0, 0.0005), color(0.0, 2.0);
  PointCloud c;
  PointAttributes a;
  a.colors = true;
  const double step = 0.0025;
  for (double x = -0.2; x <= 0.2; x += step) {
    for (double y = -0.2; y <= 0.2; y += step) {
      const Eigen::Vector3d p(x + jitter(rng), y + jitter(rng), depth(rng));
      const double v = texture(p.x(), p.y()) * 255.0;
      c.positions.push_back((T * p).cast<float>());
      Rgb8 rgb;
      for (int k = 0; k < 3; ++k) rgb[std::size_t(k)] = std::uint8_t(std::clamp(std::lround(v + color(rng)), 0L, 255L));
      c.colors.push_back(rgb);
    }
  }
  return c;
}

struct PoseError {
  double translation_mm, rotation_deg;
};
PoseError errorOf(const Eigen::Isometry3d& found, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d e = truth.inverse() * found;
  return {e.translation().norm() * 1e3, Eigen::AngleAxisd(e.linear()).angle() * 180.0 / M_PI};
}

TEST(ColoredIcp, ConvergesOnAFlatTexturedBoardWherePointToPlaneSlides) {
  // The source scan stands 2 cm and 5 deg off (mostly in the board's plane).
  const Eigen::Isometry3d offset = Eigen::Translation3d(0.014, -0.013, 0.004) *
                                   Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(0.08, -0.05, 1.0).normalized());
  ASSERT_NEAR(offset.translation().norm(), 0.0195, 0.001);
  const PointCloud target = board(1, Eigen::Isometry3d::Identity());
  const PointCloud source = board(2, offset.inverse());  // T_target_source = offset

  const RegistrationResult colored = coloredIcp(source, target);
  const RegistrationResult plane = pointToPlaneIcp(source, target);
  const PoseError ec = errorOf(colored.T_target_source, offset);
  const PoseError ep = errorOf(plane.T_target_source, offset);
  // Colored ICP lands on the truth...
  EXPECT_LT(ec.translation_mm, 1.0);
  EXPECT_LT(ec.rotation_deg, 0.1);
  // ... point-to-plane ICP fixes height and tilt, and its residual looks as good, but nothing holds
  // it in the plane: it ends centimetres off.
  EXPECT_GT(ep.translation_mm, 10.0);
  const Eigen::Isometry3d e = offset.inverse() * plane.T_target_source;
  EXPECT_LT(std::abs(e.translation().z()) * 1e3, 1.0);
  EXPECT_LT(Eigen::Vector3d(e.linear().col(2)).cross(Eigen::Vector3d::UnitZ()).norm(), 0.002);  // no tilt left
  EXPECT_LT(plane.scales.back().inlier_rmse_m, 0.001);
  ASSERT_EQ(colored.scales.size(), 3u);
  EXPECT_GT(colored.scales.back().fitness, 0.8);
  EXPECT_LT(colored.scales.back().color_rmse, 0.05);
  std::printf("colored ICP: %.3f mm %.4f deg, %d iterations, %.2f s; point-to-plane: %.3f mm %.4f deg, %d iterations, %.2f s\n",
              ec.translation_mm, ec.rotation_deg, colored.iterations, colored.seconds, ep.translation_mm, ep.rotation_deg,
              plane.iterations, plane.seconds);
}

TEST(ColoredIcp, BothVariantsAgreeWhereGeometryConstrainsEverything) {
  // A corner of three textured planes: the geometry alone fixes all six degrees of freedom.
  auto corner = [](std::uint64_t seed, const Eigen::Isometry3d& T) {
    PointCloud c = board(seed, Eigen::Isometry3d::Identity());
    PointCloud out;
    for (int face = 0; face < 3; ++face) {
      for (std::size_t i = 0; i < c.size(); i += 2) {
        Eigen::Vector3d p = c.positions[i].cast<double>() + Eigen::Vector3d(0.2, 0.2, 0);
        if (face == 1) p = Eigen::Vector3d(p.z(), p.x(), p.y());
        if (face == 2) p = Eigen::Vector3d(p.y(), p.z(), p.x());
        out.positions.push_back((T * p).cast<float>());
        out.colors.push_back(c.colors[i]);
      }
    }
    return out;
  };
  const Eigen::Isometry3d offset =
      Eigen::Translation3d(0.006, -0.004, 0.005) * Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized());
  const PointCloud target = corner(3, Eigen::Isometry3d::Identity());
  const PointCloud source = corner(4, offset.inverse());
  const PoseError ec = errorOf(coloredIcp(source, target).T_target_source, offset);
  const PoseError ep = errorOf(pointToPlaneIcp(source, target).T_target_source, offset);
  EXPECT_LT(ec.translation_mm, 1.0);
  EXPECT_LT(ep.translation_mm, 1.0);
  EXPECT_LT(ec.rotation_deg, 0.1);
  EXPECT_LT(ep.rotation_deg, 0.1);
}

TEST(ColoredIcp, SameInputSameBits) {
  const Eigen::Isometry3d offset = Eigen::Translation3d(0.01, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  const PointCloud target = board(5, Eigen::Isometry3d::Identity());
  const PointCloud source = board(6, offset.inverse());
  const RegistrationResult a = coloredIcp(source, target), b = coloredIcp(source, target);
  EXPECT_EQ(a.T_target_source.matrix(), b.T_target_source.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(ColoredIcp, RefusesCloudsWithoutColour) {
  PointCloud a;
  a.positions = {Eigen::Vector3f::Zero()};
  EXPECT_THROW(coloredIcp(a, a), std::invalid_argument);
}

}  // namespace
}  // namespace twin
