// URDF loading: the shared robots with their meshes (counts and limits read off the URDF text,
// visual vs collision bounds as the COLLADA unit check), primitives, and package:// resolution
// through a search root, TWIN_PACKAGE_PATH and the URDF's own package folder. Bad URDFs are in
// robot_loader_errors_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

namespace fs = std::filesystem;

std::size_t countOccurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

struct LimitCase {
  const char* joint;
  double lower, upper, velocity, effort;
  Eigen::Vector3d axis;
};

struct RobotCase {
  const char* folder;
  const char* file;
  int links, joints, dof;
  std::vector<LimitCase> limits;  // copied from the URDF text
};

std::vector<RobotCase> sharedRobots() {
  return {
      {"kuka_kr210l150", "kuka_kr210l150.urdf", 11, 10, 6,
       {{"joint_a2", -0.7853981633974483, 1.4835298641951802, 2.007128639793479, 0.0, {0, 1, 0}},
        {"joint_a4", -6.1086523819801535, 6.1086523819801535, 3.12413936106985, 0.0, {1, 0, 0}}}},
      {"kuka_kr16_2", "kuka_kr16_2.urdf", 10, 9, 6,
       {{"joint_a1", -3.2288591161895095, 3.2288591161895095, 2.722713633111154, 0.0, {0, 0, -1}},
        {"joint_a3", -2.2689280275926285, 2.6878070480712677, 2.722713633111154, 0.0, {0, 1, 0}}}},
      {"ur10", "ur10.urdf", 11, 10, 6,
       {{"elbow_joint", -3.141592653589793, 3.141592653589793, 3.141592653589793, 150.0, {0, 0, 1}},
        {"shoulder_pan_joint", -6.283185307179586, 6.283185307179586, 2.0943951023931953, 330.0, {0, 0, 1}}}},
      {"franka_panda", "franka_panda.urdf", 17, 16, 7,
       {{"panda_joint4", -3.0718, -0.0698, 2.175, 87.0, {0, 0, 1}},
        {"panda_joint6", -0.0175, 3.7525, 2.61, 12.0, {0, 0, 1}}}},
      {"fanuc_m10ia", "fanuc_m10ia.urdf", 10, 9, 6,
       {{"joint_3", -3.14, 4.61, 3.67, 0.0, {0, -1, 0}},
        {"joint_6", -6.28, 6.28, 10.47, 0.0, {-1, 0, 0}}}},
  };
}

fs::path sharedUrdf(const RobotCase& c) { return test::sharedAssets() / "robots" / c.folder / c.file; }

TEST(RobotLoaderTest, EverySharedRobotLoadsWithMeshes) {
  for (const RobotCase& c : sharedRobots()) {
    SCOPED_TRACE(c.folder);
    const fs::path urdf = sharedUrdf(c);
    ASSERT_TRUE(fs::exists(urdf)) << "shared assets missing: " << urdf;
    const RobotModel robot = loadRobotModel(urdf);
    const std::string text = test::readFileBytes(urdf);
    EXPECT_EQ(int(robot.links.size()), c.links);
    EXPECT_EQ(int(robot.joints.size()), c.joints);
    EXPECT_EQ(robot.dof(), c.dof);
    EXPECT_EQ(robot.links.size(), countOccurrences(text, "<link name="));
    EXPECT_EQ(robot.joints.size(), countOccurrences(text, "<joint name=") -
                                       countOccurrences(text, "<transmission"));  // UR10 names joints there too
    EXPECT_EQ(robot.source_file, urdf.string());
    for (const LimitCase& l : c.limits) {
      const int j = robot.jointIndex(l.joint);
      ASSERT_GE(j, 0) << l.joint;
      EXPECT_EQ(robot.joints[j].type, JointType::kRevolute);
      EXPECT_DOUBLE_EQ(robot.joints[j].limits.lower, l.lower) << l.joint;
      EXPECT_DOUBLE_EQ(robot.joints[j].limits.upper, l.upper) << l.joint;
      EXPECT_DOUBLE_EQ(robot.joints[j].limits.velocity, l.velocity) << l.joint;
      EXPECT_DOUBLE_EQ(robot.joints[j].limits.effort, l.effort) << l.joint;
      EXPECT_DOUBLE_EQ(robot.joints[j].limits.acceleration, 2.0 * l.velocity) << l.joint;
      EXPECT_LT((robot.joints[j].axis - l.axis).norm(), 1e-15) << l.joint;
    }
    // Every <visual>/<collision> element became geometry; every link that has one is non-empty.
    std::size_t visuals = 0, collisions = 0;
    for (const Link& link : robot.links) {
      visuals += link.visual.sources.size();
      collisions += link.collision.sources.size();
      EXPECT_EQ(link.visual.mesh.empty(), link.visual.sources.empty()) << link.name;
      EXPECT_EQ(link.collision.mesh.empty(), link.collision.sources.empty()) << link.name;
      for (const std::string& s : link.visual.sources) {
        if (s != "box" && s != "cylinder" && s != "sphere") {
          EXPECT_TRUE(fs::exists(s)) << s;
        }
      }
    }
    EXPECT_EQ(visuals, countOccurrences(text, "<visual>"));
    EXPECT_EQ(collisions, countOccurrences(text, "<collision>"));
    // Parents before children, the root first.
    EXPECT_EQ(robot.root_link, 0);
    for (const Joint& j : robot.joints) EXPECT_LT(j.parent_link, j.child_link) << j.name;
  }
}

