#include "twin/core/cell_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include <cmath>
#include <fstream>
#include <string>

#include "motion_test_support.h"
#include "test_paths.h"

namespace twin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::inputErrorOf;

constexpr double kDeg = M_PI / 180.0;

const char* kCell = R"(cell: demo
seed: 42
safety_margin_m: 0.07
scans: [scans/station_1.ptx, /abs/station_2.ptx]
crop: {min: [-3, -3, -0.1], max: [3, 3, 3]}
robots:
  - name: r1
    urdf: ../../assets/robots/r/r.urdf
    base: {xyz: [1, 2, 0.5], rpy_deg: [0, 0, 90]}
    joint_guess_deg: {a1: 10, e1: 250}
  - name: r2
    urdf: r2.urdf
clamps:
  - name: c1
    robot: r1
    link: link_2
    model: ring_clamp_50
    pose: {xyz: [0.1, 0, 0.05], rpy_deg: [90, 0, 0]}
  - name: c2
    robot: r2
    link: slide
    model: clamps/custom.yaml
programs:
  - name: p1
    file: programs/p1.yaml
    robot: r1
  - name: p2
    file: programs/p2.CSV
    robot: r2
stages:
  fit: {max_iterations: 50, robust: true, method: gicp, weights: [1, 0.5]}
  segmentation:
    link_distance: 0.03
environment:
  - {box: [1, 1, 1]}
truth:
  joints_deg: {a1: 3}
)";

TEST(CellConfig, ParsesTheDocumentedSchema) {
  const fs::path file = "/data/cells/demo/cell.yaml";
  const CellConfig cell = parseCellConfig(kCell, file);
  EXPECT_EQ(cell.file, file);
  EXPECT_EQ(cell.folder, "/data/cells/demo");
  EXPECT_EQ(cell.name, "demo");
  EXPECT_EQ(cell.seed, 42u);
  EXPECT_EQ(cell.safety_margin_m, 0.07);
  ASSERT_EQ(cell.scans.size(), 2u);
  EXPECT_EQ(cell.scans[0].file, "/data/cells/demo/scans/station_1.ptx");
  EXPECT_EQ(cell.scans[1].file, "/abs/station_2.ptx");
  EXPECT_EQ(cell.scans[1].line, 4);
  ASSERT_TRUE(cell.crop);
  EXPECT_EQ(cell.crop->min, Eigen::Vector3d(-3, -3, -0.1));
  EXPECT_EQ(cell.crop->max, Eigen::Vector3d(3, 3, 3));

  ASSERT_EQ(cell.robots.size(), 2u);
  const RobotConfig& r1 = cell.robots[0];
  EXPECT_EQ(r1.name, "r1");
  EXPECT_EQ(r1.urdf, "/data/assets/robots/r/r.urdf");
  EXPECT_EQ(r1.urdf_line, 8);
  EXPECT_EQ(r1.line, 7);
  // yaw 90 deg about z: x -> y. Checked on a point: (1, 0, 0) -> (0, 1, 0) + (1, 2, 0.5).
  EXPECT_LT((r1.base * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 0.5)).norm(), 1e-12);
  ASSERT_TRUE(r1.has_joint_guess);
  ASSERT_EQ(r1.joint_guess_deg.size(), 2u);
  EXPECT_EQ(r1.joint_guess_deg[1].joint, "e1");
  EXPECT_EQ(r1.joint_guess_deg[1].value, 250.0);
  EXPECT_EQ(r1.joint_guess_deg[1].line, 10);
  EXPECT_FALSE(cell.robots[1].has_joint_guess);
  EXPECT_TRUE(cell.robots[1].base.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(cell.robotIndex("r2"), 1);
  EXPECT_EQ(cell.robotIndex("r3"), -1);

  ASSERT_EQ(cell.clamps.size(), 2u);
  EXPECT_EQ(cell.clamps[0].model, "ring_clamp_50");
  EXPECT_TRUE(cell.clamps[0].model_file.empty());  // a name, looked up in assets/clamps
  EXPECT_EQ(cell.clamps[1].model_file, "/data/cells/demo/clamps/custom.yaml");
  EXPECT_EQ(cell.clamps[0].link_line, 16);
  // roll 90 deg about x: y -> z.
  EXPECT_LT((cell.clamps[0].pose * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(0.1, 0, 1.05)).norm(),
            1e-12);

  ASSERT_EQ(cell.programs.size(), 2u);
  EXPECT_EQ(cell.programs[0].format, ProgramConfig::Format::kYaml);
  EXPECT_EQ(cell.programs[1].format, ProgramConfig::Format::kCsv);
  EXPECT_EQ(cell.programs[1].file, "/data/cells/demo/programs/p2.CSV");
  EXPECT_EQ(cell.programs[1].robot, "r2");

  ASSERT_NE(cell.extension("environment"), nullptr);
  EXPECT_TRUE(cell.extension("environment")->isSequence());
  EXPECT_EQ(cell.extension("truth")->at("joints_deg").at("a1").asDouble(), 3.0);
  EXPECT_EQ(cell.extension("truth")->at("joints_deg").at("a1").line, 37);
  EXPECT_EQ(cell.extension("noise"), nullptr);
}

