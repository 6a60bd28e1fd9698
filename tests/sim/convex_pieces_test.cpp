// Convex decomposition: exact cases (a box is one piece, disjoint parts are separate pieces), a
// concave L-shaped solid whose pieces must cover it (every vertex and random interior points
// inside some hull) without much excess volume, and the real robot link meshes.
#include "sim/convex_pieces.h"
#include "sim/harness_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "test_paths.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {
namespace {

// Inside (or within tol of) a closed convex mesh with outward faces. Zero-area triangles (hull
// vertices that are collinear on an edge) have no plane and are skipped.
bool insideHull(const Mesh& hull, const Eigen::Vector3d& p, double tol) {
  const double scale = hull.bounds().sizes().squaredNorm();
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    if (n.norm() < 1e-12 * scale) continue;
    if (n.normalized().dot(p - a) > tol) return false;
  }
  return true;
}

bool covered(const ConvexPiecesResult& r, const Eigen::Vector3d& p, double tol) {
  for (const ConvexPiece& piece : r.pieces)
    if (insideHull(piece.hull, p, tol)) return true;
  return false;
}

TEST(ConvexPieces, BoxIsOnePiece) {
  const Mesh box = makeBox(Eigen::Vector3d(0.3, 0.1, 0.05)).transformed(
      Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()));
  const ConvexPiecesResult r = convexPieces(box);
  // Bullet's hull rounds to 1/10216 of the extent per axis (see convexHullMesh).
  const double tol = 2e-4 * box.bounds().sizes().maxCoeff();
  ASSERT_EQ(r.pieces.size(), 1u);
  EXPECT_NEAR(r.pieces[0].hull.signedVolume(), 0.3 * 0.1 * 0.05, 1e-3 * 0.0015);
  EXPECT_NEAR(r.hull_volume_sum, 0.3 * 0.1 * 0.05, 1e-3 * 0.0015);
  for (const auto& v : box.vertices) EXPECT_TRUE(insideHull(r.pieces[0].hull, v, tol));
}

TEST(ConvexPieces, SeparatePartsAreSeparatePieces) {
  Mesh two = makeBox(Eigen::Vector3d(0.1, 0.1, 0.1));
  two.append(makeCylinder(0.05, 0.2, 24).transformed(Eigen::Isometry3d(Eigen::Translation3d(0.5, 0, 0))));
  const ConvexPiecesResult r = convexPieces(two);
  ASSERT_EQ(r.pieces.size(), 2u);
  EXPECT_NEAR(r.hull_volume_sum, two.signedVolume(), 1e-3 * two.signedVolume());
}

TEST(ConvexPieces, ConcaveLShapeIsCoveredTightly) {
  // An L of two 0.4 x 0.1 arms, 0.1 thick: 0.007 m^3; its hull has 0.0045 m^3 more.
  const Profile2d L = {{0, 0}, {0.4, 0}, {0.4, 0.1}, {0.1, 0.1}, {0.1, 0.4}, {0, 0.4}};
  const Mesh solid = extrudeProfile(L, 0.1);
  ASSERT_NEAR(solid.signedVolume(), 0.007, 1e-12);
  const ConvexPiecesResult r = convexPieces(solid);
  EXPECT_GE(r.pieces.size(), 2u);
  EXPECT_LE(r.hull_volume_sum, 0.007 * 1.1);
  EXPECT_GE(r.hull_volume_sum, 0.007 * (1 - 1e-3));
  const double tol = 2e-4 * 0.4;
  for (const auto& v : solid.vertices) EXPECT_TRUE(covered(r, v, tol));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tested = 0;
  while (tested < 2000) {
    const Eigen::Vector3d p(0.4 * u(rng), 0.4 * u(rng), 0.1 * u(rng));
    if (p.x() > 0.1 && p.y() > 0.1) continue;  // outside the L
    ++tested;
    ASSERT_TRUE(covered(r, p, tol)) << p.transpose();
  }
}

