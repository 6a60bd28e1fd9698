#include "twin/core/program.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "motion_test_support.h"
#include "test_paths.h"

namespace twin {
namespace {

using ::testing::HasSubstr;
using test::inputErrorOf;

constexpr double kDeg = M_PI / 180.0;

const char* kGoodProgram = R"(# a taught program
program: weld_seam_1
robot: r1
description: seam one
velocity: 0.8
start_deg: {a1: 0, a2: -90}
steps:
  - ptp: {a1: 30, a2: -60, e1: 250}
    velocity: 0.5
    acceleration: 0.3
    label: approach
  - wait: 1.5
  - ptp:
      a3: -400
    label: spin
)";

TEST(Program, ParsesTheDocumentedSchema) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Program p = parseProgram(kGoodProgram, "p.yaml", robot, "r1");
  EXPECT_EQ(p.name, "weld_seam_1");
  EXPECT_EQ(p.robot, "r1");
  EXPECT_EQ(p.description, "seam one");
  EXPECT_EQ(p.source_file, "p.yaml");
  EXPECT_EQ(p.joint_names, robot.jointNames());
  ASSERT_TRUE(p.has_start);
  ASSERT_EQ(p.start.size(), 2u);
  EXPECT_EQ(p.start[1].q_index, 1);
  EXPECT_DOUBLE_EQ(p.start[1].value, -90 * kDeg);
  ASSERT_EQ(p.steps.size(), 3u);

  const ProgramStep& s0 = p.steps[0];
  EXPECT_EQ(s0.kind, ProgramStep::Kind::kPtp);
  EXPECT_EQ(s0.line, 8);
  EXPECT_EQ(s0.label, "approach");
  EXPECT_EQ(s0.velocity_fraction, 0.5);
  EXPECT_EQ(s0.acceleration_fraction, 0.3);
  ASSERT_EQ(s0.target.size(), 3u);
  EXPECT_EQ(s0.target[0].q_index, 0);
  EXPECT_DOUBLE_EQ(s0.target[0].value, 30 * kDeg);
  EXPECT_EQ(s0.target[2].q_index, 2);
  EXPECT_DOUBLE_EQ(s0.target[2].value, 0.25);  // prismatic: millimetres at the edge

  EXPECT_EQ(p.steps[1].kind, ProgramStep::Kind::kWait);
  EXPECT_EQ(p.steps[1].wait_s, 1.5);
  EXPECT_EQ(p.steps[1].line, 12);

  const ProgramStep& s2 = p.steps[2];
  EXPECT_EQ(s2.velocity_fraction, 0.8);      // the program default
  EXPECT_EQ(s2.acceleration_fraction, 1.0);  // the built-in default
  ASSERT_EQ(s2.target.size(), 1u);
  EXPECT_DOUBLE_EQ(s2.target[0].value, -400 * kDeg);  // continuous: no limits
}

