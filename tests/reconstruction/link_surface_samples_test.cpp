// Link surface samples: area weighting against analytic face areas, samples on the mesh (brute
// force closest point), outward normals, determinism, caps, the front-facing visibility test.
#include "reconstruction/link_surface_samples.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_paths.h"
#include "twin/core/closest_point.h"
#include "twin/core/kinematics.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

RobotModel loadUr10() {
  const auto urdf = test::sharedAssets() / "robots" / "ur10" / "ur10.urdf";
  EXPECT_TRUE(std::filesystem::exists(urdf)) << urdf;
  return loadRobotModel(urdf);
}

TEST(LinkSurfaceSamples, FacesOfABoxGetSamplesInProportionToTheirArea) {
  const Eigen::Vector3d size(0.1, 0.2, 0.4);
  const Mesh box = makeBox(size);
  const LinkSamples s = sampleMeshSurface(box, 200000, 3);
  ASSERT_EQ(s.size(), 200000u);
  EXPECT_NEAR(s.area_m2, 2 * (0.1 * 0.2 + 0.1 * 0.4 + 0.2 * 0.4), 1e-12);
  // Count per face by the normal's axis; each axis pair of faces has area 2 * product of the
  // other two sizes.
  double counts[3] = {0, 0, 0};
  for (std::size_t i = 0; i < s.size(); ++i) {
    int axis = 0;
    s.normals[i].cwiseAbs().maxCoeff(&axis);
    counts[axis] += 1;
    // On the face the normal names, and outward.
    EXPECT_NEAR(std::abs(s.points[i][axis]), size[axis] / 2, 1e-12);
    EXPECT_GT(s.points[i][axis] * s.normals[i][axis], 0.0);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double area = 2 * size[(axis + 1) % 3] * size[(axis + 2) % 3];
    EXPECT_NEAR(counts[axis] / double(s.size()), area / s.area_m2, 0.05 * area / s.area_m2)
        << "axis " << axis;
  }
}

TEST(LinkSurfaceSamples, RealRobotSamplesLieOnTheMeshCountFollowsAreaDeterministic) {
  const RobotModel robot = loadUr10();
  LinkSurfaceSampleParams params;
  params.spacing_m = 0.01;
  params.seed = 11;
  const LinkSurfaceSamples a = sampleLinkSurfaces(robot, params);
  const LinkSurfaceSamples b = sampleLinkSurfaces(robot, params);
  ASSERT_EQ(a.links.size(), robot.links.size());
  std::size_t sampled_links = 0;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const Mesh& mesh = linkSurfaceMesh(robot, l);
    const LinkSamples& s = a.links[l];
    if (mesh.empty()) {
      EXPECT_EQ(s.size(), 0u);
      continue;
    }
    ++sampled_links;
    const double expected = mesh.area() / (params.spacing_m * params.spacing_m);
    EXPECT_NEAR(double(s.size()), expected, 0.05 * expected + 1.0) << robot.links[l].name;
    // Same seed, same samples, bit for bit.
    EXPECT_EQ(s.points, b.links[l].points);
    EXPECT_EQ(s.normals, b.links[l].normals);
    // Every 7th sample against brute force over the whole mesh.
    for (std::size_t i = 0; i < s.size(); i += 7) {
      const MeshClosestPoint c = closestPointOnMesh(s.points[i], mesh);
      ASSERT_LT(c.distance, 1e-9) << robot.links[l].name << " sample " << i;
      EXPECT_NEAR(s.normals[i].norm(), 1.0, 1e-12);
      // The normal is that of the triangle the sample was drawn on.
      const Eigen::Vector3i& t = mesh.triangles[std::size_t(s.triangle[i])];
      const Eigen::Vector3d n =
          (mesh.vertices[std::size_t(t[1])] - mesh.vertices[std::size_t(t[0])])
              .cross(mesh.vertices[std::size_t(t[2])] - mesh.vertices[std::size_t(t[0])])
              .normalized();
      EXPECT_LT((n - s.normals[i]).norm(), 1e-9);
    }
  }
  EXPECT_GE(sampled_links, 6u);
  // Area weighting within a real link: samples on the first half of the triangles vs their area.
  const std::size_t l = 2;  // upper arm: many triangles of mixed sizes
  const Mesh& mesh = linkSurfaceMesh(robot, l);
  ASSERT_GT(mesh.triangles.size(), 100u);
  const LinkSamples dense = sampleMeshSurface(mesh, 200000, 5);
  const std::size_t half = mesh.triangles.size() / 2;
  Mesh first_half;
  first_half.vertices = mesh.vertices;
  first_half.triangles.assign(mesh.triangles.begin(), mesh.triangles.begin() + long(half));
  double in_half = 0;
  for (std::int32_t t : dense.triangle) in_half += std::size_t(t) < half ? 1 : 0;
  const double share = first_half.area() / mesh.area();
  EXPECT_NEAR(in_half / double(dense.size()), share, 0.05 * std::min(share, 1 - share));
  // Another seed draws other samples.
  params.seed = 12;
  const LinkSurfaceSamples c = sampleLinkSurfaces(robot, params);
  EXPECT_NE(c.links[l].points, a.links[l].points);
}

