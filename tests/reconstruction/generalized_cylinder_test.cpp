// The generalized-cylinder sweep: closed and consistently oriented (mesh_topology.h), free of
// self-intersection even where the centerline bends tighter than the tube (checked with CGAL's
// Polygon_mesh_processing::does_self_intersect, an independent oracle), volume close to the
// analytic pi r^2 L, and ring vertex counts growing with the radius.
#include "reconstruction/generalized_cylinder.h"

// twin_reconstruction (and its tests) link no GMP: CGAL's exact fallback then uses Boost.Multiprecision
// (header-only). Without this, CGAL detects <gmp.h> and needs -lgmp at link time.
#ifndef CGAL_DISABLE_GMP
#define CGAL_DISABLE_GMP 1
#endif
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "twin/core/mesh_topology.h"

namespace twin {
namespace {

bool selfIntersects(const Mesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Surface_mesh<K::Point_3> sm;
  std::vector<CGAL::Surface_mesh<K::Point_3>::Vertex_index> v;
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) {
    if (sm.add_face(v[std::size_t(t[0])], v[std::size_t(t[1])], v[std::size_t(t[2])]) ==
        CGAL::Surface_mesh<K::Point_3>::null_face()) {
      ADD_FAILURE() << "non-manifold face";
    }
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

std::vector<Eigen::Vector3d> arc(double R, double degrees, double step) {
  std::vector<Eigen::Vector3d> c;
  const double span = degrees * M_PI / 180.0;
  const int n = int(std::ceil(R * span / step));
  for (int i = 0; i <= n; ++i) {
    const double a = span * i / n;
    c.emplace_back(R * std::sin(a), R * (1.0 - std::cos(a)), 0.0);
  }
  return c;
}

TEST(GeneralizedCylinder, StraightTubeIsClosedWithTheAnalyticVolume) {
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i <= 100; ++i) c.emplace_back(0.01 * i, 0.0, 0.0);
  const GeneralizedCylinder g = sweepGeneralizedCylinder(c, std::vector<double>(c.size(), 0.025));
  EXPECT_TRUE(analyzeTopology(g.mesh).watertight());
  const double polygon = 0.5 * g.segments * 0.025 * 0.025 * std::sin(2.0 * M_PI / g.segments);
  EXPECT_NEAR(g.mesh.signedVolume(), polygon * 1.0, 1e-9);
  EXPECT_FALSE(selfIntersects(g.mesh));
  EXPECT_EQ(g.merged, 0u);
  EXPECT_EQ(g.capped, 0u);
}

TEST(GeneralizedCylinder, NoisyTightBendDoesNotFoldOverItself) {
  // A 4 cm bend radius for a 3 cm tube, sampled every 5 mm with 1 mm wiggles: the raw rings
  // would cross on the inner wall.
  auto c = arc(0.04, 150.0, 0.005);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.001);
  for (std::size_t i = 1; i + 1 < c.size(); ++i) c[i] += Eigen::Vector3d(g(rng), g(rng), g(rng));
  const GeneralizedCylinder tube = sweepGeneralizedCylinder(c, std::vector<double>(c.size(), 0.03));
  EXPECT_TRUE(analyzeTopology(tube.mesh).watertight());
  EXPECT_FALSE(selfIntersects(tube.mesh));
  EXPECT_GT(tube.merged + tube.capped, 0u);
}

TEST(GeneralizedCylinder, VaryingRadiusOnASag) {
  std::vector<Eigen::Vector3d> c;
  std::vector<double> r;
  for (int i = 0; i <= 120; ++i) {
    const double x = -0.6 + 0.01 * i;
    c.emplace_back(x, 0.0, 0.5 * (std::cosh(x / 0.5) - 1.0));
    r.push_back(0.02 + 0.005 * std::sin(5.0 * x));
  }
  const GeneralizedCylinder tube = sweepGeneralizedCylinder(c, r);
  EXPECT_TRUE(analyzeTopology(tube.mesh).watertight());
  EXPECT_FALSE(selfIntersects(tube.mesh));
  EXPECT_GT(tube.mesh.signedVolume(), 0.0);
  // Every vertex lies on its ring: distance to the centerline polyline <= the largest radius.
  for (const auto& v : tube.mesh.vertices) {
    double best = 1e9;
    for (const auto& p : c) best = std::min(best, (v - p).norm());
    EXPECT_LT(best, 0.0251 + 0.005);
  }
}

TEST(GeneralizedCylinder, RingVertexCountFollowsRadiusAndCurvature) {
  EXPECT_LT(ringSegments(0.01, 0.0), ringSegments(0.05, 0.0));
  EXPECT_LE(ringSegments(0.03, 0.0), ringSegments(0.03, 20.0));
  EXPECT_EQ(ringSegments(0.0001, 0.0), GeneralizedCylinderParams{}.min_segments);
  EXPECT_EQ(ringSegments(10.0, 0.0), GeneralizedCylinderParams{}.max_segments);
  // The sagitta bound itself: r (1 - cos(pi / n)) <= 0.5 mm.
  const int n = ringSegments(0.03, 0.0);
  EXPECT_LE(0.03 * (1.0 - std::cos(M_PI / n)), 0.0005 + 1e-12);
}

TEST(GeneralizedCylinder, BadInputThrows) {
  const std::vector<Eigen::Vector3d> c = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  EXPECT_THROW(sweepGeneralizedCylinder(c, {0.01}), std::invalid_argument);
  EXPECT_THROW(sweepGeneralizedCylinder(c, {0.01, 0.0}), std::invalid_argument);
  EXPECT_THROW(sweepGeneralizedCylinder({c[0], c[0]}, {0.01, 0.01}), std::invalid_argument);
}

}  // namespace
}  // namespace twin
