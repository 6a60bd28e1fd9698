#include "twin/core/trajectory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "motion_test_support.h"
#include "test_paths.h"
#include "twin/core/trajectory_csv.h"

namespace twin {
namespace {

using ::testing::HasSubstr;
using test::inputErrorOf;

constexpr double kDeg = M_PI / 180.0;

Eigen::VectorXd q4(double a, double b, double c, double d) {
  Eigen::VectorXd q(4);
  q << a, b, c, d;
  return q;
}

// Three samples, slow enough for every velocity limit of the test robot.
Trajectory threeSamples(const RobotModel& robot) {
  Trajectory tr;
  tr.joint_names = robot.jointNames();
  tr.times = {0.0, 1.0, 3.0};
  tr.positions = {q4(0, 0, 0.1, 0), q4(0.5, -0.2, 0.2, 1.0), q4(1.0, 0.2, 0.3, -2.0)};
  return tr;
}

TEST(Trajectory, SampleInterpolatesLinearlyAndClampsAtTheEnds) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Trajectory tr = threeSamples(robot);
  EXPECT_DOUBLE_EQ(tr.duration(), 3.0);
  EXPECT_EQ(tr.sample(1.0), tr.positions[1]);
  EXPECT_EQ(tr.sample(3.0), tr.positions[2]);
  EXPECT_EQ(tr.sample(-5.0), tr.positions[0]);
  EXPECT_EQ(tr.sample(7.0), tr.positions[2]);
  // Hand-computed: a quarter of the way from sample 1 to sample 2 (t = 1.5).
  const Eigen::VectorXd expected = q4(0.625, -0.1, 0.225, 0.25);
  EXPECT_LT((tr.sample(1.5) - expected).norm(), 1e-15);
  EXPECT_LT((tr.sample(0.5) - q4(0.25, -0.1, 0.15, 0.5)).norm(), 1e-15);
  EXPECT_THROW(tr.sample(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Trajectory().sample(0.0), std::invalid_argument);
}

TEST(Trajectory, ResampleEndsExactlyOnTheLastSample) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Trajectory tr = threeSamples(robot);
  const Trajectory r = tr.resample(0.7);  // 3.0 / 0.7 is not an integer
  ASSERT_EQ(r.size(), 6u);                // 0, 0.7, 1.4, 2.1, 2.8, 3.0
  for (std::size_t k = 0; k + 1 < r.size(); ++k) {
    EXPECT_DOUBLE_EQ(r.times[k], 0.7 * double(k));
    EXPECT_EQ(r.positions[k], tr.sample(r.times[k]));
  }
  EXPECT_EQ(r.times.back(), 3.0);
  EXPECT_EQ(r.positions.back(), tr.positions.back());
  // dt dividing the duration up to rounding: no sliver step at the end.
  const Trajectory even = tr.resample(0.1);
  EXPECT_EQ(even.size(), 31u);
  EXPECT_GT(even.times[30] - even.times[29], 0.0999);
  EXPECT_EQ(r.joint_names, tr.joint_names);
  EXPECT_THROW(tr.resample(0.0), std::invalid_argument);
  EXPECT_THROW(tr.resample(-1.0), std::invalid_argument);
  EXPECT_THROW(tr.resample(1e-9, 1000), std::invalid_argument);
}

TEST(Trajectory, ValidateAcceptsAGoodTrajectory) {
  const RobotModel robot = test::trajectoryTestRobot();
  EXPECT_NO_THROW(threeSamples(robot).validate(robot, "t.csv"));
}

TEST(Trajectory, ValidateNamesTheOffendingSample) {
  const RobotModel robot = test::trajectoryTestRobot();
  {
    Trajectory tr = threeSamples(robot);
    tr.times[2] = 1.0;  // not strictly increasing
    const InputError e = inputErrorOf([&] { tr.validate(robot, "t.csv"); });
    EXPECT_EQ(e.file(), "t.csv");
    EXPECT_EQ(e.where(), "sample 2");
    EXPECT_EQ(e.field(), "time");
  }
  {
    Trajectory tr = threeSamples(robot);
    tr.positions[1][1] = std::nan("");
    const InputError e = inputErrorOf([&] { tr.validate(robot, "t.csv"); });
    EXPECT_EQ(e.where(), "sample 1");
    EXPECT_EQ(e.field(), "a2");
  }
  {
    Trajectory tr = threeSamples(robot);
    tr.positions[2][1] = 61 * kDeg;  // a2 upper limit is 60 deg
    const InputError e = inputErrorOf([&] { tr.validate(robot, "t.csv"); });
    EXPECT_EQ(e.where(), "sample 2");
    EXPECT_EQ(e.field(), "a2");
    EXPECT_THAT(e.what(), HasSubstr("[-120, 60] deg"));
    EXPECT_THAT(e.what(), HasSubstr("61 deg"));
  }
  {
    Trajectory tr = threeSamples(robot);
    tr.positions[1][2] = 0.5;  // e1: 0.4 m in 1 s, limit 0.25 m/s
    const InputError e = inputErrorOf([&] { tr.validate(robot, "t.csv"); });
    EXPECT_EQ(e.where(), "sample 1");
    EXPECT_EQ(e.field(), "e1");
    EXPECT_THAT(e.what(), HasSubstr("250 mm/s"));
    EXPECT_THAT(e.what(), HasSubstr("400 mm/s"));
  }
  {
    Trajectory tr = threeSamples(robot);
    std::swap(tr.joint_names[0], tr.joint_names[1]);
    const InputError e = inputErrorOf([&] { tr.validate(robot, "t.csv"); });
    EXPECT_EQ(e.field(), "joint_names");
  }
  {
    const InputError e = inputErrorOf([&] {
      Trajectory tr;
      tr.joint_names = robot.jointNames();
      tr.validate(robot, "t.csv");
    });
    EXPECT_EQ(e.field(), "samples");
  }
}

TEST(Trajectory, VelocityToleranceIsRelative) {
  const RobotModel robot = test::trajectoryTestRobot();
  Trajectory tr;
  tr.joint_names = robot.jointNames();
  tr.times = {0.0, 1.0};
  // a1 at 1.005 x its 2 rad/s limit: inside the default 1 %, outside a 0.1 % tolerance.
  tr.positions = {q4(0, 0, 0, 0), q4(2.01, 0, 0, 0)};
  EXPECT_NO_THROW(tr.validate(robot, "t"));
  TrajectoryCheckOptions strict;
  strict.velocity_tolerance = 0.001;
  EXPECT_THROW(tr.validate(robot, "t", strict), InputError);
  strict.check_velocity = false;
  EXPECT_NO_THROW(tr.validate(robot, "t", strict));
}

// ---- CSV -------------------------------------------------------------------------------------

TEST(TrajectoryCsv, SiRoundTripIsBitIdentical) {
  const RobotModel robot = test::trajectoryTestRobot();
  Trajectory tr = threeSamples(robot);
  tr.positions[1][0] = 0.1 + 0.2;  // digits that a fixed precision would lose
  tr.times[1] = 2.0 / 3.0;
  tr.positions[1][1] = -0.2 / 3.0;
  const auto file = test::scratchDir() / "tr.csv";
  writeTrajectoryCsv(file, tr, robot, {.angles_in_degrees = false});
  const Trajectory back = readTrajectoryCsv(file, robot);
  EXPECT_EQ(back.joint_names, tr.joint_names);
  EXPECT_EQ(back.times, tr.times);
  ASSERT_EQ(back.positions.size(), tr.positions.size());
  for (std::size_t i = 0; i < tr.positions.size(); ++i) EXPECT_EQ(back.positions[i], tr.positions[i]);
}

TEST(TrajectoryCsv, DegreeRoundTripAndHeader) {
  const RobotModel robot = test::trajectoryTestRobot();
  const Trajectory tr = threeSamples(robot);
  const std::string text = formatTrajectoryCsv(tr, robot);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time,a1_deg,a2_deg,e1,a3_deg");
  const Trajectory back = parseTrajectoryCsv(text, "mem.csv", robot);
  ASSERT_EQ(back.size(), tr.size());
  for (std::size_t i = 0; i < tr.size(); ++i) {
    EXPECT_EQ(back.times[i], tr.times[i]);
    EXPECT_LT((back.positions[i] - tr.positions[i]).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(TrajectoryCsv, ReadsAnyColumnOrderCommentsSpacesAndCrlf) {
  const RobotModel robot = test::trajectoryTestRobot();
  const std::string text =
      "# exported by a controller\r\n"
      "\r\n"
      "time , e1, a3 ,a2_deg, a1_deg   # header\r\n"
      "0, 0.1, 0, -90, +10\r\n"
      "  # a comment line\r\n"
      "0.5,0.15,0.25,-80,1e1\r\n";
  const Trajectory tr = parseTrajectoryCsv(text, "m.csv", robot);
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_EQ(tr.joint_names, robot.jointNames());
  EXPECT_EQ(tr.times[1], 0.5);
  EXPECT_DOUBLE_EQ(tr.positions[0][0], 10 * kDeg);
  EXPECT_DOUBLE_EQ(tr.positions[0][1], -90 * kDeg);
  EXPECT_DOUBLE_EQ(tr.positions[1][2], 0.15);
  EXPECT_DOUBLE_EQ(tr.positions[1][3], 0.25);
}

struct BadCsv {
  const char* name;
  std::string text;
  std::string where;
  std::string field;
  std::string in_message;
};

TEST(TrajectoryCsv, BadInputsNameTheFileAndLine) {
  const RobotModel robot = test::trajectoryTestRobot();
  const std::string header = "time,a1_deg,a2_deg,e1,a3\n";
  const std::vector<BadCsv> cases = {
      {"unknown joint", "time,a1_deg,a2_deg,e1,a3,a9\n0,0,0,0,0,0\n", "line 1", "column 6",
       "'a9'"},
      {"unknown joint after comments", "# c\n\ntime,bogus_deg,a2,e1,a3\n", "line 3", "column 2",
       "'bogus_deg'"},
      {"missing joint", "time,a1_deg,a2_deg,e1\n0,0,0,0\n", "line 1", "header", "a3"},
      {"duplicate joint", "time,a1_deg,a2_deg,e1,a3,a1\n", "line 1", "column 6",
       "already column 2"},
      {"degrees on prismatic", "time,a1,a2,e1_deg,a3\n", "line 1", "column 4", "prismatic"},
      {"mimic joint", "time,a1,a2,e1,a3,finger_joint\n", "line 1", "column 6", "non-actuated"},
      {"fixed joint", "time,a1,a2,e1,a3,tool_joint\n", "line 1", "column 6", "non-actuated"},
      {"no time column", "t,a1,a2,e1,a3\n", "line 1", "column 1", "'t'"},
      {"semicolons", "time;a1;a2;e1;a3\n", "line 1", "column 1", "not ';'"},
      {"NaN value", header + "0,0,0,0,0\n1,nan,0,0,0\n", "line 3", "a1_deg", "'nan'"},
      {"infinite value", header + "0,0,0,0,inf\n", "line 2", "a3", "'inf'"},
      {"non-numeric", header + "0,0,0,0,0\n1,0,abc,0,0\n", "line 3", "a2_deg", "'abc'"},
      {"empty value", header + "0,0,,0,0\n", "line 2", "a2_deg", "empty"},
      {"trailing garbage", header + "0,0,1.5x,0,0\n", "line 2", "a2_deg", "'1.5x'"},
      {"decimal commas", header + "0,0,0,0,0\n0,5,10,0,0,1,0\n", "line 3", "row", "decimal comma"},
      {"too few values", header + "0,0,0\n", "line 2", "row", "3"},
      {"time going back", header + "0,0,0,0,0\n1,0,0,0,0\n0.5,0,0,0,0\n", "line 4", "time",
       "0.5 s"},
      {"time repeated", header + "0,0,0,0,0\n0,0,0,0,0\n", "line 3", "time", "0 s"},
      {"zero rows", header + "# only comments\n", "line 2", "rows", "none"},
      {"empty file", "", "line 1", "header", "empty"},
      {"outside limits", header + "0,0,0,0,0\n10,0,0,0.6,0\n", "line 3", "e1", "600 mm"},
      {"outside limits in degrees", header + "0,171,0,0,0\n", "line 2", "a1", "[-170, 170] deg"},
      {"too fast", header + "0,0,0,0,0\n0.1,0,0,0,1\n", "line 3", "a3", "velocity limit"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const InputError e = inputErrorOf([&] { parseTrajectoryCsv(c.text, "bad.csv", robot); });
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.where(), c.where);
    EXPECT_EQ(e.field(), c.field);
    EXPECT_THAT(e.what(), HasSubstr(c.in_message));
  }
}

TEST(TrajectoryCsv, RoundingAtTheLimitIsClampedNotRefused) {
  const RobotModel robot = test::trajectoryTestRobot();
  // 170.03 deg: within the 0.05 deg rounding slack of the 170 deg limit.
  const Trajectory tr =
      parseTrajectoryCsv("time,a1_deg,a2,e1,a3\n0,170.03,0,0,0\n", "m.csv", robot);
  EXPECT_EQ(tr.positions[0][0], robot.joints[0].limits.upper);
}

TEST(TrajectoryCsv, ReadErrorsNameTheFile) {
  const RobotModel robot = test::trajectoryTestRobot();
  const auto dir = test::scratchDir();
  const auto missing = dir / "missing.csv";
  const InputError e = inputErrorOf([&] { readTrajectoryCsv(missing, robot); });
  EXPECT_EQ(e.file(), missing.string());
  const auto bad = dir / "bad.csv";
  std::ofstream(bad) << "time,a1,a2,e1,a3\n0,0,0,0,x\n";
  const InputError e2 = inputErrorOf([&] { readTrajectoryCsv(bad, robot); });
  EXPECT_EQ(e2.file(), bad.string());
  EXPECT_EQ(e2.where(), "line 2");
}

TEST(TrajectoryCsv, WriterLeavesNothingBehindOnFailure) {
  const RobotModel robot = test::trajectoryTestRobot();
  const auto dir = test::scratchDir();
  EXPECT_THROW(writeTrajectoryCsv(dir / "no_such_folder" / "t.csv", threeSamples(robot), robot),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "no_such_folder"));
  Trajectory wrong = threeSamples(robot);
  wrong.positions[1] = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(writeTrajectoryCsv(dir / "t.csv", wrong, robot), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
}

}  // namespace
}  // namespace twin
