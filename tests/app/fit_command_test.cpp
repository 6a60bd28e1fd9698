// `twin fit` end to end on cells from `twin synth` (the demo robot with its dress packs occluding
// the links, 2 mm class noise), scored by `twin eval` against the virtual scanner's truth: the
// issue's acceptance figures from rough base poses off by 0.3 m and 30 degrees of yaw without a
// joint guess. Then bad input: no scan near the rough pose, a joint guess outside the limits, a
// URDF whose mesh is missing (exit 2, one line naming the file and the place, no output).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "test_paths.h"

namespace twin {
namespace {

namespace fs = std::filesystem;

struct TwinRun {
  int status = -1;
  std::string err;
};

TwinRun runTwin(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = test::twinBinary().string() + " --quiet " + args + " > /dev/null 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, test::readFileBytes(err)};
}

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The demo cell with another truth state, the given rough base, coarser stations (test time)
// unless `demo_density`.
fs::path writeCell(const fs::path& dir, const std::string& rough_base, const std::string& truth_joints,
                   bool demo_density = false) {
  std::string yaml = test::readFileBytes(test::sourceDir() / "scenarios/demo/cell.yaml");
  yaml = replaceOnce(yaml, "../../assets/robots/ht_r6/ht_r6.urdf",
                     (test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string());
  yaml = replaceOnce(yaml, "base: {xyz: [0.12, -0.08, 0.0], rpy_deg: [0, 0, 9]}", rough_base);
  yaml = replaceOnce(yaml, "joints_deg: {joint_a1: 20, joint_a2: -25, joint_a3: 20, joint_a4: 35, joint_a5: -40, joint_a6: 60}",
                     truth_joints);
  yaml = replaceOnce(yaml, "  - {name: weld_fixture, robot: r1, file: programs/weld_fixture.yaml}\n", "");
  yaml = replaceOnce(yaml, "programs:\n", "");
  for (int i = 0; i < 3 && !demo_density; ++i) yaml = replaceOnce(yaml, "step_deg: 0.07", "step_deg: 0.16");
  const fs::path cell = dir / "cell.yaml";
  std::ofstream(cell) << yaml;
  return cell;
}

// The robot of dir/eval.json.
nlohmann::json evalRobot(const fs::path& dir) {
  return nlohmann::json::parse(test::readFileBytes(dir / "eval.json")).at("fit").at("robots").at(0);
}

// The fitted angles of dir/run/fit.json on the truth's turn: twin eval scores angles modulo a
// turn, as the scan sees them, but a wrist roll of +-350 deg fitted a turn away winds the dress
// pack round the forearm in every simulation that starts from it. The truth states of these cells
// lie within half a turn of 0, where the fit puts a multi-turn joint when it has no guess.
void expectTruthTurns(const fs::path& dir) {
  const auto robot = nlohmann::json::parse(test::readFileBytes(dir / "run/fit.json")).at("robots").at(0);
  const auto fit = robot.at("joints"), hidden = robot.at("unobservable_joints");
  const auto truth = nlohmann::json::parse(test::readFileBytes(dir / "synth/truth/state.json")).at("robots").at(0).at("joints");
  for (auto it = truth.begin(); it != truth.end(); ++it) {
    if (!it.value().contains("deg")) continue;  // a slide
    if (std::find(hidden.begin(), hidden.end(), it.key()) != hidden.end()) continue;  // not measured
    ASSERT_TRUE(fit.contains(it.key())) << it.key();
    EXPECT_LT(std::abs(fit.at(it.key()).at("deg").get<double>() - it.value().at("deg").get<double>()), 90.0) << it.key();
  }
}

struct Scores {
  double median_deg = 1e9, max_deg = 1e9, base_mm = 1e9, base_deg = 1e9;
  bool converged = false;
};

Scores fitAndEval(const fs::path& dir, const std::string& rough_base, const std::string& truth_joints,
                  bool demo_density = false) {
  const fs::path cell = writeCell(dir, rough_base, truth_joints, demo_density);
  const TwinRun synth = runTwin("synth " + cell.string() + " --out " + (dir / "synth").string(), dir);
  EXPECT_EQ(synth.status, 0) << synth.err;
  const TwinRun fit = runTwin("fit " + (dir / "synth/cell.yaml").string() + " --out " + (dir / "run").string(), dir);
  EXPECT_EQ(fit.status, 0) << fit.err;
  const TwinRun eval = runTwin("eval " + (dir / "run").string() + " --truth " + (dir / "synth/truth").string() +
                               " --json " + (dir / "eval.json").string(), dir);
  EXPECT_EQ(eval.status, 0) << eval.err;
  Scores s;
  if (!fs::exists(dir / "eval.json") || !fs::exists(dir / "run/fit.json")) return s;
  const nlohmann::json e = evalRobot(dir);
  s.median_deg = e.at("joint_error_deg").at("median").get<double>();
  s.max_deg = e.at("joint_error_deg").at("max").get<double>();
  s.base_mm = e.at("base_translation_error_mm").get<double>();
  s.base_deg = e.at("base_rotation_error_deg").get<double>();
  const auto f = nlohmann::json::parse(test::readFileBytes(dir / "run/fit.json")).at("robots").at(0);
  s.converged = f.at("converged").get<bool>();
  EXPECT_TRUE(fs::exists(dir / "run/candidates.ply"));
  expectTruthTurns(dir);
  return s;
}

void expectAcceptance(const Scores& s) {
  EXPECT_TRUE(s.converged);
  EXPECT_LE(s.median_deg, 0.1);
  EXPECT_LE(s.max_deg, 0.3);
  EXPECT_LE(s.base_mm, 2.0);
  EXPECT_LE(s.base_deg, 0.05);
}

TEST(FitCommand, DemoRobotFromRoughPoseOffByPointThreeMetresAndThirtyDegrees) {
  const fs::path dir = test::scratchDir();
  const Scores s = fitAndEval(dir, "base: {xyz: [0.25, -0.16, 0.05], rpy_deg: [0, 0, 30]}",
                              "joints_deg: {joint_a1: 20, joint_a2: -25, joint_a3: 20, joint_a4: 35, joint_a5: -40, joint_a6: 60}");
  expectAcceptance(s);
}

TEST(FitCommand, AnotherStateAndTheOppositeOffset) {
  const fs::path dir = test::scratchDir();
  const Scores s = fitAndEval(dir, "base: {xyz: [-0.2, 0.21, -0.04], rpy_deg: [0, 0, -29]}",
                              "joints_deg: {joint_a1: -35, joint_a2: -10, joint_a3: 35, joint_a4: -60, joint_a5: 55, joint_a6: -120}");
  expectAcceptance(s);
}

// The gun raised above the wrist (joint_a5 -60, with the arm turned 45 deg to the fixture), at
// the demo's scan density. The coarse search puts the wrist flip among its candidates; re-swept,
// its wrist settled at joint_a5 53 deg with the gun matching no scan point, and the refinement's
// mean cost per correspondence, blind to the gun points it no longer explained, ranked it above
// the truth (a5 off by 113 deg; 155 with seed 99). Poses are compared by the cost per scan point
// now, where an unexplained point pays the kernel's limit.
TEST(FitCommand, RaisedGunIsNotTradedForAPoseThatExplainsLessOfTheScan) {
  const fs::path dir = test::scratchDir();
  const Scores s = fitAndEval(dir, "base: {xyz: [0.12, -0.08, 0.0], rpy_deg: [0, 0, 9]}",
                              "joints_deg: {joint_a1: 45, joint_a2: -35, joint_a3: 35, joint_a4: 10, joint_a5: -60, joint_a6: 0}",
                              /*demo_density=*/true);
  expectAcceptance(s);
}

// `twin synth` of a cell, `twin fit` of the cell it writes into dir/run, `twin eval` into
// dir/eval.json.
void synthFitEvalCell(const fs::path& cell, const fs::path& dir, const std::string& options = "") {
  const TwinRun synth = runTwin("synth " + cell.string() + " --out " + (dir / "synth").string() + options, dir);
  ASSERT_EQ(synth.status, 0) << synth.err;
  const TwinRun fit = runTwin("fit " + (dir / "synth/cell.yaml").string() + " --out " + (dir / "run").string() + options, dir);
  ASSERT_EQ(fit.status, 0) << fit.err;
  const TwinRun eval = runTwin("eval " + (dir / "run").string() + " --truth " + (dir / "synth/truth").string() +
                                   " --json " + (dir / "eval.json").string(), dir);
  ASSERT_EQ(eval.status, 0) << eval.err;
}

// The issue's acceptance figures on a robot of eval.json (over the joints it scores).
void expectAcceptance(const nlohmann::json& e) {
  EXPECT_LE(e.at("joint_error_deg").at("median").get<double>(), 0.1);
  EXPECT_LE(e.at("joint_error_deg").at("max").get<double>(), 0.3);
  EXPECT_LE(e.at("base_translation_error_mm").get<double>(), 2.0);
  EXPECT_LE(e.at("base_rotation_error_deg").get<double>(), 0.05);
}

// The same for scenarios/<name>.
void synthFitEval(const std::string& name, const fs::path& dir) {
  synthFitEvalCell(test::sourceDir() / "scenarios" / name / "cell.yaml", dir);
}

// A real robot model (../shared/assets) with static packs, two stations: the acceptance figures on
// the joints the fit calls observable, and the bare flange (no tool in this cell) reported, not
// guessed.
TEST(FitCommand, KukaKr210FromItsRoughPose) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(synthFitEval("kr210", dir));
  const nlohmann::json e = evalRobot(dir);
  expectAcceptance(e);
  expectTruthTurns(dir);
  EXPECT_EQ(e.at("unobservable_joints"), nlohmann::json::array({"joint_a6"}));
}

// A robot no stage was tuned on, with a static pack on the upper arm and a dynamic one from the
// upper arm to the top of the forearm. Its forearm roll (joint_4), under that clamp and harness,
// has a broad coarse basin whose floor ripples into two dips 8 degrees apart: one answer, measured,
// not a second one that fits alike. Its wrist housing holds 300 scan points, 130 at the
// refinement's 1 cm thinning, which left joint_5 0.31 degrees off before the polish on the
// denser scan. The bare flange (joint_6) is reported, not guessed.
TEST(FitCommand, FanucM10iaFromItsRoughPose) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(synthFitEval("fanuc", dir));
  const nlohmann::json e = evalRobot(dir);
  expectAcceptance(e);
  expectTruthTurns(dir);
  EXPECT_EQ(e.at("unobservable_joints"), nlohmann::json::array({"joint_6"}));
  // The wrist housing's inliers are those of the polish: most of its 327 returns, not 130.
  const auto f = nlohmann::json::parse(test::readFileBytes(dir / "run/fit.json")).at("robots").at(0);
  EXPECT_GT(f.at("diagnostics").at("scan_points_polished").get<std::size_t>(), 0u);
  EXPECT_GT(f.at("links").at("link_5").at("inliers").get<std::size_t>(), 250u);
}

// The FANUC's foot is square: turned a quarter turn, with joint_1 turned back by as much, the robot
// looks alike. From a rough yaw 28 degrees off the truth the coarse hill climb used to walk out of
// its +-35 degree box to that look-alike (base and joint_1 both 90 degrees off); the base search
// and the yaw resolution now stay within the box around the rough pose.
TEST(FitCommand, FanucSquareFootStaysWithinTheYawBoxOfItsRoughPose) {
  const fs::path dir = test::scratchDir();
  std::string yaml = test::readFileBytes(test::sourceDir() / "scenarios/fanuc/cell.yaml");
  yaml = replaceOnce(yaml, "../../../shared/assets/robots/fanuc_m10ia/fanuc_m10ia.urdf",
                     (test::sharedAssets() / "robots/fanuc_m10ia/fanuc_m10ia.urdf").string());
  yaml = replaceOnce(yaml, "base: {xyz: [0.2, -0.15, 0], rpy_deg: [0, 0, 20]}", "base: {xyz: [-0.25, 0.2, 0], rpy_deg: [0, 0, -28]}");
  yaml = replaceOnce(yaml, "joints_deg: {joint_1: 25, joint_2: 15, joint_3: -10, joint_4: 40, joint_5: -45, joint_6: 70}",
                     "joints_deg: {joint_1: -35, joint_2: -20, joint_3: 20, joint_4: -90, joint_5: 60, joint_6: 10}");
  std::ofstream(dir / "cell.yaml") << yaml;
  ASSERT_NO_FATAL_FAILURE(synthFitEvalCell(dir / "cell.yaml", dir));
  const nlohmann::json e = evalRobot(dir);
  expectAcceptance(e);
  expectTruthTurns(dir);
  EXPECT_EQ(e.at("unobservable_joints"), nlohmann::json::array({"joint_6"}));
}

// The FANUC M-10iA on a 3.2 m linear track, a prismatic seventh axis (robots in car plants often
// stand on one): the carriage found to a fraction of a millimetre, and the small wrist refined to
// its minimum. Its joint_5 holds 3e-5 of the mean of the normal equations' diagonal (observability
// 0.13): a damping floor relative to that mean damped it thirty-fold, and its steps crawled below
// the convergence tolerance 1 degree short, reported as measured.
TEST(FitCommand, FanucOnALinearTrack) {
  const fs::path dir = test::scratchDir();
  const fs::path fanuc = test::sharedAssets() / "robots/fanuc_m10ia";
  std::string urdf = test::readFileBytes(fanuc / "fanuc_m10ia.urdf");
  // The meshes stay in ../shared, found through a package root.
  const std::string relative = "filename=\"meshes/", package = "filename=\"package://fanuc_m10ia/meshes/";
  for (std::size_t at = 0; (at = urdf.find(relative, at)) != std::string::npos; at += package.size())
    urdf.replace(at, relative.size(), package);
  const std::string track = R"(
  <link name="track">
    <visual><origin xyz="0 0 0.1"/><geometry><box size="4.0 0.5 0.2"/></geometry></visual>
  </link>
  <link name="carriage">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.6 0.6 0.1"/></geometry></visual>
  </link>
  <joint name="rail" type="prismatic">
    <parent link="track"/><child link="carriage"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="0" velocity="1.0"/>
  </joint>
  <joint name="carriage-base_link" type="fixed">
    <parent link="carriage"/><child link="base_link"/><origin xyz="0 0 0.1"/>
  </joint>)";
  const auto robot_tag = urdf.find('>', urdf.find("<robot"));
  ASSERT_NE(robot_tag, std::string::npos);
  urdf.insert(robot_tag + 1, track);
  std::ofstream(dir / "track_fanuc.urdf") << urdf;
  std::string yaml = test::readFileBytes(test::sourceDir() / "scenarios/fanuc/cell.yaml");
  yaml = replaceOnce(yaml, "../../../shared/assets/robots/fanuc_m10ia/fanuc_m10ia.urdf", (dir / "track_fanuc.urdf").string());
  yaml = replaceOnce(yaml, "base: {xyz: [0.2, -0.15, 0], rpy_deg: [0, 0, 20]}", "base: {xyz: [0.15, 0.1, 0], rpy_deg: [0, 0, 8]}");
  yaml = replaceOnce(yaml, "joints_deg: {joint_1: 25,", "joints_deg: {rail: 700, joint_1: 25,");
  std::ofstream(dir / "cell.yaml") << yaml;
  ASSERT_NO_FATAL_FAILURE(synthFitEvalCell(dir / "cell.yaml", dir, " --package-path " + fanuc.parent_path().string()));
  const nlohmann::json e = evalRobot(dir);
  expectAcceptance(e);
  expectTruthTurns(dir);
  EXPECT_EQ(e.at("unobservable_joints"), nlohmann::json::array({"joint_6"}));
  EXPECT_LE(std::abs(e.at("joint_error_mm").at("per_joint").at("rail").get<double>()), 1.0);
}