TEST(RobotLoaderTest, VisualAndCollisionBoundsAgreeInTheLinkFrame) {
  // The COLLADA unit check (README): the KR 210 L150 visuals are inches with a -90 deg X node
  // rotation, the others metres; after units and node transforms both kinds of mesh of a link
  // describe the same body.
  for (const RobotCase& c : sharedRobots()) {
    SCOPED_TRACE(c.folder);
    const RobotModel robot = loadRobotModel(sharedUrdf(c));
    int compared = 0;
    double worst = 0.0;
    for (const Link& link : robot.links) {
      if (link.visual.mesh.empty() || link.collision.mesh.empty()) continue;
      const Eigen::AlignedBox3d v = link.visual.mesh.bounds(), k = link.collision.mesh.bounds();
      const double d = std::max((v.min() - k.min()).cwiseAbs().maxCoeff(),
                                (v.max() - k.max()).cwiseAbs().maxCoeff());
      worst = std::max(worst, d);
      EXPECT_LE(d, 0.03) << link.name << " visual " << v.min().transpose() << " / "
                         << v.max().transpose() << " collision " << k.min().transpose() << " / "
                         << k.max().transpose();
      // A real body: at least 5 cm across (a unit slip by 0.0254 or 1000 would show here too).
      EXPECT_GT(k.sizes().maxCoeff(), 0.05) << link.name;
      ++compared;
    }
    EXPECT_GE(compared, 6);
    RecordProperty(std::string(c.folder) + "_worst_bounds_difference_m", std::to_string(worst));
  }
}

TEST(RobotLoaderTest, LoadVisualAndLoadMeshesOptions) {
  const fs::path urdf = sharedUrdf(sharedRobots()[2]);  // UR10
  RobotLoadOptions collision_only;
  collision_only.load_visual = false;
  const RobotModel a = loadRobotModel(urdf, collision_only);
  const Link& shoulder = a.links[a.linkIndex("shoulder_link")];
  EXPECT_TRUE(shoulder.visual.mesh.empty());
  EXPECT_FALSE(shoulder.collision.mesh.empty());
  RobotLoadOptions none;
  none.load_meshes = false;
  const RobotModel b = loadRobotModel(urdf, none);
  for (const Link& link : b.links) {
    EXPECT_TRUE(link.visual.mesh.empty() && link.collision.mesh.empty()) << link.name;
  }
}

TEST(RobotLoaderTest, PandaCapsulesBecomeTessellatedPrimitives) {
  const RobotModel robot = loadRobotModel(sharedUrdf(sharedRobots()[3]));
  const Link& sc = robot.links[robot.linkIndex("panda_link0_sc")];
  EXPECT_EQ(sc.collision.sources, (std::vector<std::string>{"cylinder", "sphere", "sphere"}));
  // Spheres r = 0.09 at x = -0.06 and -0.09 (z = 0.06) enclose the cylinder (axis x, length 0.03
  // at x = -0.075): x in [-0.18, 0.03], y in [-0.09, 0.09], z in [-0.03, 0.15]. The tessellation
  // may fall short of the true sphere by r (1 - cos(pi/32)) < 0.5 mm.
  const Eigen::AlignedBox3d b = sc.collision.mesh.bounds();
  EXPECT_LT((b.min() - Eigen::Vector3d(-0.18, -0.09, -0.03)).cwiseAbs().maxCoeff(), 5e-4);
  EXPECT_LT((b.max() - Eigen::Vector3d(0.03, 0.09, 0.15)).cwiseAbs().maxCoeff(), 5e-4);
  EXPECT_TRUE(sc.visual.mesh.empty());
}

// ---- package:// resolution ----------------------------------------------------------------------