TEST(CellConfig, RollPitchYawFollowsUrdf) {
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll); compared with matrices written out by hand.
  const double r = 0.3, p = -0.7, y = 1.9;
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  Ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  Rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  const CellConfig cell = parseCellConfig(
      "cell: c\nrobots:\n  - name: r\n    urdf: r.urdf\n    base: {rpy_deg: [" +
          std::to_string(r / kDeg) + ", " + std::to_string(p / kDeg) + ", " +
          std::to_string(y / kDeg) + "]}\n",
      "c.yaml");
  EXPECT_LT((cell.robots[0].base.linear() - Rz * Ry * Rx).norm(), 1e-6);
}

TEST(CellConfig, DefaultsAndTheOneRobotProgram) {
  const CellConfig cell = parseCellConfig(
      "cell: c\nrobots: [{name: r, urdf: r.urdf}]\nprograms: [{name: p, file: p.yml}]\n",
      "rel/c.yaml");
  EXPECT_EQ(cell.seed, 0u);
  EXPECT_EQ(cell.safety_margin_m, 0.05);
  EXPECT_TRUE(cell.scans.empty());
  EXPECT_FALSE(cell.crop);
  EXPECT_EQ(cell.robots[0].urdf, "rel/r.urdf");
  EXPECT_EQ(cell.programs[0].robot, "r");
  EXPECT_TRUE(cell.stage("fit").empty());
  EXPECT_EQ(cell.stage("fit").getDouble("x", 2.5), 2.5);
}