TEST(LinkSurfaceSamples, CollisionOnlyLinksOfARobotWithVisualsHaveNoSurface) {
  // The Panda's *_sc links carry only collision capsules (planning envelopes around the real links);
  // every other link with geometry has a visual mesh, which is the surface.
  const auto urdf = test::sharedAssets() / "robots" / "franka_panda" / "franka_panda.urdf";
  ASSERT_TRUE(std::filesystem::exists(urdf)) << urdf;
  const RobotModel panda = loadRobotModel(urdf);
  std::size_t envelopes = 0, visuals = 0;
  const LinkSurfaceSamples samples = sampleLinkSurfaces(panda, LinkSurfaceSampleParams{0.02, 500, 3});
  for (std::size_t l = 0; l < panda.links.size(); ++l) {
    const Link& link = panda.links[l];
    const Mesh& surface = linkSurfaceMesh(panda, l);
    if (link.visual.mesh.empty()) {
      EXPECT_TRUE(surface.empty()) << link.name;
      EXPECT_EQ(samples.links[l].size(), 0u) << link.name;
      if (!link.collision.mesh.empty()) ++envelopes;
    } else {
      EXPECT_EQ(&surface, &link.visual.mesh) << link.name;
      EXPECT_GT(samples.links[l].size(), 0u) << link.name;
      ++visuals;
    }
  }
  EXPECT_GE(envelopes, 7u);
  EXPECT_GE(visuals, 7u);
  // A robot with no visual geometry at all is taken from its collision meshes.
  RobotModel bare = panda;
  for (Link& link : bare.links) link.visual.mesh = Mesh();
  for (std::size_t l = 0; l < bare.links.size(); ++l)
    EXPECT_EQ(&linkSurfaceMesh(bare, l), &bare.links[l].collision.mesh) << bare.links[l].name;
}

TEST(LinkSurfaceSamples, CapLimitsTheCount) {
  const RobotModel robot = loadUr10();
  LinkSurfaceSampleParams params;
  params.max_samples_per_link = 500;
  const LinkSurfaceSamples s = sampleLinkSurfaces(robot, params);
  bool some_capped = false;
  for (const LinkSamples& l : s.links) {
    EXPECT_LE(l.size(), 500u);
    some_capped |= l.capped;
    if (l.capped) {
      EXPECT_EQ(l.size(), 500u);
    }
  }
  EXPECT_TRUE(some_capped);  // 5 mm on a UR10 upper arm is thousands of samples
}

TEST(LinkSurfaceSamples, FrontFacingAgainstOneStation) {
  // A box link moved to x = 2: a station at the origin faces only the -x face. A side face, say
  // y = +0.1 with n = +y, has n . (station - p) = -0.1 < 0: culled.
  RobotModel robot;
  robot.links.resize(1);
  robot.links[0].visual.mesh = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  robot.root_link = 0;
  const LinkSurfaceSamples s = sampleLinkSurfaces(robot, {});
  ASSERT_GT(s.links[0].size(), 1000u);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);
  const std::vector<Eigen::Vector3d> station = {Eigen::Vector3d::Zero()};
  const auto vis = frontFacingSamples(s, {T}, station);
  ASSERT_EQ(vis[0].size(), s.links[0].size());
  std::size_t visible = 0;
  for (std::size_t i = 0; i < vis[0].size(); ++i) {
    const Eigen::Vector3d p = T * s.links[0].points[i];
    const Eigen::Vector3d& n = s.links[0].normals[i];
    EXPECT_EQ(vis[0][i], n.dot(station[0] - p) > 0.0 ? 1 : 0);
    if (n.x() < -0.5) {
      EXPECT_EQ(vis[0][i], 1);  // the face towards the station
    }
    if (n.x() > 0.5) {
      EXPECT_EQ(vis[0][i], 0);  // the far face
    }
    visible += vis[0][i];
  }
  // The -x face is 1/6 of the area.
  EXPECT_NEAR(double(visible) / double(vis[0].size()), 1.0 / 6.0, 0.02);
  // A second station behind the box sees the +x face as well.
  const auto vis2 = frontFacingSamples(s, {T}, {Eigen::Vector3d::Zero(), Eigen::Vector3d(4, 0, 0)});
  std::size_t visible2 = 0;
  for (std::uint8_t v : vis2[0]) visible2 += v;
  EXPECT_NEAR(double(visible2) / double(vis2[0].size()), 2.0 / 6.0, 0.02);
}

}  // namespace
}  // namespace twin