// The demo robot seen from one station behind a fence and a pillar (5 mm noise). Its base says
// little on its own, so the true base pose ranks low among the base poses and only the chain it
// carries tells (3 base candidates put the fit 0.7 m off); and its wrist, half hidden, scores the
// flipped solution (a4 + 180, -a5, a6 + 180) best in the coarse search, which no single-joint
// sweep leaves. The base, mostly behind the fence, scores its hidden samples alike at every yaw,
// so its yaw dip is below 5 % of the score, yet ten times the profile's noise: the yaw is measured,
// not traded against a1. The issue's acceptance holds on every joint.
TEST(FitCommand, DemoBehindAFenceFromOneStationFindsBaseYawAndWrist) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(synthFitEval("demo_occluded", dir));
  expectTruthTurns(dir);
  const nlohmann::json e = evalRobot(dir);
  EXPECT_LE(e.at("base_translation_error_mm").get<double>(), 2.0);
  EXPECT_LE(e.at("base_rotation_error_deg").get<double>(), 0.05);
  const auto per_joint = e.at("joint_error_deg").at("per_joint");
  for (const char* j : {"joint_a1", "joint_a2", "joint_a3", "joint_a4", "joint_a5", "joint_a6"}) {
    ASSERT_TRUE(per_joint.contains(j)) << j << " reported unobservable: " << e.dump();
    EXPECT_LE(std::abs(per_joint.at(j).get<double>()), 0.3) << j;
  }
  EXPECT_LE(e.at("joint_error_deg").at("median").get<double>(), 0.1);
}

