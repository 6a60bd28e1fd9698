// `twin simulate` and the rope calibration stage end to end on a hand-made twin folder (a two-link
// robot, one dynamic harness hanging between a clamp under the base and one under the arm, a
// floor of environment points): ropes.json against forward kinematics of the program (clamped
// ends), strain, byte-identical reruns, bad input as exit 2 with one line, and twin.json's
// sim_to_scan after calibration.
// joint_values.h (through program.h) names a parameter si_value, which <signal.h> (pulled in by
// gtest and sys/wait.h) defines as a macro: our headers come first.
#include "twin/core/program.h"
#include "twin/core/time_parameterization.h"
#include "sim/catenary.h"
#include "twin/app/internal/rope_calibration_stage.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/kinematics.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_paths.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int status;
  std::string out, err;
};

// `twin simulate ARGS`.
CommandRun twinRun(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = twinBinary().string() + " simulate " + args + " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readFileBytes(out), readFileBytes(err)};
}

const char* kUrdf = R"(<robot name="two_link">
  <link name="world"/>
  <link name="base"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <joint name="world_to_base" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 1"/></joint>
  <link name="arm"><collision><origin xyz="0.3 0 0"/><geometry><box size="0.6 0.08 0.08"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.15"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
</robot>
)";

Eigen::Isometry3d clampDown(const Eigen::Vector3d& p) {
  return Eigen::Translation3d(p) * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY());
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The twin folder; returns the program file.
fs::path makeTwin(const fs::path& dir) {
  writeText(dir / "robot_twin.urdf", kUrdf);
  writeText(dir / "p1.yaml", "program: p1\nrobot: r1\nsteps:\n  - ptp: {j1: 60}\n  - ptp: {j1: -20}\n    velocity: 0.5\n");
  writeText(dir / "bad_joint.yaml", "program: bad\nsteps:\n  - ptp: {joint_zz: 10}\n");
  PointCloud floor;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) floor.positions.emplace_back(-1.0f + 0.02f * i, -1.0f + 0.02f * j, 0.01f);
  writePointCloud(dir / "environment.ply", floor);

  app::TwinDescription t;
  t.cell = "hand_made";
  t.cell_file = dir / "cell.yaml";
  t.robots.push_back({"r1", dir / "robot_twin.urdf", "robot_twin.urdf",
                      Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1)), {{"j1", 0.0, true}}, {}, true});
  const Eigen::Isometry3d base = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1));
  const Eigen::Isometry3d arm = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.15));
  t.clamps.push_back({"c1", "r1", "base", "ring_clamp_50", clampDown({0, 0, -0.12}), base * clampDown({0, 0, -0.12})});
  t.clamps.push_back({"c2", "r1", "arm", "ring_clamp_50", clampDown({0.55, 0, -0.06}), arm * clampDown({0.55, 0, -0.06})});
  app::TwinHarness h;
  h.id = 3;
  h.kind = "dynamic";
  h.reconstructed = true;
  h.robot = "r1";
  h.parent_links = {"base", "arm"};
  h.clamps = {"c1", "c2"};
  h.frame = {"r1", "base", base};
  h.length_m = 1.2;
  app::TwinBranch b;
  b.centerline = sim::Catenary::between(Eigen::Vector3d(0, 0, 0.88), Eigen::Vector3d(0.55, 0, 1.09), 1.2).sample(60);
  double s = 0.0;
  for (std::size_t i = 0; i < b.centerline.size(); ++i) {
    if (i) s += (b.centerline[i] - b.centerline[i - 1]).norm();
    b.radius.push_back(0.015);
    b.interpolated.push_back(false);
    b.arc_length_m.push_back(s);
  }
  h.branches.push_back(b);
  h.ends = {b.centerline.front(), b.centerline.back()};
  t.harnesses.push_back(h);
  t.environment.count = floor.positions.size();
  t.programs.push_back({"p1", "r1", dir / "p1.yaml"});
  writeText(dir / "twin.json", app::twinJson(t));
  return dir / "p1.yaml";
}

