// `twin synth` end to end on a small virtual cell: determinism (same seed, any thread count ->
// same bytes), truth consistent with an independent re-computation (FK + closest points), and bad
// cells refused with the YAML line and no output.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_paths.h"
#include "twin/core/closest_point.h"
#include "twin/core/kinematics.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int status;
  std::string err;
};

CommandRun runTwin(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = twinBinary().string() + " " + args + " 2> " + err.string() + " > /dev/null";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readFileBytes(err)};
}

// A compact cell on the demo robot: floor, a static pack on the upper arm, a short dynamic pack
// across the elbow, one coarse station. `extra` is appended (to break it in the bad-input tests).
std::string smallCell(const std::string& replace_from = "", const std::string& replace_to = "") {
  std::string y = R"(cell: small
seed: 7
robots:
  - name: r1
    urdf: )" + (sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string() + R"(
    base: {xyz: [0.05, 0, 0], rpy_deg: [0, 0, 3]}
truth:
  r1:
    joints_deg: {joint_a1: 10, joint_a2: -10, joint_a3: 15, joint_a4: 20, joint_a5: -30, joint_a6: 40}
clamps:
  - {name: c1, robot: r1, link: link_2, model: ring_clamp_50, pose: {xyz: [-0.209, -0.23, 0.95], rpy_deg: [0, -90, 0]}}
  - {name: c2, robot: r1, link: link_3, model: ring_clamp_50, pose: {xyz: [0.30, 0.0, 0.285], rpy_deg: [0, 8.9, 0]}}
harnesses:
  - {name: arm, kind: static, robot: r1, link: link_2, radius_m: 0.025, route: [[0, -0.37, 0.3], [-0.03, -0.37, 0.9]]}
  - {name: loop, kind: dynamic, from: c1, to: c2, length_m: 1.1, radius_m: 0.025}
environment:
  - {name: floor, box: {size: [6, 6, 0.02]}, pose: {xyz: [0, 0, -0.01]}}
scanner_stations:
  - {name: s1, pose: {xyz: [3.0, -2.0, 1.5]}, look_at: [0.3, 0, 1.2], azimuth_deg: [-35, 35], elevation_deg: [-35, 30], step_deg: 0.25}
noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.3}
)";
  if (!replace_from.empty()) {
    const auto at = y.find(replace_from);
    EXPECT_NE(at, std::string::npos) << replace_from;
    if (at != std::string::npos) y.replace(at, replace_from.size(), replace_to);
  }
  return y;
}

fs::path writeCell(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "cell.yaml";
  std::ofstream(p) << text;
  return p;
}

class SynthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, possibly two at once: one folder per process.
    dir_ = fs::temp_directory_path() / "twin_tests" / ("synth_shared." + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path cell = writeCell(dir_, smallCell());
    first_ = runTwin("synth " + cell.string() + " --out " + (dir_ / "a").string(), dir_);
    second_ = runTwin("--threads 1 synth " + cell.string() + " --out " + (dir_ / "b").string(), dir_);
  }
  static fs::path dir_;
  static CommandRun first_, second_;
};
fs::path SynthTest::dir_;
CommandRun SynthTest::first_, SynthTest::second_;

TEST_F(SynthTest, WritesTheContractFiles) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  for (const char* f : {"cell.yaml", "scans/s1.ptx", "truth/state.json", "truth/labels.ply", "truth/harness.json",
                        "truth/meshes/harness_0.stl", "truth/meshes/harness_1.stl"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / "a" / f)) << f;
  }
  // The cell for twin build names the scans and robots and none of the truth.
  const std::string cell = readFileBytes(dir_ / "a" / "cell.yaml");
  EXPECT_NE(cell.find("scans/s1.ptx"), std::string::npos);
  EXPECT_EQ(cell.find("truth"), cell.find("truth of this cell"));  // only in the header comment
  EXPECT_EQ(cell.find("joints_deg"), std::string::npos);
  EXPECT_EQ(cell.find("harnesses"), std::string::npos);
}

TEST_F(SynthTest, SameSeedSameBytesWithAnyThreadCount) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  ASSERT_EQ(second_.status, 0) << second_.err;
  for (const char* f : {"cell.yaml", "scans/s1.ptx", "truth/state.json", "truth/labels.ply", "truth/harness.json",
                        "truth/meshes/harness_1.stl"}) {
    EXPECT_EQ(readFileBytes(dir_ / "a" / f), readFileBytes(dir_ / "b" / f)) << f;
  }
  const CommandRun other = runTwin("synth " + (dir_ / "cell.yaml").string() + " --seed 8 --out " + (dir_ / "c").string(), dir_);
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_NE(readFileBytes(dir_ / "a" / "scans/s1.ptx"), readFileBytes(dir_ / "c" / "scans/s1.ptx"));
}