void checkLinkMeshes(const std::filesystem::path& folder, int expected_files) {
  ASSERT_TRUE(std::filesystem::is_directory(folder)) << folder;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".stl") continue;
    ++files;
    const Mesh mesh = importMesh(entry.path()).mesh;
    const ConvexPiecesResult r = convexPieces(mesh);
    SCOPED_TRACE(entry.path().string());
    EXPECT_GE(r.pieces.size(), 1u);
    // Bullet's hull rounds to a grid of 10216 steps per axis (see convexHullMesh).
    const double tol = 2e-4 * mesh.bounds().sizes().maxCoeff();
    for (const auto& v : mesh.vertices) ASSERT_TRUE(covered(r, v, tol)) << v.transpose();
    // Pieces hug the solid: at most 1.6 times its volume (a ring clamp's pieces bridge some hole).
    EXPECT_LE(r.hull_volume_sum, 1.6 * mesh.signedVolume());
    // Same input, same pieces.
    const ConvexPiecesResult again = convexPieces(mesh);
    ASSERT_EQ(again.pieces.size(), r.pieces.size());
    for (std::size_t i = 0; i < r.pieces.size(); ++i) {
      EXPECT_EQ(again.pieces[i].hull.vertices, r.pieces[i].hull.vertices);
    }
  }
  EXPECT_EQ(files, expected_files);
}

TEST(ConvexPieces, SharedRobotLinksAreCovered) {
  checkLinkMeshes(test::sharedAssets() / "robots" / "kuka_kr16_2" / "meshes" / "collision", 7);
}

TEST(ConvexPieces, DemoRobotLinksAndClampsAreCovered) {
  checkLinkMeshes(test::sourceDir() / "assets" / "robots" / "ht_r6" / "meshes" / "collision", 8);
  checkLinkMeshes(test::sourceDir() / "assets" / "clamps", 2);
}

// A harness as an obstacle to later ropes (harness_geometry.h): its capsules decompose into
// themselves, and together they hold every point within the tube's radius of its centerline and
// none much beyond it (the oracle: the distance to the polyline).
TEST(ConvexPieces, HarnessObstacleIsItsTubeInConvexPieces) {
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k <= 60; ++k) {  // a bent route, half a metre, 90 degrees around
    const double a = 0.5 * M_PI * k / 60.0;
    path.emplace_back(0.3 * std::sin(a), 0.3 * (1 - std::cos(a)), 0.05 * a);
  }
  const std::vector<double> radii(path.size(), 0.02);
  const Mesh tube = tubeObstacle(path, radii, 0.03);
  const ConvexPiecesResult r = convexPieces(tube);
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  EXPECT_EQ(r.pieces.size(), std::size_t(std::ceil(length / 0.03)));
  auto toPath = [&](const Eigen::Vector3d& p) {
    double best = 1e9;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector3d d = path[i] - path[i - 1];
      const double t = std::clamp((p - path[i - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (path[i - 1] + t * d - p).norm());
    }
    return best;
  };
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.05, 0.35);
  int inside = 0, outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng) * 0.4);
    const double d = toPath(p);
    bool in = false;
    for (const ConvexPiece& piece : r.pieces) in = in || insideHull(piece.hull, p, 1e-9);
    if (d < 0.9 * 0.02) {
      EXPECT_TRUE(in) << p.transpose();
      ++inside;
    } else if (d > 1.05 * 0.02) {
      EXPECT_FALSE(in) << p.transpose() << " at " << d;
      ++outside;
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 1000);
}

TEST(ConvexPieces, BadMeshThrows) {
  EXPECT_THROW(convexPieces(Mesh{}), std::invalid_argument);
  Mesh bad = makeBox(Eigen::Vector3d(1, 1, 1));
  bad.triangles[0][1] = 99;
  EXPECT_THROW(convexPieces(bad), std::invalid_argument);
}

}  // namespace
}  // namespace twin::sim