TEST(Program, StartFollowsTheDocumentedRules) {
  const RobotModel robot = test::trajectoryTestRobot();
  Eigen::VectorXd scan(4);
  scan << 0.1, 0.2, 0.3, 0.4;
  // start_deg partial: the named joints, the rest from the scan state or the neutral vector.
  const Program with_start = parseProgram(kGoodProgram, "p.yaml", robot);
  Eigen::VectorXd expected(4);
  expected << 0.0, -90 * kDeg, 0.3, 0.4;
  EXPECT_LT((programStart(with_start, robot, scan) - expected).norm(), 1e-15);
  expected << 0.0, -90 * kDeg, 0.0, 0.0;  // e1's range is [0, 0.5]: 0 is inside
  EXPECT_LT((programStart(with_start, robot, Eigen::VectorXd()) - expected).norm(), 1e-15);

  // No start_deg: the first PTP target (after a wait), unnamed joints from the scan state.
  const Program no_start =
      parseProgram("program: p\nsteps:\n  - wait: 1\n  - ptp: {a2: 10}\n", "p.yaml", robot);
  EXPECT_FALSE(no_start.has_start);
  expected << 0.1, 10 * kDeg, 0.3, 0.4;
  EXPECT_LT((programStart(no_start, robot, scan) - expected).norm(), 1e-15);

  // Only waits: where the robot is.
  const Program waits = parseProgram("program: p\nsteps: [{wait: 2}]\n", "p.yaml", robot);
  EXPECT_EQ(programStart(waits, robot, scan), scan);
  EXPECT_THROW(programStart(waits, robot, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Program, TargetsWithinRoundingOfALimitAreClamped) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Program p =
      parseProgram("program: p\nsteps:\n  - ptp: {a1: -170.04, e1: 500.01}\n", "p.yaml", robot);
  EXPECT_EQ(p.steps[0].target[0].value, robot.joints[0].limits.lower);
  EXPECT_EQ(p.steps[0].target[1].value, robot.joints[2].limits.upper);
}

struct BadProgram {
  const char* name;
  std::string text;
  long line;
  std::string field;
  std::string in_message;
};

TEST(Program, BadInputsNameTheFileAndLine) {
  const RobotModel robot = test::trajectoryTestRobot();
  const std::string head = "program: p\nrobot: r1\nsteps:\n";
  const std::vector<BadProgram> cases = {
      {"unknown joint", head + "  - ptp: {a1: 10}\n  - ptp: {a7: 10}\n", 5, "steps[1].ptp.a7",
       "unknown joint 'a7'"},
      {"mimic joint", head + "  - ptp: {finger_joint: 1}\n", 4, "steps[0].ptp.finger_joint",
       "mimic"},
      {"fixed joint", head + "  - ptp: {tool_joint: 1}\n", 4, "steps[0].ptp.tool_joint", "fixed"},
      {"above the limit", head + "  - ptp:\n      a1: 0\n      a2: 75\n", 6, "steps[0].ptp.a2",
       "within the limits [-120, 60] deg, found 75 deg"},
      {"below the prismatic limit", head + "  - ptp: {e1: -3}\n", 4, "steps[0].ptp.e1",
       "[0, 500] mm, found -3 mm"},
      {"start outside", "program: p\nstart_deg:\n  a1: 200\nsteps: [{wait: 1}]\n", 3,
       "start_deg.a1", "200 deg"},
      {"velocity zero", head + "  - ptp: {a1: 1}\n    velocity: 0\n", 5, "steps[0].velocity",
       "(0, 1]"},
      {"velocity above one", head + "  - ptp: {a1: 1}\n    velocity: 1.5\n", 5,
       "steps[0].velocity", "1.5"},
      {"acceleration negative", head + "  - ptp: {a1: 1}\n    acceleration: -0.2\n", 5,
       "steps[0].acceleration", "(0, 1]"},
      {"default velocity", "program: p\nvelocity: 2\nsteps: [{wait: 1}]\n", 2, "velocity",
       "(0, 1]"},
      {"velocity not a number", head + "  - ptp: {a1: 1}\n    velocity: fast\n", 5,
       "steps[0].velocity", "'fast'"},
      {"velocity quoted", head + "  - ptp: {a1: 1}\n    velocity: \"0.5\"\n", 5,
       "steps[0].velocity", "string"},
      {"velocity NaN", head + "  - ptp: {a1: 1}\n    velocity: .nan\n", 5, "steps[0].velocity",
       "finite"},
      {"target not a number", head + "  - ptp: {a1: [1, 2]}\n", 4, "steps[0].ptp.a1", "list"},
      {"ptp not a map", head + "  - ptp: [1, 2]\n", 4, "steps[0].ptp", "a map"},
      {"ptp empty", head + "  - ptp: {}\n", 4, "steps[0].ptp", "at least one joint"},
      {"wait negative", head + "  - wait: -1\n", 4, "steps[0].wait", "[0, 86400]"},
      {"wait a string", head + "  - wait: long\n", 4, "steps[0].wait", "'long'"},
      {"typo in a step key", head + "  - ptp: {a1: 1}\n    velocty: 0.5\n", 5,
       "steps[0].velocty", "unknown key 'velocty'"},
      {"label on wait ok, speed not", head + "  - wait: 1\n    velocity: 0.5\n", 5,
       "steps[0].velocity", "unknown key"},
      {"typo at the top", "program: p\nsteps: [{wait: 1}]\nrobto: r1\n", 3, "robto",
       "unknown key 'robto'"},
      {"both ptp and wait", head + "  - ptp: {a1: 1}\n    wait: 2\n", 4, "steps[0]", "both"},
      {"neither ptp nor wait", head + "  - label: x\n", 4, "steps[0]", "ptp: or wait:"},
      {"step not a map", head + "  - 5\n", 4, "steps[0]", "a map"},
      {"duplicate top-level key", "program: p\nsteps: [{wait: 1}]\nprogram: q\n", 3, "program",
       "first at line 1"},
      {"duplicate joint in a target", head + "  - ptp: {a1: 1, a2: 2, a1: 3}\n", 4,
       "steps[0].ptp.a1", "first at line 4"},
      {"duplicate joint in block map", head + "  - ptp:\n      a1: 1\n      a1: 3\n", 6,
       "steps[0].ptp.a1", "first at line 5"},
      {"duplicate step key", head + "  - ptp: {a1: 1}\n    label: a\n    label: b\n", 6,
       "steps[0].label", "again"},
      {"missing steps", "program: p\nrobot: r1\n", 1, "steps", "required key 'steps'"},
      {"empty steps", "program: p\nsteps: []\n", 2, "steps", "at least one step"},
      {"steps not a list", "program: p\nsteps: {wait: 1}\n", 2, "steps", "a list"},
      {"missing name", "robot: r1\nsteps: [{wait: 1}]\n", 1, "program", "required key"},
      {"empty name", "program:\nsteps: [{wait: 1}]\n", 1, "program", "text value"},
      {"wrong robot", "program: p\nrobot: r2\nsteps: [{wait: 1}]\n", 2, "robot", "'r1'"},
      {"not a map", "- 1\n- 2\n", 1, "document", "a program"},
      {"syntax error", head + "  - ptp: {a1: 1\n  - wait: 2\n", 5, "YAML", "well-formed"},
      {"two documents", "program: p\nsteps: [{wait: 1}]\n---\nprogram: q\n", 4, "YAML",
       "single YAML document"},
      {"explicit tag", "program: !!str p\nsteps: [{wait: 1}]\n", 1, "program", "tag"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const InputError e = inputErrorOf([&] { parseProgram(c.text, "bad.yaml", robot, "r1"); });
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.where(), "line " + std::to_string(c.line));
    EXPECT_EQ(e.field(), c.field);
    EXPECT_THAT(e.what(), HasSubstr(c.in_message));
  }
}

TEST(Program, LoadNamesTheFile) {
  const RobotModel robot = test::trajectoryTestRobot();
  const auto dir = test::scratchDir();
  const auto good = dir / "good.yaml";
  std::ofstream(good) << kGoodProgram;
  EXPECT_EQ(loadProgram(good, robot).source_file, good.string());
  const auto bad = dir / "bad.yaml";
  std::ofstream(bad) << "program: p\nsteps:\n  - ptp: {a1: 999}\n";
  const InputError e = inputErrorOf([&] { loadProgram(bad, robot); });
  EXPECT_EQ(e.file(), bad.string());
  EXPECT_EQ(e.where(), "line 3");
  const InputError missing = inputErrorOf([&] { loadProgram(dir / "none.yaml", robot); });
  EXPECT_EQ(missing.file(), (dir / "none.yaml").string());
}

}  // namespace
}  // namespace twin
