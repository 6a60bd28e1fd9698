// `twin segment CELL --out DIR` end to end on a virtual cell: fit.json written from the truth's
// state, segmentation.ply and segments.json as docs/files.md says, `twin eval` scoring F1 >= 0.98
// for static and dynamic harness, the same bytes with one thread, and bad input refused with exit
// 2, one line naming the file, and the folder left as it was.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "test_paths.h"
#include "twin/core/point_io.h"

namespace twin::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct CommandRun {
  int status;
  std::string out, err;
};

CommandRun twin(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = twinBinary().string() + " " + args + " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readFileBytes(out), readFileBytes(err)};
}

std::string smallCell() {
  return R"(cell: seg_cli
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
  - {name: s1, pose: {xyz: [3.0, -2.0, 1.5]}, look_at: [0.3, 0, 1.2], azimuth_deg: [-35, 35], elevation_deg: [-35, 30], step_deg: 0.12}
  - {name: s2, pose: {xyz: [-2.0, -2.2, 2.0]}, look_at: [0.3, 0, 1.2], azimuth_deg: [-35, 35], elevation_deg: [-40, 30], step_deg: 0.12}
noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.3}
)";
}

// fit.json of docs/files.md from the truth's state.json (the articulated fit's answer, exactly).
std::string fitFromTruth(const fs::path& state) {
  Json s = Json::parse(readFileBytes(state));
  Json robots = Json::array();
  for (Json r : s["robots"]) {
    r.erase("urdf");
    r["links"] = Json::object();
    r["iterations"] = 0;
    r["converged"] = true;
    r["time_s"] = 0.0;
    robots.push_back(r);
  }
  return Json{{"robots", robots}}.dump(1);
}

class SegmentCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / "twin_tests" / ("segment_cli." + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "source.yaml") << smallCell();
    synth_ = twin("-q synth " + (dir_ / "source.yaml").string() + " --out " + (dir_ / "cell").string(), dir_);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // A run folder with fit.json from the truth.
  static fs::path runFolder(const std::string& name) {
    const fs::path run = dir_ / name;
    fs::create_directories(run);
    std::ofstream(run / "fit.json") << fitFromTruth(dir_ / "cell/truth/state.json");
    return run;
  }
  static fs::path dir_;
  static CommandRun synth_;
};
fs::path SegmentCommand::dir_;
CommandRun SegmentCommand::synth_;

