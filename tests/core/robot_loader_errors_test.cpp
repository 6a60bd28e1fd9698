// Bad URDFs, written by each test into its scratch folder: every one must be an InputError whose
// message names the file and the element (with its line), never a partly loaded robot.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "test_paths.h"
#include "twin/core/error.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// base -> j1 (revolute) -> l1 -> j2 (revolute) -> l2; `joint2` replaces the second joint.
std::string twoJointRobot(const std::string& joint2, const std::string& extra_links = "") {
  return std::string(R"(<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
)") + extra_links + R"(  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
)" + joint2 + "</robot>\n";
}

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& body = R"(<limit lower="-1" upper="1" effort="10" velocity="1"/>)") {
  return "  <joint name=\"" + name + "\" type=\"revolute\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n    " + body + "\n  </joint>\n";
}

// Loads `xml` from scratch/<name>.urdf and expects an InputError naming the file and each of
// `needles` (the element, its line, the offending value).
void expectRejected(const std::string& xml, const std::vector<std::string>& needles,
                    const std::string& name = "bad.urdf") {
  const fs::path file = test::scratchDir() / name;
  writeText(file, xml);
  try {
    const RobotModel robot = loadRobotModel(file);
    ADD_FAILURE() << "accepted:\n" << xml;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    for (const std::string& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
  }
}

TEST(RobotLoaderErrorsTest, MissingParentLink) {
  expectRejected(twoJointRobot(revolute("j2", "ghost", "l2")),
                 {"line 14, <joint name=\"j2\"> <parent>", "'ghost' (no such link)"});
}

TEST(RobotLoaderErrorsTest, MissingParentElement) {
  expectRejected(twoJointRobot("  <joint name=\"j2\" type=\"fixed\"><child link=\"l2\"/></joint>\n"),
                 {"line 13, <joint name=\"j2\">", "<parent link>"});
}

TEST(RobotLoaderErrorsTest, CycleWithoutRoot) {
  // l1 -> l2 -> l1 and base alone: base is the only root, the loop is unreachable.
  const std::string xml = R"(<robot name="loop">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
)" + revolute("ja", "l1", "l2") + revolute("jb", "l2", "l1") + "</robot>\n";
  expectRejected(xml, {"<joint name=\"j", "cycle", "l1 -> l2 -> l1"});
}

TEST(RobotLoaderErrorsTest, ClosedLoopGivesALinkTwoParents) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2") + revolute("j3", "base", "l2")),
                 {"line 18, <joint name=\"j3\">", "already the child", "<joint name=\"j2\"> at line 13"});
}

TEST(RobotLoaderErrorsTest, TwoRoots) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2"), "  <link name=\"orphan\"/>\n"),
                 {"line 6, <link name=\"orphan\">", "2 roots", "<link name=\"base\"> at line 3"});
}

TEST(RobotLoaderErrorsTest, RevoluteWithoutLimit) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", "<axis xyz=\"0 1 0\"/>")),
                 {"line 13, <joint name=\"j2\">", "<limit>", "revolute joints need one"});
}

TEST(RobotLoaderErrorsTest, LimitWithoutVelocityOrEffort) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit lower="-1" upper="1" effort="3"/>)")),
                 {"<joint name=\"j2\"> <limit>", "velocity"});
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit lower="-1" upper="1" velocity="3"/>)")),
                 {"<joint name=\"j2\"> <limit>", "effort"});
}

TEST(RobotLoaderErrorsTest, LockedRevoluteJoint) {
  // Both bounds missing: urdfdom would silently lock the joint at 0.
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit effort="3" velocity="3"/>)")),
                 {"<joint name=\"j2\"> <limit>", "lower, upper", "locks the joint"});
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit lower="0" upper="0" effort="3" velocity="3"/>)")),
                 {"<joint name=\"j2\"> <limit>", "a locked joint"});
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit lower="1" upper="-1" effort="3" velocity="3"/>)")),
                 {"<joint name=\"j2\"> <limit>", "lower < upper"});
}

TEST(RobotLoaderErrorsTest, OneMissingBoundIsAWarning) {
  const fs::path file = test::scratchDir() / "half.urdf";
  writeText(file, twoJointRobot(revolute("j2", "l1", "l2", R"(<limit upper="2" effort="3" velocity="3"/>)")));
  const RobotModel robot = loadRobotModel(file);
  const Joint& j2 = robot.joints[robot.jointIndex("j2")];
  EXPECT_EQ(j2.limits.lower, 0.0);
  EXPECT_EQ(j2.limits.upper, 2.0);
  ASSERT_EQ(robot.load_warnings.size(), 1u);
  EXPECT_NE(robot.load_warnings[0].find("<joint name=\"j2\"> <limit>"), std::string::npos) << robot.load_warnings[0];
}