TEST(StageParams, TypedGettersDefaultsAndKnownKeys) {
  const CellConfig cell = parseCellConfig(kCell, "cell.yaml");
  const StageParams fit = cell.stage("fit");
  EXPECT_EQ(fit.stage(), "fit");
  EXPECT_EQ(fit.getInt("max_iterations", 7), 50);
  EXPECT_EQ(fit.getDouble("max_iterations", 7), 50.0);
  EXPECT_TRUE(fit.getBool("robust", false));
  EXPECT_EQ(fit.getString("method", "icp"), "gicp");
  EXPECT_EQ(fit.getDoubles("weights", {}), (std::vector<double>{1, 0.5}));
  EXPECT_EQ(fit.getDouble("tolerance", 1e-3), 1e-3);
  EXPECT_EQ(fit.line("robust"), 31);
  EXPECT_EQ(fit.keyLine(), 31);
  EXPECT_NO_THROW(fit.checkKnownKeys({"max_iterations", "robust", "method", "weights", "extra"}));
  EXPECT_EQ(cell.stage("segmentation").getDouble("link_distance", 0), 0.03);

  const InputError typo =
      inputErrorOf([&] { cell.stage("segmentation").checkKnownKeys({"link_dist"}); });
  EXPECT_EQ(typo.file(), "cell.yaml");
  EXPECT_EQ(typo.where(), "line 33");
  EXPECT_EQ(typo.field(), "stages.segmentation.link_distance");
  EXPECT_THAT(typo.what(), HasSubstr("link_dist"));

  const InputError wrong_type = inputErrorOf([&] { fit.getInt("method", 0); });
  EXPECT_EQ(wrong_type.where(), "line 31");
  EXPECT_EQ(wrong_type.field(), "stages.fit.method");
  EXPECT_THROW(fit.getBool("max_iterations", false), InputError);
  EXPECT_THROW(fit.getInt("weights", 0), InputError);
  const InputError range = fit.error("max_iterations", "at most 10", "50");
  EXPECT_EQ(range.where(), "line 31");

  const InputError stage = inputErrorOf([&] { cell.checkKnownStages({"fit", "segment"}); });
  EXPECT_EQ(stage.where(), "line 32");
  EXPECT_EQ(stage.field(), "stages.segmentation");
  EXPECT_NO_THROW(cell.checkKnownStages({"fit", "segmentation", "export"}));
}

struct BadCell {
  const char* name;
  std::string text;
  long line;
  std::string field;
  std::string in_message;
};