// The unit cube [0, 1]^3, ASCII STL, triangles counter-clockwise seen from outside.
void writeCubeStl(const fs::path& file) {
  fs::create_directories(file.parent_path());
  const int f[12][3][3] = {
      {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}},
      {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}}, {{0, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}}, {{0, 0, 0}, {1, 0, 1}, {0, 0, 1}},
      {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}}, {{0, 1, 0}, {1, 1, 1}, {1, 1, 0}},
      {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}}, {{0, 0, 0}, {0, 1, 1}, {0, 1, 0}},
      {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}}, {{1, 0, 0}, {1, 1, 1}, {1, 0, 1}}};
  std::ofstream out(file);
  out << "solid cube\n";
  for (const auto& t : f) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (const auto& v : t) out << "   vertex " << v[0] << " " << v[1] << " " << v[2] << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid cube\n";
}

// One link whose visual is the cube under `filename`, scaled (2, 1, 1), turned 90 deg about z and
// moved by (1, 2, 3): bounds [0, 1] x [2, 4] x [3, 4].
void writeCubeRobot(const fs::path& urdf, const std::string& filename, const std::string& scale = "2 1 1") {
  fs::create_directories(urdf.parent_path());
  std::ofstream out(urdf);
  out << "<robot name=\"cube_bot\">\n  <link name=\"l1\">\n    <visual>\n"
      << "      <origin xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/>\n"
      << "      <geometry><mesh filename=\"" << filename << "\" scale=\"" << scale << "\"/></geometry>\n"
      << "    </visual>\n  </link>\n</robot>\n";
}