TEST(RobotLoaderErrorsTest, NonFiniteNumbers) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<origin xyz="inf 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>)")),
                 {"line 16, <joint name=\"j2\"> <origin>", "xyz", "'inf 0 0' (not finite)"});
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit lower="-1" upper="nan" effort="10" velocity="1"/>)")),
                 {"<joint name=\"j2\"> <limit>", "upper", "'nan' (not finite)"});
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<limit lower="-1e999" upper="1" effort="10" velocity="1"/>)")),
                 {"<joint name=\"j2\"> <limit>", "lower", "-1e999"});
  const std::string link = R"(<robot name="r"><link name="l1">
  <visual><origin xyz="0 0 0" rpy="0 NaN 0"/><geometry><box size="1 1 1"/></geometry></visual>
</link></robot>)";
  expectRejected(link, {"line 2, <link name=\"l1\"> <visual> <origin>", "rpy", "not finite"});
}

TEST(RobotLoaderErrorsTest, DecimalComma) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<origin xyz="0,5 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>)")),
                 {"line 16, <joint name=\"j2\"> <origin>", "xyz", "'0,5 0 0'", "decimal comma"});
  const std::string link = R"(<robot name="r"><link name="l1">
  <collision><geometry><cylinder radius="0,05" length="1"/></geometry></collision>
</link></robot>)";
  expectRejected(link, {"<link name=\"l1\"> <collision> <geometry> <cylinder>", "radius", "decimal comma"});
}

TEST(RobotLoaderErrorsTest, UnknownAndUnsupportedJointTypes) {
  expectRejected(twoJointRobot(R"(  <joint name="j2" type="revolut"><parent link="l1"/><child link="l2"/></joint>
)"),
                 {"line 13, <joint name=\"j2\">", "type", "'revolut'"});
  expectRejected(twoJointRobot(R"(  <joint name="j2" type="floating"><parent link="l1"/><child link="l2"/></joint>
)"),
                 {"<joint name=\"j2\">", "'floating'", "does not support"});
}

TEST(RobotLoaderErrorsTest, AxisProblems) {
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>)")),
                 {"<joint name=\"j2\"> <axis>", "non-zero axis"});
  // urdfdom reads <axis/> as (0, 0, 0).
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", R"(<axis/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>)")),
                 {"<joint name=\"j2\"> <axis>", "xyz"});
}

TEST(RobotLoaderErrorsTest, MimicProblems) {
  const std::string limit = R"(<limit lower="-1" upper="1" effort="10" velocity="1"/>)";
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", limit + "<mimic joint=\"nope\"/>")),
                 {"<joint name=\"j2\"> <mimic>", "'nope' (no such joint)"});
  expectRejected(twoJointRobot(revolute("j2", "l1", "l2", limit + "<mimic joint=\"j2\"/>")),
                 {"<joint name=\"j2\"> <mimic>", "(itself)"});
}

TEST(RobotLoaderErrorsTest, BrokenGeometryThatUrdfdomWouldDropSilently) {
  // urdfdom 3.0.1 drops these visuals and "succeeds"; we must not.
  const std::string head = "<robot name=\"r\"><link name=\"l1\">\n";
  expectRejected(head + "<visual><geometry><capsule radius=\"1\" length=\"1\"/></geometry></visual></link></robot>",
                 {"line 2, <link name=\"l1\"> <visual> <geometry> <capsule>", "<capsule>"});
  expectRejected(head + "<visual><origin xyz=\"1 0\"/><geometry><box size=\"1 1 1\"/></geometry></visual></link></robot>",
                 {"line 2, <link name=\"l1\"> <visual> <origin>", "3 numbers", "'1 0'"});
  expectRejected(head + "<visual><geometry><box size=\"1 1 1\"/></geometry><material><color rgba=\"1 0 0 1\"/></material></visual></link></robot>",
                 {"<link name=\"l1\"> <visual> <material>", "name"});
  expectRejected(head + "<collision></collision></link></robot>", {"line 2, <link name=\"l1\"> <collision>", "<geometry>"});
  expectRejected(head + "<inertial><mass value=\"1\"/></inertial></link></robot>", {"<link name=\"l1\"> <inertial>", "<inertia>"});
  expectRejected(head + "<visual><geometry><mesh/></geometry></visual></link></robot>",
                 {"<link name=\"l1\"> <visual> <geometry> <mesh>", "filename"});
}

TEST(RobotLoaderErrorsTest, MalformedXmlAndDuplicates) {
  expectRejected("<robot name=\"r\">\n<link name=\"a\">\n</robot>\n", {"line ", "XML"});
  expectRejected("<robot>\n<link name=\"a\"/></robot>\n", {"line 1, <robot>", "name"});
  expectRejected("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"a\"/></robot>\n",
                 {"line 3, <link name=\"a\">", "unique link name", "also at line 2"});
  expectRejected("<robott name=\"r\"/>", {"<robot>", "<robott>"});
}

