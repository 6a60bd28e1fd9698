// The `twin` command on bad input: exit status 2, one line on stderr naming the file and the place,
// and no output file (DESIGN.md, "Errors"). The readers' own tests cover the cases in depth; this
// checks that the command keeps the promise end to end.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_paths.h"
#include "twin/core/point_io.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::string args;        // after `twin`
  std::string message;     // a part of the one-line error
  fs::path must_not_exist;  // output that must not appear (may be empty)
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(CliBadInput, ExitTwoWithOneLineAndNoOutput) {
  const fs::path dir = scratchDir();
  // A valid binary PLY, then a copy cut in the middle of a record.
  PointCloud cloud;
  for (int i = 0; i < 100; ++i) cloud.positions.emplace_back(float(i), 0.5f * float(i), 1.0f);
  writePointCloud(dir / "good.ply", cloud);
  const std::string good = readFileBytes(dir / "good.ply");
  write(dir / "truncated.ply", good.substr(0, good.size() - 7));
  write(dir / "overflow.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999999999\n"
                              "property float x\nproperty float y\nproperty float z\nend_header\n");
  write(dir / "ptx_rows.ptx", "2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
                              "1 1 1 0.5\n2 2 2 0.5\n3 3 3 0.5\n");
  const std::string urdf_head = "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n";
  write(dir / "no_parent.urdf", urdf_head + "  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"zz\"/>\n"
                                            "    <child link=\"b\"/>\n  </joint>\n</robot>\n");
  write(dir / "escape.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n    <visual><geometry><mesh filename=\"../../etc/x.stl\"/>"
                             "</geometry></visual>\n  </link>\n</robot>\n");
  write(dir / "robot.urdf", urdf_head + "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"a\"/>\n"
                                        "    <child link=\"b\"/>\n    <axis xyz=\"0 0 1\"/>\n"
                                        "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n  </joint>\n</robot>\n");
  write(dir / "unknown_joint.csv", "time,j1,j9\n0,0,0\n1,0.1,0\n");
  write(dir / "backwards.csv", "time,j1\n0,0\n1,0.1\n0.5,0.2\n");
  write(dir / "outside.yaml", "program: p\nsteps:\n  - ptp: {j1: 80}\n");

  const std::vector<Case> cases = {
      {"truncated binary PLY", "convert " + (dir / "truncated.ply").string() + " " + (dir / "o1.xyz").string(),
       "truncated.ply:", dir / "o1.xyz"},
      {"PLY count overflowing", "convert " + (dir / "overflow.ply").string() + " " + (dir / "o2.xyz").string(),
       "overflow.ply:line 3", dir / "o2.xyz"},
      {"PTX rows x cols not matching", "convert " + (dir / "ptx_rows.ptx").string() + " " + (dir / "o3.ply").string(),
       "ptx_rows.ptx:", dir / "o3.ply"},
      {"output equal to the input", "convert " + (dir / "good.ply").string() + " " + (dir / "good.ply").string(),
       "good.ply", {}},
      {"output on a full disk", "convert " + (dir / "good.ply").string() + " /dev/full", "/dev/full", {}},
      {"URDF with a missing parent", "info " + (dir / "no_parent.urdf").string(), "no_parent.urdf:line 5", {}},
      {"mesh path escaping its root", "info " + (dir / "escape.urdf").string(), "escape.urdf:line 3", {}},
      {"unknown joint in a program", "info " + (dir / "unknown_joint.csv").string() + " --robot " + (dir / "robot.urdf").string(),
       "unknown_joint.csv:line 1", {}},
      {"non-monotonic time", "info " + (dir / "backwards.csv").string() + " --robot " + (dir / "robot.urdf").string(),
       "backwards.csv:line 4", {}},
      {"joint target outside its limits", "info " + (dir / "outside.yaml").string() + " --robot " + (dir / "robot.urdf").string(),
       "outside.yaml:line 3", {}},
  };
  for (const Case& c : cases) {
    const fs::path err = dir / "stderr.txt";
    const std::string cmd = twinBinary().string() + " " + c.args + " 2> " + err.string() + " > /dev/null";
    const int rc = std::system(cmd.c_str());
    const std::string msg = readFileBytes(err);
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2) << c.name << ": " << msg;
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << c.name << ": " << msg;
    if (!c.must_not_exist.empty()) EXPECT_FALSE(fs::exists(c.must_not_exist)) << c.name;
  }
  // Nothing but the inputs and stderr.txt: no temporaries left behind.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(readFileBytes(dir / "good.ply"), good);  // the input survived "output equal to the input"
}

}  // namespace
}  // namespace twin::test
