// robot_twin.urdf: the demo robot (assets/) and a real one (../shared/assets: KUKA KR 16-2, DAE
// visuals in their own units) written at a fitted placement with a static harness piece, parsed
// back with urdfdom (twin::loadRobotModel) and compared with the source model joint by joint (type,
// axis, origin, limits) and mesh by mesh at the fitted placement; and checked by ROS's check_urdf
// (liburdfdom-tools).
#include "twin/app/internal/twin_urdf.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "test_paths.h"
#include "twin/core/config_node.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/robot_loader.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

struct Written {
  RobotModel source;
  RobotModel twin;
  Eigen::Isometry3d T_world_base;
  Eigen::VectorXd q;
  fs::path urdf;
};

Written writeAndReload(const fs::path& urdf, const fs::path& dir, const std::string& piece_link) {
  Written w;
  w.source = loadRobotModel(urdf);
  w.T_world_base = poseFromXyzRpy({0.123456789, -0.0812345, 0.4000001}, {0.0012, -0.0021, 0.157});
  w.q = Eigen::VectorXd::Zero(w.source.dof());
  for (int k = 0; k < w.source.dof(); ++k) w.q[k] = 0.1 * (k + 1) - 0.25;
  // A static piece: a cylinder in the link frame, as the exporter writes harness_<id>_link.stl.
  fs::create_directories(dir / "harness");
  exportMesh(makeCylinder(0.02, 0.4), dir / "harness/harness_7_link.stl");
  TwinUrdfRequest req;
  req.model = &w.source;
  req.robot = "r1";
  req.T_world_base = w.T_world_base;
  req.q = w.q;
  req.unobservable_joints = {w.source.jointNames().back()};
  req.pieces = {{"harness_7", piece_link, "harness/harness_7_link.stl"}};
  const TwinUrdf t = twinUrdf(req);
  writeTwinUrdf(t, dir, "robot_twin.urdf");
  w.urdf = dir / "robot_twin.urdf";
  w.twin = loadRobotModel(w.urdf);
  return w;
}

double maxVertexDistance(const Mesh& a, const Mesh& b) {
  if (a.vertices.size() != b.vertices.size()) return INFINITY;
  double d = 0.0;
  for (std::size_t i = 0; i < a.vertices.size(); ++i) d = std::max(d, (a.vertices[i] - b.vertices[i]).norm());
  return d;
}

void expectSameRobotAtFittedPlacement(const Written& w, const std::string& piece_link) {
  const RobotModel& s = w.source;
  const RobotModel& t = w.twin;
  ASSERT_EQ(t.links[std::size_t(t.root_link)].name, "world");
  // Every source joint is there unchanged; plus world_to_<root> and the piece's joint.
  ASSERT_EQ(t.joints.size(), s.joints.size() + 2);
  for (const Joint& js : s.joints) {
    const int k = t.jointIndex(js.name);
    ASSERT_GE(k, 0) << js.name;
    const Joint& jt = t.joints[std::size_t(k)];
    EXPECT_EQ(jt.type, js.type) << js.name;
    EXPECT_LT((jt.axis - js.axis).norm(), 1e-12) << js.name;
    EXPECT_LT((jt.T_parent_joint.matrix() - js.T_parent_joint.matrix()).cwiseAbs().maxCoeff(), 1e-12) << js.name;
    EXPECT_EQ(t.links[std::size_t(jt.parent_link)].name, s.links[std::size_t(js.parent_link)].name);
    EXPECT_EQ(t.links[std::size_t(jt.child_link)].name, s.links[std::size_t(js.child_link)].name);
    EXPECT_EQ(jt.limits.lower, js.limits.lower) << js.name;
    EXPECT_EQ(jt.limits.upper, js.limits.upper) << js.name;
    EXPECT_EQ(jt.limits.velocity, js.limits.velocity) << js.name;
    EXPECT_EQ(jt.limits.effort, js.limits.effort) << js.name;
    EXPECT_EQ(jt.limits.acceleration, js.limits.acceleration) << js.name;
    EXPECT_EQ(jt.mimic.has_value(), js.mimic.has_value()) << js.name;
  }
  EXPECT_EQ(t.jointNames(), s.jointNames());
  // Forward kinematics: the twin from identity equals the source from the fitted base, to 1e-9 m
  // (the promise is 0.01 mm), and the link meshes are the same vertices in the same link frames.
  const std::vector<Eigen::Isometry3d> Ts = forwardKinematics(s, w.T_world_base, w.q);
  const std::vector<Eigen::Isometry3d> Tt = forwardKinematics(t, Eigen::Isometry3d::Identity(), w.q);
  for (std::size_t l = 0; l < s.links.size(); ++l) {
    const int k = t.linkIndex(s.links[l].name);
    ASSERT_GE(k, 0) << s.links[l].name;
    EXPECT_LT((Tt[std::size_t(k)].matrix() - Ts[l].matrix()).cwiseAbs().maxCoeff(), 1e-9) << s.links[l].name;
    const Link& lt = t.links[std::size_t(k)];
    EXPECT_LT(maxVertexDistance(lt.visual.mesh, s.links[l].visual.mesh), 1e-9) << s.links[l].name;
    EXPECT_LT(maxVertexDistance(lt.collision.mesh, s.links[l].collision.mesh), 1e-9) << s.links[l].name;
    EXPECT_EQ(lt.visual.sources.size(), s.links[l].visual.sources.size());
    for (const std::string& src : lt.visual.sources) {
      if (src == "box" || src == "cylinder" || src == "sphere") continue;
      // Resolved inside the twin folder: meshes/r1/...
      EXPECT_EQ(fs::relative(src, w.urdf.parent_path()).begin()->string(), "meshes") << src;
    }
  }
  // The static piece: a fixed child of its link with the mesh as visual and collision.
  const int piece = t.linkIndex("harness_7");
  ASSERT_GE(piece, 0);
  const Joint& pj = t.joints[std::size_t(t.links[std::size_t(piece)].parent_joint)];
  EXPECT_EQ(pj.type, JointType::kFixed);
  EXPECT_EQ(t.links[std::size_t(pj.parent_link)].name, piece_link);
  EXPECT_TRUE(pj.T_parent_joint.isApprox(Eigen::Isometry3d::Identity()));
  const Mesh cyl = makeCylinder(0.02, 0.4);
  EXPECT_NEAR(t.links[std::size_t(piece)].visual.mesh.signedVolume(), cyl.signedVolume(), 1e-9);
  EXPECT_NEAR(t.links[std::size_t(piece)].collision.mesh.signedVolume(), cyl.signedVolume(), 1e-9);
  // The comment block names every fitted joint.
  const std::string xml = test::readFileBytes(w.urdf);
  for (const std::string& n : s.jointNames()) EXPECT_NE(xml.find("       " + n + ": "), std::string::npos) << n;
  EXPECT_NE(xml.find("unobservable in the scan"), std::string::npos);
}