TEST(RobotLoaderErrorsTest, UnreadableFile) {
  const fs::path file = test::scratchDir() / "absent.urdf";
  try {
    loadRobotModel(file);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
  }
}

// ---- mesh paths ----------------------------------------------------------------------------------

// robot/r.urdf with one link whose <collision> mesh is `uri`; outside/secret.stl exists next to
// robot/, so an escape would find a real file.
void expectMeshRejected(const std::string& uri, const std::vector<std::string>& needles = {}) {
  SCOPED_TRACE(uri);
  const fs::path dir = test::scratchDir();
  writeText(dir / "outside" / "secret.stl", "solid x\nendsolid x\n");
  writeText(dir / "robot" / "meshes" / "ok.stl", "solid x\nendsolid x\n");
  const fs::path urdf = dir / "robot" / "r.urdf";
  writeText(urdf, "<robot name=\"r\">\n  <link name=\"l1\">\n    <collision>\n      <geometry><mesh filename=\"" +
                      uri + "\"/></geometry>\n    </collision>\n  </link>\n</robot>\n");
  try {
    loadRobotModel(urdf);
    ADD_FAILURE() << "accepted " << uri;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), urdf.string()) << what;
    EXPECT_NE(what.find("line 4, <link name=\"l1\"> <collision> <geometry> <mesh>"), std::string::npos) << what;
    EXPECT_NE(what.find("'" + uri + "'"), std::string::npos) << what;
    for (const std::string& n : needles) EXPECT_NE(what.find(n), std::string::npos) << what;
  }
}

TEST(RobotLoaderErrorsTest, MeshPathsEscapingTheirRoot) {
  const fs::path dir = test::scratchDir();  // the same folder expectMeshRejected uses
  expectMeshRejected("../outside/secret.stl", {"'..'"});
  expectMeshRejected("meshes/../../outside/secret.stl", {"'..'"});
  expectMeshRejected((dir / "outside" / "secret.stl").string(), {"outside"});
  expectMeshRejected("file://" + (dir / "outside" / "secret.stl").string(), {"outside"});
  expectMeshRejected("file:///etc/passwd", {"outside"});
  expectMeshRejected("package://p/../../outside/secret.stl", {"'..'"});
  expectMeshRejected("package://robot/../outside/secret.stl", {"'..'"});
  expectMeshRejected("%2e%2e/outside/secret.stl", {"percent-encoded"});
  expectMeshRejected("meshes/%2E%2e/%2e%2E/outside/secret.stl", {"percent-encoded"});
  expectMeshRejected("meshes%2f..%2f..%2foutside%2fsecret.stl", {"percent-encoded"});
  expectMeshRejected("file://otherhost/etc/passwd", {"host"});
  expectMeshRejected("http://example.com/x.stl", {"scheme"});
  expectMeshRejected("meshes\\ok.stl", {"backslash"});
}

TEST(RobotLoaderErrorsTest, SymlinkOutOfTheUrdfFolder) {
  const fs::path dir = test::scratchDir();
  writeText(dir / "outside" / "secret.stl", "solid x\nendsolid x\n");
  fs::create_directories(dir / "robot");
  fs::create_directory_symlink(dir / "outside", dir / "robot" / "linked");
  const fs::path urdf = dir / "robot" / "r.urdf";
  writeText(urdf, "<robot name=\"r\"><link name=\"l1\"><visual><geometry><mesh filename=\"linked/secret.stl\"/>"
                  "</geometry></visual></link></robot>");
  try {
    loadRobotModel(urdf);
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'linked/secret.stl'"), std::string::npos) << what;
    EXPECT_NE(what.find("inside " + fs::weakly_canonical(dir / "robot").string()), std::string::npos) << what;
    EXPECT_NE(what.find("resolves to " + fs::weakly_canonical(dir / "outside/secret.stl").string()), std::string::npos) << what;
  }
}

TEST(RobotLoaderErrorsTest, MissingAndBrokenMeshFiles) {
  expectMeshRejected("meshes/absent.stl", {"not found"});
  expectMeshRejected("package://nopkg/meshes/x.stl", {"'nopkg' not found"});
  // A mesh that exists but is not a mesh: the error names the mesh file and the referencing URDF.
  const fs::path dir = test::scratchDir();
  writeText(dir / "meshes" / "junk.stl", "this is not an STL file at all, not even close");
  const fs::path urdf = dir / "r.urdf";
  writeText(urdf, "<robot name=\"r\"><link name=\"l1\"><visual><geometry><mesh filename=\"meshes/junk.stl\"/>"
                  "</geometry></visual></link></robot>");
  try {
    loadRobotModel(urdf);
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("junk.stl"), std::string::npos) << what;
    EXPECT_NE(what.find("referenced by " + urdf.string()), std::string::npos) << what;
    EXPECT_NE(what.find("<link name=\"l1\"> <visual>"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace twin