// The UR10 stands on a round base: its yaw and the shoulder pan trade against each other, and no
// dip in the yaw profile tells them apart (its best turn lies at the end of the sweep). The fit
// reports both as not measured, and the arm above them is still right.
TEST(FitCommand, Ur10RoundBaseReportsItsYawTradedAgainstThePan) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(synthFitEval("ur10", dir));
  const auto f = nlohmann::json::parse(test::readFileBytes(dir / "run/fit.json")).at("robots").at(0);
  EXPECT_FALSE(f.at("base_yaw_observable").get<bool>());
  const auto hidden = f.at("unobservable_joints");
  EXPECT_EQ(std::count(hidden.begin(), hidden.end(), "shoulder_pan_joint"), 1) << hidden.dump();
  const nlohmann::json e = evalRobot(dir);
  EXPECT_LE(e.at("base_translation_error_mm").get<double>(), 2.0);
  EXPECT_LE(e.at("joint_error_deg").at("max").get<double>(), 0.3);
}

void expectBadInput(const TwinRun& r, const std::string& pattern, const fs::path& out) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(pattern))) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out / "fit.json"));
  EXPECT_FALSE(fs::exists(out / "candidates.ply"));
}

// A small synthesized cell in the test's own folder (ctest runs every test in its own process, in
// parallel, so nothing is shared between them), and a variant of its cell file. Without the dress
// packs: the bad input these tests give is refused before any harness matters, and settling the
// packs' ropes would be most of the synth's time.
fs::path smallCell(const fs::path& dir) {
  const fs::path d = dir / "small";
  fs::create_directories(d);
  std::string yaml = test::readFileBytes(writeCell(d, "base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}",
                                                   "joints_deg: {joint_a1: 0, joint_a2: -30, joint_a3: 30, joint_a4: 0, joint_a5: 20, joint_a6: 0}"));
  for (int i = 0; i < 3; ++i) yaml = replaceOnce(yaml, "step_deg: 0.16", "step_deg: 0.5");
  const auto packs = yaml.find("\nharnesses:\n"), after = yaml.find("\nenvironment:\n");
  EXPECT_TRUE(packs != std::string::npos && after != std::string::npos && packs < after);
  if (packs != std::string::npos && after != std::string::npos && packs < after) yaml.erase(packs, after - packs);
  std::ofstream(d / "cell.yaml") << yaml;
  const TwinRun r = runTwin("synth " + (d / "cell.yaml").string() + " --out " + (d / "synth").string(), d);
  EXPECT_EQ(r.status, 0) << r.err;
  return d / "synth";
}