TEST(SimulateCommand, WritesRopesFollowingTheClamps) {
  const fs::path dir = scratchDir();
  makeTwin(dir);
  const CommandRun run = twinRun(dir.string() + " --program p1 --out " + (dir / "out").string(), dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string bytes = readFileBytes(dir / "out" / "ropes.json");
  const nlohmann::json j = nlohmann::json::parse(bytes);
  EXPECT_EQ(j["program"], "p1");
  EXPECT_EQ(j["robot"], "r1");
  EXPECT_DOUBLE_EQ(j["report_rate_hz"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(j["bend_radius_limit_m"].get<double>(), 0.3);
  const std::vector<double> times = j["times_s"].get<std::vector<double>>();
  ASSERT_GT(times.size(), 50u);
  EXPECT_DOUBLE_EQ(times.back(), j["duration_s"].get<double>());
  ASSERT_EQ(j["ropes"].size(), 1u);
  const auto& rope = j["ropes"][0];
  EXPECT_EQ(rope["harness_id"], 3);
  EXPECT_EQ(rope["clamps"], nlohmann::json::array({"c1", "c2"}));
  const int nodes = rope["nodes"];
  EXPECT_EQ(rope["radius_m"].size(), std::size_t(nodes));
  ASSERT_EQ(rope["positions"].size(), times.size());
  EXPECT_LT(std::abs(rope["max_strain"].get<double>()), 0.02);
  // Oracle: the program's trajectory through forward kinematics of the URDF, clamp points.
  const RobotModel robot = loadRobotModel(dir / "robot_twin.urdf");
  const Trajectory traj = programTrajectory(loadProgram(dir / "p1.yaml", robot), robot, {0.004}, Eigen::VectorXd::Zero(1));
  double worst = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::vector<double> x = rope["positions"][k].get<std::vector<double>>();
    ASSERT_EQ(x.size(), std::size_t(3 * nodes));
    const auto T = forwardKinematics(robot, Eigen::Isometry3d::Identity(), traj.sample(times[k]));
    const Eigen::Vector3d a = (T[robot.linkIndex("base")] * clampDown({0, 0, -0.12})).translation();
    const Eigen::Vector3d b = (T[robot.linkIndex("arm")] * clampDown({0.55, 0, -0.06})).translation();
    worst = std::max(worst, (Eigen::Vector3d(x[0], x[1], x[2]) - a).norm());
    worst = std::max(worst, (Eigen::Vector3d(x[3 * nodes - 3], x[3 * nodes - 2], x[3 * nodes - 1]) - b).norm());
  }
  EXPECT_LT(worst, 1e-6);
  // Same input, same bytes.
  const CommandRun again = twinRun(dir.string() + " --program " + (dir / "p1.yaml").string() + " --out " + (dir / "out2").string(), dir);
  ASSERT_EQ(again.status, 0) << again.err;
  nlohmann::json j2 = nlohmann::json::parse(readFileBytes(dir / "out2" / "ropes.json"));
  j2["program_file"] = j["program_file"];
  EXPECT_EQ(j2["ropes"], j["ropes"]);  // by file: same trajectory
  const CommandRun third = twinRun(dir.string() + " --program p1 --out " + (dir / "out3").string(), dir);
  ASSERT_EQ(third.status, 0) << third.err;
  EXPECT_EQ(readFileBytes(dir / "out3" / "ropes.json"), bytes);
}

void expectOneLineExit2(const CommandRun& r) {
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_EQ(r.err.rfind("twin: error: ", 0), 0u) << r.err;
}

TEST(SimulateCommand, BadInputIsExit2WithOneLine) {
  const fs::path dir = scratchDir();
  fs::create_directories(dir / "empty");
  expectOneLineExit2(twinRun((dir / "empty").string() + " --program p1 --out " + (dir / "o").string(), dir));
  makeTwin(dir);
  const CommandRun unknown = twinRun(dir.string() + " --program nope --out " + (dir / "o").string(), dir);
  expectOneLineExit2(unknown);
  EXPECT_NE(unknown.err.find("nope"), std::string::npos);
  const CommandRun joints = twinRun(dir.string() + " --program " + (dir / "bad_joint.yaml").string() + " --out " + (dir / "o").string(), dir);
  expectOneLineExit2(joints);
  EXPECT_NE(joints.err.find("joint_zz"), std::string::npos) << joints.err;
  EXPECT_FALSE(fs::exists(dir / "o" / "ropes.json"));
}

TEST(RopeCalibrationStage, WritesSimToScanIntoTwinJson) {
  const fs::path dir = scratchDir();
  makeTwin(dir);
  sim::RopeCalibrationParams p;
  p.stiffness_evaluations = 4;
  p.length_evaluations = 2;
  const app::RopeCalibrationStageResult res = app::calibrateTwinRopes(dir, p);
  ASSERT_EQ(res.harnesses.size(), 1u);
  const app::TwinDescription t = app::readTwin(dir);
  ASSERT_TRUE(t.harnesses[0].sim_to_scan.has_value());
  const app::TwinSimToScan& s = *t.harnesses[0].sim_to_scan;
  std::cout << "[ measured ] sim to scan: mean " << s.mean_over_radius << " max " << s.max_over_radius << " radii, EI "
            << s.bending_stiffness_Nm2 << ", L " << s.rest_length_m << " (before: mean "
            << res.harnesses[0].result.initial.mean_over_radius << ")\n";
  EXPECT_LE(s.mean_over_radius, 1.0);
  EXPECT_LE(s.mean_over_radius, res.harnesses[0].result.initial.mean_over_radius);
  EXPECT_GT(s.bending_stiffness_Nm2, 0.0);
  EXPECT_NEAR(s.rest_length_m, 1.2, 0.025);
  EXPECT_EQ(s.mean_over_radius, res.harnesses[0].result.calibrated.mean_over_radius);
}

}  // namespace
}  // namespace twin::test
