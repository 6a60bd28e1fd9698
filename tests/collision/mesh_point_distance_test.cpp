// MeshPointDistance against brute force over every triangle, and its winding number against
// analytic inside/outside cases.
#include "collision/mesh_point_distance.h"

#include <gtest/gtest.h>

#include <random>

#include "twin/core/closest_point.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

// A mesh with the triangles of several primitives, apart and overlapping, so that the hierarchy
// has many levels and boxes that overlap.
Mesh testMesh() {
  Mesh m;
  auto add = [&m](const Mesh& part, const Eigen::Vector3d& at) {
    const auto offset = int(m.vertices.size());
    for (const auto& v : part.vertices) m.vertices.push_back(v + at);
    for (const auto& t : part.triangles) m.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  };
  add(makeSphere(0.2, 48, 24), {0, 0, 0});
  add(makeCylinder(0.05, 0.8, 40), {0.15, 0, 0.2});
  add(makeBox({0.3, 0.1, 0.05}), {-0.4, 0.3, 0.1});
  add(makeCapsule(0.03, 0.5, 24, 6), {0.6, -0.2, -0.1});
  return m;
}

TEST(MeshPointDistance, ClosestAgreesWithBruteForce) {
  const Mesh mesh = testMesh();
  const MeshPointDistance d(mesh);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.7 * u(rng));
    double best = 1e300;
    int best_t = -1;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      const double dist = (closestPointOnTriangle(p, mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
                                                  mesh.vertices[std::size_t(tri[2])]) - p).norm();
      if (dist < best) {
        best = dist;
        best_t = int(t);
      }
    }
    const MeshPointHit hit = d.closest(p);
    ASSERT_GE(hit.triangle, 0);
    EXPECT_NEAR(hit.distance, best, 1e-12) << "point " << p.transpose();
    EXPECT_NEAR((hit.point - p).norm(), hit.distance, 1e-12);
    // The same triangle unless another one is as near.
    if (hit.triangle != best_t) {
      const auto& tri = mesh.triangles[std::size_t(hit.triangle)];
      EXPECT_NEAR((closestPointOnTriangle(p, mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
                                          mesh.vertices[std::size_t(tri[2])]) - p).norm(), best, 1e-12);
    }
    // An upper bound below the distance finds nothing; one above it finds the same point.
    const MeshPointHit none = d.closest(p, 0.5 * best);
    EXPECT_EQ(none.triangle, -1);
    EXPECT_DOUBLE_EQ(none.distance, 0.5 * best);
    EXPECT_NEAR(d.closest(p, best * 1.01 + 1e-9).distance, best, 1e-12);
  }
}

TEST(MeshPointDistance, WindingNumberTellsInsideFromOutside) {
  const MeshPointDistance sphere(makeSphere(0.2, 48, 24));
  EXPECT_NEAR(sphere.windingNumber({0, 0, 0}), 1.0, 1e-9);
  EXPECT_NEAR(sphere.windingNumber({0.1, 0.05, -0.1}), 1.0, 1e-9);
  EXPECT_NEAR(sphere.windingNumber({0.3, 0, 0}), 0.0, 1e-9);
  EXPECT_NEAR(sphere.windingNumber({0, 0, -2}), 0.0, 1e-9);
  const MeshPointDistance box(makeBox({0.4, 0.2, 0.1}));
  EXPECT_NEAR(box.windingNumber({0.19, 0.09, 0.04}), 1.0, 1e-9);
  EXPECT_NEAR(box.windingNumber({0.21, 0.0, 0.0}), 0.0, 1e-9);
}

TEST(MeshPointDistance, EmptyMeshFindsNothing) {
  const MeshPointDistance d{Mesh{}};
  EXPECT_TRUE(d.empty());
  const MeshPointHit hit = d.closest({1, 2, 3}, 4.0);
  EXPECT_EQ(hit.triangle, -1);
  EXPECT_DOUBLE_EQ(hit.distance, 4.0);
}

}  // namespace
}  // namespace twin