fs::path variant(const fs::path& dir, const std::string& from, const std::string& to) {
  const fs::path synth = smallCell(dir);
  const std::string yaml = replaceOnce(test::readFileBytes(synth / "cell.yaml"), from, to);
  const fs::path cell = synth / "variant_cell.yaml";
  std::ofstream(cell) << yaml;
  return cell;
}

TEST(FitCommand, NoScanNearTheRoughPoseIsBadInputNamingTheRobotLine) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = variant(dir, "base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}", "base: {xyz: [40, 0, 0], rpy_deg: [0, 0, 0]}");
  const TwinRun r = runTwin("fit " + cell.string() + " --out " + (dir / "run").string(), dir);
  expectBadInput(r, "variant_.*\\.yaml.*line [0-9]+.*robots\\.r1\\.base.*0 scan points", dir / "run");
}

TEST(FitCommand, JointGuessOutsideItsLimitsIsBadInput) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = variant(dir, "base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}",
                                "base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}\n    joint_guess_deg: {joint_a2: 400}");
  const TwinRun r = runTwin("fit " + cell.string() + " --out " + (dir / "run").string(), dir);
  expectBadInput(r, "variant_.*\\.yaml.*line [0-9]+.*joint_a2", dir / "run");
}

TEST(FitCommand, UrdfWithAMissingMeshIsBadInput) {
  const fs::path dir = test::scratchDir();
  const fs::path robot_dir = dir / "robot";
  fs::create_directories(robot_dir);
  const fs::path src = test::sourceDir() / "assets/robots/ht_r6";
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    const fs::path rel = fs::relative(e.path(), src);
    if (e.is_directory()) fs::create_directories(robot_dir / rel);
    else if (rel.filename() != "link_3.stl") fs::copy_file(e.path(), robot_dir / rel);
  }
  const fs::path synth = smallCell(dir);
  const std::string yaml = std::regex_replace(test::readFileBytes(synth / "cell.yaml"), std::regex("urdf: [^\n]*"),
                                              "urdf: " + (robot_dir / "ht_r6.urdf").string());
  const fs::path cell = synth / "variant_cell.yaml";
  std::ofstream(cell) << yaml;
  const TwinRun r = runTwin("fit " + cell.string() + " --out " + (dir / "run").string(), dir);
  expectBadInput(r, "variant_.*\\.yaml.*line [0-9]+.*robots\\.r1\\.urdf.*link_3", dir / "run");
}

TEST(FitCommand, UnknownFitParameterIsBadInput) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = variant(dir, "robots:\n", "stages:\n  fit: {beam_widht: 4}\nrobots:\n");
  const TwinRun r = runTwin("fit " + cell.string() + " --out " + (dir / "run").string(), dir);
  expectBadInput(r, "variant_.*\\.yaml.*line [0-9]+.*beam_widht", dir / "run");
}

}  // namespace
}  // namespace twin