int checkUrdf(const fs::path& urdf, const fs::path& dir) {
  const std::string cmd = "/usr/bin/check_urdf " + urdf.string() + " > " + (dir / "check_urdf.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(TwinUrdf, DemoRobotReloadsUnchangedAtItsFittedPlacement) {
  const fs::path dir = test::scratchDir();
  const Written w = writeAndReload(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf", dir, "link_2");
  expectSameRobotAtFittedPlacement(w, "link_2");
  EXPECT_TRUE(fs::is_regular_file(dir / "meshes/r1/meshes/visual/link_2.stl"));
  ASSERT_EQ(checkUrdf(w.urdf, dir), 0) << test::readFileBytes(dir / "check_urdf.txt");
  const std::string report = test::readFileBytes(dir / "check_urdf.txt");
  EXPECT_NE(report.find("root Link: world"), std::string::npos) << report;
  EXPECT_NE(report.find("harness_7"), std::string::npos) << report;
}

TEST(TwinUrdf, RealKukaKr16ReloadsUnchangedAtItsFittedPlacement) {
  const fs::path urdf = test::sharedAssets() / "robots/kuka_kr16_2/kuka_kr16_2.urdf";
  ASSERT_TRUE(fs::exists(urdf)) << urdf;
  const fs::path dir = test::scratchDir();
  const Written w = writeAndReload(urdf, dir, "link_3");
  expectSameRobotAtFittedPlacement(w, "link_3");
  EXPECT_TRUE(fs::is_regular_file(dir / "meshes/r1/meshes/visual/link_3.dae"));
  ASSERT_EQ(checkUrdf(w.urdf, dir), 0) << test::readFileBytes(dir / "check_urdf.txt");
}

TEST(TwinUrdf, NumbersKeepEnoughDigits) {
  const fs::path dir = test::scratchDir();
  const Written w = writeAndReload(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf", dir, "link_2");
  const Joint& world = w.twin.joints[std::size_t(w.twin.jointIndex("world_to_" + w.source.links[std::size_t(w.source.root_link)].name))];
  EXPECT_LT((world.T_parent_joint.translation() - w.T_world_base.translation()).norm(), 1e-12);
  EXPECT_LT((world.T_parent_joint.linear() - w.T_world_base.linear()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TwinUrdf, RobotWithAWorldLinkIsBadInput) {
  const fs::path dir = test::scratchDir();
  std::ofstream(dir / "w.urdf") << "<robot name=\"w\"><link name=\"world\"/><link name=\"a\"/>"
                                   "<joint name=\"j\" type=\"fixed\"><parent link=\"world\"/><child link=\"a\"/></joint></robot>";
  const RobotModel m = loadRobotModel(dir / "w.urdf");
  TwinUrdfRequest req;
  req.model = &m;
  req.robot = "r1";
  try {
    twinUrdf(req);
    ADD_FAILURE() << "accepted a robot with a world link";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("w.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("world"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twin::app
