// The export stage on hand-made stage results (the demo robot at a known state, two cell clamps, a
// static piece, a dynamic harness between the clamps and a segment that could not be
// reconstructed): which files appear, the link-frame mesh equal to the world mesh moved by the
// inverse link pose, the B-spline control points in the frame link, interpolated spans and
// confidence worked by hand, the environment points counted, and the URDF carrying exactly the
// static piece.
#include "twin/app/internal/twin_export.h"

#include <gtest/gtest.h>

#include "test_paths.h"
#include "twin/app/internal/cell_inputs.h"
#include "twin/app/internal/segmentation_stage.h"
#include "twin/core/config_node.h"
#include "twin/core/kinematics.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

struct Fixture {
  CellConfig cell;
  std::vector<RobotModel> robots;
  std::vector<HarnessClamp> clamps;
  FitStageResult fit;
  PointCloud scan;
  SegmentationResult seg;
  std::vector<HarnessReconstruction> harnesses;
  std::vector<Eigen::Isometry3d> T_world_links;
};

HarnessReconstruction tube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  HarnessReconstruction h;
  h.reconstructed = true;
  HarnessBranch br;
  for (int i = 0; i < 5; ++i) {
    br.centerline.push_back(a + (b - a) * (i / 4.0));
    br.radius_m.push_back(r);
    br.interpolated.push_back(i == 1 || i == 2);
    br.arc_length_m.push_back((b - a).norm() * (i / 4.0));
    br.control_points.push_back(a + (b - a) * (i / 4.0));
  }
  br.knots = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
  h.branches.push_back(br);
  h.ends = {a, b};
  h.length_m = (b - a).norm();
  h.mesh = sweepTube(br.centerline, br.radius_m);
  return h;
}