TEST_F(SynthTest, TruthAgreesWithAnIndependentPosing) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  const auto state = nlohmann::json::parse(readFileBytes(dir_ / "a" / "truth/state.json"));
  ASSERT_EQ(state["robots"].size(), 1u);
  EXPECT_NEAR(state["robots"][0]["joints"]["joint_a3"]["deg"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(state["robots"][0]["base"]["xyz"][0].get<double>(), 0.05, 1e-12);  // truth base = robots[].base

  const RobotModel robot = loadRobotModel(sourceDir() / "assets/robots/ht_r6/ht_r6.urdf");
  Eigen::VectorXd q(6);
  const double d = M_PI / 180;
  q << 10 * d, -10 * d, 15 * d, 20 * d, -30 * d, 40 * d;
  Eigen::Isometry3d base = Eigen::Translation3d(0.05, 0, 0) * Eigen::AngleAxisd(3 * d, Eigen::Vector3d::UnitZ());
  const auto T = forwardKinematics(robot, base, q);
  const PointCloud labels = readPointCloud(dir_ / "a" / "truth/labels.ply");
  ASSERT_TRUE(labels.hasLabels());
  ASSERT_TRUE(labels.hasInstances());
  ASSERT_TRUE(labels.hasGridIndex());
  int link_points = 0, checked = 0, harness_points = 0;
  double worst = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels.label[i] == int(PointLabel::kStaticHarness) || labels.label[i] == int(PointLabel::kDynamicHarness)) ++harness_points;
    if (labels.label[i] != int(PointLabel::kLink)) continue;
    ++link_points;
    if (link_points % 50 != 0) continue;
    const int link = labels.instance[i] % 1000;
    ASSERT_GE(link, 0);
    ASSERT_LT(link, int(robot.links.size()));
    const Eigen::Vector3d p_link = T[std::size_t(link)].inverse() * labels.positions[i].cast<double>();
    worst = std::max(worst, closestPointOnMesh(p_link, robot.links[std::size_t(link)].visual.mesh).distance);
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(harness_points, 100);
  // Range noise here is under 2 mm (1 sigma at ~4 m); 5 sigma bounds every point.
  EXPECT_LT(worst, 0.01);

  const auto harness = nlohmann::json::parse(readFileBytes(dir_ / "a" / "truth/harness.json"));
  ASSERT_EQ(harness["harnesses"].size(), 2u);
  const auto& loop = harness["harnesses"][1];
  EXPECT_EQ(loop["kind"], "dynamic");
  EXPECT_NEAR(loop["length_m"].get<double>(), 1.1, 1.1 * 0.01);  // the rope keeps its length
  // Its ends sit at the clamp bore centres, which FK gives independently.
  const Eigen::Isometry3d c1 = T[std::size_t(robot.linkIndex("link_2"))] * Eigen::Translation3d(-0.209, -0.23, 0.95);
  const auto& end0 = loop["ends"][0];
  EXPECT_LT((Eigen::Vector3d(end0[0], end0[1], end0[2]) - c1.translation()).norm(), 0.002);
  const auto& arm = harness["harnesses"][0];
  EXPECT_EQ(arm["kind"], "static");
  EXPECT_EQ(arm["parent_links"][0], "link_2");
}

struct BadCell {
  const char* name;
  std::string from, to;
  const char* message;  // a part of the one-line error
};

TEST(SynthBadInput, RefusedWithTheYamlLineAndNoOutput) {
  const fs::path dir = scratchDir();
  const std::vector<BadCell> cases = {
      {"unknown robot file", "ht_r6/ht_r6.urdf", "ht_r6/missing.urdf", "cell.yaml:line 5: robots.r1.urdf"},
      {"station inside an object", "  - {name: floor,", "  - {name: hut, box: {size: [1, 1, 1]}, pose: {xyz: [3.0, -2.0, 1.5]}}\n  - {name: floor,",
       "scanner_stations.s1.pose"},
      {"harness shorter than its clamps' distance", "length_m: 1.1", "length_m: 0.3", "harnesses.loop.length_m"},
      {"harness too short to reach around the links", "length_m: 1.1", "length_m: 0.9", "pulling taut"},
      {"harness longer than physically possible", "length_m: 1.1", "length_m: 9.5", "harnesses.loop.length_m"},
      {"clamp on an unknown link", "link: link_3, model", "link: link_9, model", "cell.yaml:line 12: clamps[1].link"},
      {"static harness on an unknown link", "link: link_2, radius_m", "link: link_7, radius_m", "harnesses.arm.link"},
  };
  for (const BadCell& c : cases) {
    const fs::path cell = writeCell(dir, smallCell(c.from, c.to));
    const fs::path out = dir / "out";
    const CommandRun r = runTwin("synth " + cell.string() + " --out " + out.string(), dir);
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_EQ(e.path().filename().string().find(".out.partial"), std::string::npos) << c.name;
    }
  }
}

}  // namespace
}  // namespace twin::test