void expectCubeVisual(const RobotModel& robot, const fs::path& stl) {
  ASSERT_EQ(robot.links.size(), 1u);
  const LinkGeometry& v = robot.links[0].visual;
  ASSERT_EQ(v.sources.size(), 1u);
  EXPECT_EQ(fs::path(v.sources[0]), fs::weakly_canonical(stl));
  const Eigen::AlignedBox3d b = v.mesh.bounds();
  EXPECT_LT((b.min() - Eigen::Vector3d(0, 2, 3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((b.max() - Eigen::Vector3d(1, 4, 4)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(v.mesh.signedVolume(), 2.0, 1e-12);  // outward winding kept
}

TEST(RobotLoaderTest, PackageUriThroughSearchRoot) {
  const fs::path dir = test::scratchDir();
  writeCubeStl(dir / "roots" / "cubepkg" / "meshes" / "cube.stl");
  writeCubeRobot(dir / "robot" / "r.urdf", "package://cubepkg/meshes/cube.stl");
  RobotLoadOptions options;
  options.search_roots = {dir / "elsewhere", dir / "roots"};
  expectCubeVisual(loadRobotModel(dir / "robot" / "r.urdf", options), dir / "roots/cubepkg/meshes/cube.stl");
  // Without the root the package is not found, and the error says where it looked.
  try {
    loadRobotModel(dir / "robot" / "r.urdf");
    ADD_FAILURE() << "loaded without a search root";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("package://cubepkg/meshes/cube.stl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("<link name=\"l1\"> <visual>"), std::string::npos) << e.what();
  }
}

TEST(RobotLoaderTest, PackageUriThroughTwinPackagePath) {
  const fs::path dir = test::scratchDir();
  writeCubeStl(dir / "ws" / "cubepkg" / "meshes" / "cube.stl");
  writeCubeRobot(dir / "robot" / "r.urdf", "package://cubepkg/meshes/cube.stl");
  const std::string value = (dir / "nowhere").string() + "::" + (dir / "ws").string();
  ASSERT_EQ(setenv("TWIN_PACKAGE_PATH", value.c_str(), 1), 0);
  RobotModel robot;
  EXPECT_NO_THROW(robot = loadRobotModel(dir / "robot" / "r.urdf"));
  unsetenv("TWIN_PACKAGE_PATH");
  expectCubeVisual(robot, dir / "ws/cubepkg/meshes/cube.stl");
  EXPECT_THROW(loadRobotModel(dir / "robot" / "r.urdf"), InputError);
}

TEST(RobotLoaderTest, PackageUriThroughTheUrdfsOwnPackage) {
  // <pkg>/urdf/r.urdf may name its own meshes package://<pkg>/meshes/... with no root given.
  const fs::path dir = test::scratchDir();
  writeCubeStl(dir / "cubepkg" / "meshes" / "cube.stl");
  writeCubeRobot(dir / "cubepkg" / "urdf" / "r.urdf", "package://cubepkg/meshes/cube.stl");
  expectCubeVisual(loadRobotModel(dir / "cubepkg" / "urdf" / "r.urdf"), dir / "cubepkg/meshes/cube.stl");
  // A sibling folder is a package (as in a ROS workspace) only if it has a package.xml: without
  // one, an ancestor such as / would turn package://etc/passwd into /etc/passwd.
  writeCubeStl(dir / "otherpkg" / "cube.stl");
  writeCubeRobot(dir / "cubepkg" / "urdf" / "s.urdf", "package://otherpkg/cube.stl");
  EXPECT_THROW(loadRobotModel(dir / "cubepkg" / "urdf" / "s.urdf"), InputError);
  std::ofstream(dir / "otherpkg" / "package.xml") << "<package format=\"3\"><name>otherpkg</name></package>\n";
  expectCubeVisual(loadRobotModel(dir / "cubepkg" / "urdf" / "s.urdf"), dir / "otherpkg/cube.stl");
  writeCubeRobot(dir / "cubepkg" / "urdf" / "t.urdf", "package://etc/passwd");
  EXPECT_THROW(loadRobotModel(dir / "cubepkg" / "urdf" / "t.urdf"), InputError);
}

TEST(RobotLoaderTest, RelativeAbsoluteAndFileUrisInsideRoots) {
  const fs::path dir = test::scratchDir();
  const fs::path stl = dir / "robot" / "meshes" / "cube.stl";
  writeCubeStl(stl);
  writeCubeRobot(dir / "robot" / "rel.urdf", "./meshes/cube.stl");
  expectCubeVisual(loadRobotModel(dir / "robot" / "rel.urdf"), stl);
  writeCubeRobot(dir / "robot" / "abs.urdf", stl.string());
  expectCubeVisual(loadRobotModel(dir / "robot" / "abs.urdf"), stl);
  writeCubeRobot(dir / "robot" / "file.urdf", "file://" + stl.string());
  expectCubeVisual(loadRobotModel(dir / "robot" / "file.urdf"), stl);
  // Percent-escapes of ordinary characters are decoded (%63 = 'c').
  writeCubeRobot(dir / "robot" / "pct.urdf", "meshes/%63ube.stl");
  expectCubeVisual(loadRobotModel(dir / "robot" / "pct.urdf"), stl);
  // An absolute path in another folder is allowed once that folder is a search root.
  const fs::path other = dir / "library" / "cube.stl";
  writeCubeStl(other);
  writeCubeRobot(dir / "robot" / "lib.urdf", other.string());
  EXPECT_THROW(loadRobotModel(dir / "robot" / "lib.urdf"), InputError);
  RobotLoadOptions options;
  options.search_roots = {dir / "library"};
  expectCubeVisual(loadRobotModel(dir / "robot" / "lib.urdf", options), other);
}

TEST(RobotLoaderTest, NegativeScaleMirrorsAndKeepsOutwardWinding) {
  const fs::path dir = test::scratchDir();
  writeCubeStl(dir / "cube.stl");
  writeCubeRobot(dir / "r.urdf", "cube.stl", "-2 1 1");
  const RobotModel robot = loadRobotModel(dir / "r.urdf");
  const Mesh& m = robot.links[0].visual.mesh;
  // [-2, 0] x [0, 1] x [0, 1], turned 90 deg about z: x in [-1, 0], y in [-2, 0]; moved by (1, 2, 3).
  EXPECT_LT((m.bounds().min() - Eigen::Vector3d(0, 0, 3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((m.bounds().max() - Eigen::Vector3d(1, 2, 4)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(m.signedVolume(), 2.0, 1e-12);
}

TEST(RobotLoaderTest, ParseRobotModelWithOwnResolver) {
  const std::string xml = R"(<robot name="r"><link name="l1">
    <collision><origin xyz="0 0 1"/><geometry><mesh filename="mem://cube"/></geometry></collision>
    <collision><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
  </link></robot>)";
  std::vector<std::string> asked;
  const RobotModel robot = parseRobotModel(xml, "memory.urdf", [&](const std::string& f) {
    asked.push_back(f);
    Mesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    return m;
  });
  EXPECT_EQ(asked, (std::vector<std::string>{"mem://cube"}));
  const LinkGeometry& c = robot.links[0].collision;
  EXPECT_EQ(c.sources, (std::vector<std::string>{"mem://cube", "box"}));
  const Eigen::AlignedBox3d b = c.mesh.bounds();
  EXPECT_LT((b.min() - Eigen::Vector3d(-0.1, -0.2, -0.3)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((b.max() - Eigen::Vector3d(1, 1, 1)).cwiseAbs().maxCoeff(), 1e-15);
  // A resolver's own error gets the element added.
  try {
    parseRobotModel(xml, "memory.urdf", [](const std::string& f) -> Mesh {
      throw InputError("memory.urdf", "", "<mesh filename>", "a known mesh", f);
    });
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "memory.urdf");
    EXPECT_NE(e.where().find("<link name=\"l1\"> <collision>"), std::string::npos) << e.what();
    EXPECT_NE(e.where().find("line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twin