Fixture makeFixture() {
  Fixture f;
  const std::string yaml = "cell: export_test\nseed: 7\nrobots:\n  - name: r1\n    urdf: " +
                           (test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string() +
                           "\nclamps:\n"
                           "  - {name: c1, robot: r1, link: link_2, model: ring_clamp_50, pose: {xyz: [-0.209, -0.23, 0.95], rpy_deg: [0, -90, 0]}}\n"
                           "  - {name: c2, robot: r1, link: link_3, model: ring_clamp_50, pose: {xyz: [0.30, 0.0, 0.285], rpy_deg: [0, 8.9, 0]}}\n";
  f.cell = parseCellConfig(yaml, test::sourceDir() / "scenarios/export_test.yaml");
  f.robots = loadCellRobots(f.cell, {});
  f.clamps = cellClamps(f.cell, f.robots);
  ArticulatedFitResult r;
  r.status = ArticulatedFitResult::Status::kConverged;
  r.T_world_base = poseFromXyzRpy({0.1, -0.05, 0.0}, {0, 0, 0.2});
  r.q = Eigen::VectorXd::Zero(f.robots[0].dof());
  for (int k = 0; k < r.q.size(); ++k) r.q[k] = 0.2 * (k + 1) - 0.5;
  r.unobservable_joints = {5};
  f.fit.robots.push_back(r);
  f.T_world_links = forwardKinematics(f.robots[0], r.T_world_base, r.q);
  // Points: 10 environment, 4 per harness segment (ids 1, 2, 3).
  const auto add = [&](const Eigen::Vector3f& p, PointLabel label, int instance, int link) {
    f.scan.positions.push_back(p);
    f.seg.label.push_back(std::int32_t(label));
    f.seg.instance.push_back(instance);
    f.seg.nearest_link.push_back(link);
    f.seg.link_distance_m.push_back(0.01f);
  };
  for (int i = 0; i < 10; ++i) add(Eigen::Vector3f(3.0f + 0.1f * float(i), 0, 0), PointLabel::kEnvironment, -1, -1);
  const int link2 = f.robots[0].linkIndex("link_2"), link3 = f.robots[0].linkIndex("link_3");
  for (int id = 1; id <= 3; ++id) {
    for (int i = 0; i < 4; ++i) {
      add(Eigen::Vector3f(0.1f * float(i), 0.2f * float(id), 1.0f), id == 1 ? PointLabel::kStaticHarness : PointLabel::kDynamicHarness, id,
          id == 3 ? link3 : link2);
    }
  }
  HarnessSegment s1;
  s1.id = 1;
  s1.kind = HarnessSegment::Kind::kStatic;
  s1.robot = 0;
  s1.link = link2;
  HarnessSegment s2;
  s2.id = 2;
  s2.kind = HarnessSegment::Kind::kDynamic;
  s2.clamps = {0, 1};
  HarnessSegment s3;
  s3.id = 3;
  s3.kind = HarnessSegment::Kind::kDynamic;
  s3.unknown_ends = true;
  f.seg.segments = {s1, s2, s3};
  const Eigen::Isometry3d& L2 = f.T_world_links[std::size_t(link2)];
  f.harnesses.push_back(tube(L2 * Eigen::Vector3d(0, -0.37, 0.25), L2 * Eigen::Vector3d(0, -0.37, 0.65), 0.025));
  const Eigen::Vector3d c1 = (L2 * f.clamps[0].T_link_clamp).translation();
  const Eigen::Vector3d c2 = (f.T_world_links[std::size_t(link3)] * f.clamps[1].T_link_clamp).translation();
  f.harnesses.push_back(tube(c1, c2, 0.02));
  HarnessReconstruction failed;
  failed.reconstructed = false;
  failed.failure = "too few points for a centerline (4 < 50)";
  f.harnesses.push_back(failed);
  return f;
}

TEST(TwinExport, WritesEveryFileOfTheTwinFolder) {
  const fs::path dir = test::scratchDir();
  const Fixture f = makeFixture();
  TwinExportInputs in;
  in.cell = &f.cell;
  in.robots = &f.robots;
  in.fit = &f.fit;
  in.clamps = &f.clamps;
  in.segmentation = &f.seg;
  in.scan = &f.scan;
  in.harnesses = &f.harnesses;
  in.material = {1.1, 0.4};
  const TwinExportResult r = exportTwin(in, dir);
  for (const char* file : {"robot_twin.urdf", "environment.ply", "scene.glb", "harness/harness_1.stl", "harness/harness_1.obj",
                           "harness/harness_1_link.stl", "harness/harness_2.stl", "harness/harness_2.obj",
                           "harness/harness_2_link.stl", "meshes/r1/meshes/visual/link_2.stl"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
  }
  EXPECT_FALSE(fs::exists(dir / "harness/harness_3.stl"));
  for (const std::string& file : r.files) EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;

  const TwinDescription& t = r.twin;
  ASSERT_EQ(t.robots.size(), 1u);
  EXPECT_EQ(t.robots[0].urdf, "robot_twin.urdf");
  EXPECT_EQ(t.robots[0].unobservable_joints, std::vector<std::string>{"joint_a6"});
  ASSERT_EQ(t.clamps.size(), 2u);
  EXPECT_EQ(t.clamps[0].model, "ring_clamp_50");
  EXPECT_TRUE(t.clamps[1].T_world_clamp.isApprox(f.T_world_links[std::size_t(f.robots[0].linkIndex("link_3"))] * f.clamps[1].T_link_clamp));
  ASSERT_EQ(t.harnesses.size(), 3u);
  const TwinHarness& st = t.harnesses[0];
  EXPECT_EQ(st.kind, "static");
  EXPECT_EQ(st.frame.link, "link_2");
  EXPECT_EQ(st.material.mass_per_m, 1.1);
  // Interpolated samples 1 and 2 of 5 (arc 0, .1, .2, .3, .4): guessed from sample 0 to sample 3.
  ASSERT_EQ(st.interpolated_spans_m.size(), 1u);
  EXPECT_NEAR(st.interpolated_spans_m[0][0], 0.0, 1e-12);
  EXPECT_NEAR(st.interpolated_spans_m[0][1], 0.3, 1e-12);
  ASSERT_EQ(st.confidence.size(), 1u);
  EXPECT_NEAR(st.confidence[0], 0.6, 1e-12);
  const TwinHarness& dy = t.harnesses[1];
  EXPECT_EQ(dy.clamps, (std::vector<std::string>{"c1", "c2"}));
  EXPECT_EQ(dy.parent_links, (std::vector<std::string>{"link_2", "link_3"}));
  EXPECT_EQ(dy.frame.link, "link_2");  // the first clamp's link
  const Eigen::Isometry3d T_link_world = dy.frame.T_world_link.inverse();
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_LT((dy.branches[0].control_points_link[i] - T_link_world * f.harnesses[1].branches[0].control_points[i]).norm(), 1e-12);
  }
  const TwinHarness& no = t.harnesses[2];
  EXPECT_FALSE(no.reconstructed);
  EXPECT_EQ(no.failure, "too few points for a centerline (4 < 50)");
  EXPECT_TRUE(no.mesh.empty());
  EXPECT_EQ(no.frame.link, "link_3");  // where most of its points are nearest
  EXPECT_EQ(no.points, 4u);

  // The link-frame mesh is the world mesh moved by the inverse link pose.
  const Mesh world = importMesh(dir / "harness/harness_2.stl").mesh;
  Mesh link = importMesh(dir / "harness/harness_2_link.stl").mesh;
  link.transform(dy.frame.T_world_link);
  EXPECT_LT((world.bounds().min() - link.bounds().min()).norm(), 1e-5);
  EXPECT_LT((world.bounds().max() - link.bounds().max()).norm(), 1e-5);
  EXPECT_NEAR(world.signedVolume(), f.harnesses[1].mesh.signedVolume(), 1e-6);

  // environment.ply: exactly the 10 environment points.
  const PointCloud env = readPointCloud(dir / "environment.ply");
  EXPECT_EQ(env.size(), 10u);
  EXPECT_EQ(t.environment.count, 10u);

  // The URDF carries the static piece only, on its link.
  const RobotModel twin = loadRobotModel(dir / "robot_twin.urdf");
  EXPECT_GE(twin.linkIndex("harness_1"), 0);
  EXPECT_LT(twin.linkIndex("harness_2"), 0);
  const Joint& pj = twin.joints[std::size_t(twin.links[std::size_t(twin.linkIndex("harness_1"))].parent_joint)];
  EXPECT_EQ(twin.links[std::size_t(pj.parent_link)].name, "link_2");
}

TEST(TwinExport, SameInputSameBytes) {
  const fs::path dir = test::scratchDir();
  const Fixture f = makeFixture();
  TwinExportInputs in;
  in.cell = &f.cell;
  in.robots = &f.robots;
  in.fit = &f.fit;
  in.clamps = &f.clamps;
  in.segmentation = &f.seg;
  in.scan = &f.scan;
  in.harnesses = &f.harnesses;
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  const TwinExportResult a = exportTwin(in, dir / "a");
  const TwinExportResult b = exportTwin(in, dir / "b");
  EXPECT_EQ(a.files, b.files);
  for (const std::string& file : a.files) {
    EXPECT_EQ(test::readFileBytes(dir / "a" / file), test::readFileBytes(dir / "b" / file)) << file;
  }
  EXPECT_EQ(twinJson(a.twin), twinJson(b.twin));
}

}  // namespace
}  // namespace twin::app