TEST_F(SegmentCommand, WritesTheContractFilesThatEvalScores) {
  ASSERT_EQ(synth_.status, 0) << synth_.err;
  const fs::path run = runFolder("run");
  const fs::path cell = dir_ / "cell/cell.yaml";
  const CommandRun seg = twin("segment " + cell.string() + " --out " + run.string(), dir_);
  ASSERT_EQ(seg.status, 0) << seg.err;
  EXPECT_NE(seg.out.find("1 dynamic"), std::string::npos) << seg.out;
  EXPECT_TRUE(fs::is_regular_file(run / "fit.json"));  // carried over

  // segmentation.ply: every scan point with its grid cell, label and instance.
  const PointCloud labels = readPointCloud(run / "segmentation.ply");
  const PointCloud truth = readPointCloud(dir_ / "cell/truth/labels.ply");
  EXPECT_EQ(labels.size(), truth.size());
  EXPECT_TRUE(labels.hasGridIndex());
  EXPECT_TRUE(labels.hasLabels());
  EXPECT_TRUE(labels.hasInstances());
  EXPECT_EQ(labels.scans.size(), 2u);

  // segments.json: the loop on its clamps and their links, the pack on link_2.
  const Json doc = Json::parse(readFileBytes(run / "segments.json"));
  ASSERT_TRUE(doc["segments"].is_array());
  std::size_t dynamic = 0, statics = 0, total = 0;
  for (const Json& s : doc["segments"]) {
    total += s["points"].get<std::size_t>();
    if (s["kind"] == "dynamic") {
      ++dynamic;
      std::set<std::string> clamps, links;
      for (const Json& c : s["clamps"]) clamps.insert(c["name"].get<std::string>());
      for (const Json& l : s["links"]) links.insert(l["link"].get<std::string>());
      EXPECT_EQ(clamps, (std::set<std::string>{"c1", "c2"}));
      EXPECT_EQ(links, (std::set<std::string>{"link_2", "link_3"}));
      EXPECT_FALSE(s["unknown_ends"].get<bool>());
    } else {
      ++statics;
      EXPECT_EQ(s["kind"], "static");
      EXPECT_EQ(s["robot"], "r1");
      EXPECT_EQ(s["link"], "link_2");
    }
  }
  EXPECT_EQ(dynamic, 1u);
  EXPECT_GE(statics, 1u);
  std::size_t harness_points = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) harness_points += labels.label[i] == 2 || labels.label[i] == 3;
  EXPECT_EQ(total, harness_points);
  EXPECT_EQ(doc["clamps"].size(), 2u);
  EXPECT_EQ(doc["joint_planes"].size(), 6u);

  // twin eval scores it against the truth.
  const CommandRun eval = twin("eval " + run.string() + " --truth " + (dir_ / "cell/truth").string(), dir_);
  ASSERT_EQ(eval.status, 0) << eval.err;
  const Json report = Json::parse(eval.out);
  const Json& classes = report["segmentation"]["classes"];
  EXPECT_GE(classes["static_harness"]["f1"].get<double>(), 0.98) << classes.dump();
  EXPECT_GE(classes["dynamic_harness"]["f1"].get<double>(), 0.98) << classes.dump();
  EXPECT_GE(classes["link"]["f1"].get<double>(), 0.99) << classes.dump();

  // The same bytes with one thread.
  const fs::path one = runFolder("one");
  const CommandRun seg1 = twin("-q --threads 1 segment " + cell.string() + " --out " + one.string(), dir_);
  ASSERT_EQ(seg1.status, 0) << seg1.err;
  EXPECT_EQ(readFileBytes(one / "segmentation.ply"), readFileBytes(run / "segmentation.ply"));
  EXPECT_EQ(readFileBytes(one / "segments.json"), readFileBytes(run / "segments.json"));
}

TEST_F(SegmentCommand, BadInputExitsTwoAndLeavesTheFolderAlone) {
  ASSERT_EQ(synth_.status, 0) << synth_.err;
  const fs::path cell = dir_ / "cell/cell.yaml";
  auto expectRefused = [&](const std::string& args, const fs::path& run, const std::string& message) {
    const CommandRun r = twin(args, dir_);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(run / "segmentation.ply")) << args;
    EXPECT_FALSE(fs::exists(run / "segments.json")) << args;
  };
  // No fit.json yet: the articulated fit runs first, its files join the folder.
  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  const CommandRun fitted = twin("segment " + cell.string() + " --out " + empty.string(), dir_);
  EXPECT_EQ(fitted.status, 0) << fitted.err;
  for (const char* f : {"fit.json", "candidates.ply", "segmentation.ply", "segments.json"})
    EXPECT_TRUE(fs::is_regular_file(empty / f)) << f;
  // fit.json without the cell's robot.
  const fs::path other = dir_ / "other";
  fs::create_directories(other);
  std::string fit = fitFromTruth(dir_ / "cell/truth/state.json");
  fit.replace(fit.find("\"r1\""), 4, "\"r9\"");
  std::ofstream(other / "fit.json") << fit;
  expectRefused("segment " + cell.string() + " --out " + other.string(), other, "robot \"r1\"");
  EXPECT_EQ(readFileBytes(other / "fit.json"), fit);
  // A misspelt segmentation parameter in the cell.
  const fs::path run = runFolder("badstage");
  std::string yaml = readFileBytes(cell);
  yaml += "stages:\n  segmentation: {deflection_threshold: 0.1}\n";
  std::ofstream(dir_ / "cell/bad.yaml") << yaml;
  expectRefused("segment " + (dir_ / "cell/bad.yaml").string() + " --out " + run.string(), run, "deflection_threshold");
}

}  // namespace
}  // namespace twin::test
