// MeshPointDistance against brute force over every triangle (points and segments), the
// segment-triangle distance against dense sampling of the segment, and the winding number
// against analytic inside/outside cases.
#include "collision/mesh_point_distance.h"

#include <gtest/gtest.h>

#include <random>

#include "collision/segment_distance.h"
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

TEST(SegmentTriangleClosest, AgreesWithDenseSamplingOfTheSegment) {
  // Oracle: the segment sampled at 4001 points, each against the triangle; the exact answer is at
  // most that, and at least it minus the gap between samples.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int crossing = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d a(u(rng), u(rng), 0.2 * u(rng)), b(u(rng), u(rng), 0.2 * u(rng)), c(u(rng), u(rng), 0.2 * u(rng));
    const Eigen::Vector3d p0(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p1 = k % 5 == 0 ? p0 : Eigen::Vector3d(p0 + 0.6 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const SegmentClosest s = segmentTriangleClosest(p0, p1, a, b, c);
    const int n = 4000;
    double sampled = 1e300;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d x = p0 + (p1 - p0) * (double(i) / n);
      sampled = std::min(sampled, (closestPointOnTriangle(x, a, b, c) - x).norm());
    }
    EXPECT_LE(s.distance, sampled + 1e-12);
    EXPECT_GE(s.distance, sampled - (p1 - p0).norm() / n - 1e-12);
    EXPECT_NEAR((s.on_first - s.on_second).norm(), s.distance, 1e-12);
    // The witnesses lie on their shapes.
    EXPECT_NEAR((closestPointOnSegment(s.on_first, p0, p1) - s.on_first).norm(), 0.0, 1e-12);
    EXPECT_NEAR((closestPointOnTriangle(s.on_second, a, b, c) - s.on_second).norm(), 0.0, 1e-12);
    if (s.distance == 0.0) ++crossing;
  }
  EXPECT_GT(crossing, 10);  // segments through the triangle are among the cases
}

TEST(MeshPointDistance, ClosestToSegmentAgreesWithBruteForce) {
  const Mesh mesh = testMesh();
  const MeshPointDistance d(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector3d p0(u(rng), u(rng), 0.7 * u(rng));
    const Eigen::Vector3d p1 = p0 + 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    double best = 1e300;
    for (const auto& tri : mesh.triangles) {
      best = std::min(best, segmentTriangleClosest(p0, p1, mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
                                                   mesh.vertices[std::size_t(tri[2])]).distance);
    }
    const MeshSegmentHit hit = d.closestToSegment(p0, p1);
    ASSERT_GE(hit.triangle, 0);
    EXPECT_NEAR(hit.distance, best, 1e-12) << p0.transpose() << " - " << p1.transpose();
    EXPECT_NEAR((hit.on_mesh - hit.on_segment).norm(), hit.distance, 1e-12);
    if (best > 0.0) {
      const MeshSegmentHit none = d.closestToSegment(p0, p1, 0.5 * best);
      EXPECT_EQ(none.triangle, -1);
    }
    EXPECT_NEAR(d.closestToSegment(p0, p1, best * 1.01 + 1e-9).distance, best, 1e-12);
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

TEST(MeshPointDistance, InsideAgreesWithTheWindingNumber) {
  // Closed primitives, apart and overlapping (winding number 2 where two overlap): the ray
  // crossings must give the winding number's answer at every point off the surface.
  const Mesh mesh = testMesh();
  const MeshPointDistance d(mesh);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0, checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d p(0.8 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    if (d.closest(p).distance < 1e-6) continue;
    const double w = d.windingNumber(p);
    ++checked;
    EXPECT_EQ(d.inside(p), w > 0.5) << p.transpose() << " winding " << w;
    // Along any one ray the count is the winding number itself.
    EXPECT_EQ(d.rayCrossings(p, Eigen::Vector3d(0.3, -0.4, 0.866).normalized()), int(std::lround(w))) << p.transpose();
    inside += w > 0.5 ? 1 : 0;
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(checked - inside, 1000);
  // An open mesh (the sphere without a cap): the rays disagree for some points and the winding
  // number decides; the answer is still the winding number's wherever that is clear.
  Mesh open = makeSphere(0.2, 48, 24);
  open.triangles.resize(open.triangles.size() - 48);
  const MeshPointDistance o(open);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d p(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    const double w = o.windingNumber(p);
    if (std::abs(w - 0.5) < 0.45) continue;  // near the hole: either answer
    EXPECT_EQ(o.inside(p), w > 0.5) << p.transpose() << " winding " << w;
  }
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