TEST(CellConfig, BadInputsNameTheFileAndLine) {
  const std::string robots = "robots:\n  - name: r1\n    urdf: r.urdf\n";  // lines 2-4 after cell
  const std::string head = "cell: c\n" + robots;
  const std::vector<BadCell> cases = {
      {"missing cell", robots, 1, "cell", "required key 'cell'"},
      {"missing robots", "cell: c\nseed: 1\n", 1, "robots", "required key"},
      {"no robots", "cell: c\nrobots: []\n", 2, "robots", "at least one robot"},
      {"unknown top-level key", head + "safety_margin: 0.1\n", 5, "safety_margin", "unknown key"},
      {"unknown robot key", "cell: c\nrobots:\n  - name: r1\n    urdf: r.urdf\n    bsae: {}\n", 5,
       "robots[0].bsae", "unknown key 'bsae'"},
      {"robot without urdf", "cell: c\nrobots:\n  - name: r1\n", 3, "robots[0].urdf",
       "required key"},
      {"empty robot name", "cell: c\nrobots:\n  - name:\n    urdf: r.urdf\n", 3, "robots[0].name",
       "text value"},
      {"duplicate robot", head + "  - name: r1\n    urdf: s.urdf\n", 5, "robots[1].name",
       "already used at line 3"},
      {"duplicate key", head + "seed: 1\nseed: 2\n", 6, "seed", "first at line 5"},
      {"seed negative", head + "seed: -1\n", 5, "seed", "non-negative integer"},
      {"seed fraction", head + "seed: 1.5\n", 5, "seed", "'1.5'"},
      {"margin NaN", head + "safety_margin_m: .nan\n", 5, "safety_margin_m", "finite"},
      {"margin negative", head + "safety_margin_m: -0.01\n", 5, "safety_margin_m", ">= 0"},
      {"margin text", head + "safety_margin_m: 5cm\n", 5, "safety_margin_m", "'5cm'"},
      {"xyz too short", "cell: c\nrobots:\n  - name: r1\n    urdf: r.urdf\n    base: {xyz: [1, 2]}\n",
       5, "robots[0].base.xyz", "a list of 3 numbers"},
      {"rpy in radians key", "cell: c\nrobots:\n  - name: r1\n    urdf: r.urdf\n    base: {rpy: [0, 0, 1]}\n",
       5, "robots[0].base.rpy", "unknown key"},
      {"rpy NaN", "cell: c\nrobots:\n  - name: r1\n    urdf: r.urdf\n    base:\n      rpy_deg: [0, .nan, 0]\n",
       6, "robots[0].base.rpy_deg[1]", "finite"},
      {"guess not a map", "cell: c\nrobots:\n  - name: r1\n    urdf: r.urdf\n    joint_guess_deg: [1, 2]\n",
       5, "robots[0].joint_guess_deg", "a map"},
      {"scans not a list", head + "scans: a.ptx\n", 5, "scans", "a list"},
      {"scan not a string", head + "scans: [[a.ptx]]\n", 5, "scans[0]", "text value"},
      {"crop min above max", head + "crop: {min: [0, 0, 5], max: [1, 1, 1]}\n", 5, "crop.max",
       "axis z"},
      {"crop missing max", head + "crop: {min: [0, 0, 0]}\n", 5, "crop.max", "required key"},
      {"clamp on unknown robot",
       head + "clamps:\n  - name: c1\n    robot: r9\n    link: l\n    model: m\n", 7,
       "clamps[0].robot", "unknown robot 'r9'"},
      {"clamp without link", head + "clamps:\n  - name: c1\n    robot: r1\n    model: m\n", 6,
       "clamps[0].link", "required key"},
      {"duplicate clamp",
       head + "clamps:\n  - {name: c1, robot: r1, link: l, model: m}\n"
              "  - {name: c1, robot: r1, link: l, model: m}\n",
       7, "clamps[1].name", "already used at line 6"},
      {"program on unknown robot", head + "programs:\n  - name: p\n    file: p.yaml\n    robot: r2\n",
       8, "programs[0].robot", "unknown robot 'r2'"},
      {"program file type", head + "programs:\n  - name: p\n    file: p.txt\n", 7,
       "programs[0].file", ".csv"},
      {"program without robot, two robots",
       head + "  - name: r2\n    urdf: r.urdf\nprograms:\n  - name: p\n    file: p.csv\n", 8,
       "programs[0].robot", "2 robots"},
      {"duplicate program",
       head + "programs:\n  - {name: p, file: a.csv}\n  - {name: p, file: b.csv}\n", 7,
       "programs[1].name", "already used"},
      {"stage not a map", head + "stages:\n  fit: 5\n", 6, "stages.fit", "a map"},
      {"stage nested map", head + "stages:\n  fit:\n    inner: {a: 1}\n", 7, "stages.fit.inner",
       "a value or a list"},
      {"syntax error", head + "crop: {min: [0, 0, 0]\nseed: 3\n", 6, "YAML", "well-formed"},
      {"not a map", "[1, 2]\n", 1, "document", "a cell"},
      {"empty file", "", 1, "document", "a cell"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const InputError e = inputErrorOf([&] { parseCellConfig(c.text, "bad_cell.yaml"); });
    EXPECT_EQ(e.file(), "bad_cell.yaml");
    EXPECT_EQ(e.where(), "line " + std::to_string(c.line));
    EXPECT_EQ(e.field(), c.field);
    EXPECT_THAT(e.what(), HasSubstr(c.in_message));
  }
}

TEST(CellConfig, ValidateAgainstRobots) {
  const RobotModel robot = test::trajectoryTestRobot();
  const std::string base =
      "cell: c\nrobots:\n  - name: r1\n    urdf: r.urdf\n    joint_guess_deg: {a1: 10, e1: 250}\n"
      "clamps:\n  - name: c1\n    robot: r1\n    link: link_2\n    model: m\n";
  const CellConfig good = parseCellConfig(base, "c.yaml");
  EXPECT_NO_THROW(validateCellAgainstRobots(good, {robot}));
  const auto guess = jointGuess(good, 0, robot);
  ASSERT_TRUE(guess);
  Eigen::VectorXd expected(4);
  expected << 10 * kDeg, 0, 0.25, 0;
  EXPECT_LT((*guess - expected).norm(), 1e-15);
  EXPECT_THROW(validateCellAgainstRobots(good, {}), std::invalid_argument);

  const CellConfig no_guess = parseCellConfig("cell: c\nrobots: [{name: r, urdf: r.urdf}]\n", "c.yaml");
  EXPECT_FALSE(jointGuess(no_guess, 0, robot));

  struct Case {
    std::string text;
    long line;
    std::string field;
    std::string in_message;
  };
  const std::vector<Case> cases = {
      {std::string(base).replace(base.find("link_2"), 6, "link_9"), 9, "clamps[0].link",
       "unknown link 'link_9'"},
      {std::string(base).replace(base.find("a1: 10"), 6, "a1: 175"), 5,
       "robots[0].joint_guess_deg.a1", "[-170, 170] deg, found 175 deg"},
      {std::string(base).replace(base.find("e1: 250"), 7, "e1: 600"), 5,
       "robots[0].joint_guess_deg.e1", "600 mm"},
      {std::string(base).replace(base.find("a1: 10"), 6, "a8: 10"), 5,
       "robots[0].joint_guess_deg.a8", "unknown joint 'a8'"},
      {std::string(base).replace(base.find("a1: 10"), 6, "finger_joint: 1"), 5,
       "robots[0].joint_guess_deg.finger_joint", "mimic"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const CellConfig cell = parseCellConfig(c.text, "c.yaml");
    const InputError e = inputErrorOf([&] { validateCellAgainstRobots(cell, {robot}); });
    EXPECT_EQ(e.file(), "c.yaml");
    EXPECT_EQ(e.where(), "line " + std::to_string(c.line));
    EXPECT_EQ(e.field(), c.field);
    EXPECT_THAT(e.what(), HasSubstr(c.in_message));
  }
}

TEST(CellConfig, LoadResolvesPathsAgainstTheFilesFolder) {
  const fs::path dir = test::scratchDir();
  fs::create_directories(dir / "cells");
  const fs::path file = dir / "cells" / "cell.yaml";
  std::ofstream(file) << "cell: c\nscans: [s.ptx]\nrobots: [{name: r, urdf: ../robots/r.urdf}]\n";
  const CellConfig cell = loadCellConfig(file);
  EXPECT_EQ(cell.scans[0].file, dir / "cells" / "s.ptx");
  EXPECT_EQ(cell.robots[0].urdf, dir / "robots" / "r.urdf");
  const InputError e = inputErrorOf([&] { loadCellConfig(dir / "none.yaml"); });
  EXPECT_EQ(e.file(), (dir / "none.yaml").string());
  std::ofstream(dir / "bad.yaml") << "cell: c\nrobots: [{name: r, urdf: r.urdf}]\ncel: d\n";
  const InputError bad = inputErrorOf([&] { loadCellConfig(dir / "bad.yaml"); });
  EXPECT_EQ(bad.file(), (dir / "bad.yaml").string());
  EXPECT_EQ(bad.where(), "line 3");
}

}  // namespace
}  // namespace twin

namespace twin {
namespace {

// rpyFromRotation inverts poseFromXyzRpy everywhere, the gimbal-lock poses included (where only
// the rotation, not the angles, can be compared).
TEST(RpyFromRotation, InvertsPoseFromXyzRpy) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), half(-M_PI / 2, M_PI / 2);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d rpy(angle(rng), half(rng), angle(rng));
    const Eigen::Matrix3d R = poseFromXyzRpy(Eigen::Vector3d::Zero(), rpy).linear();
    const Eigen::Vector3d back = rpyFromRotation(R);
    EXPECT_LT((back - rpy).norm(), 1e-9) << rpy.transpose();
  }
  for (double pitch : {M_PI / 2, -M_PI / 2}) {
    const Eigen::Matrix3d R = poseFromXyzRpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, pitch, -0.7)).linear();
    const Eigen::Matrix3d again = poseFromXyzRpy(Eigen::Vector3d::Zero(), rpyFromRotation(R)).linear();
    EXPECT_LT((again - R).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace twin
