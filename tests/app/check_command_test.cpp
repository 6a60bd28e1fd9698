// `twin check` end to end on a twin folder written here: ht_r6 (robot_twin.urdf with root
// `world`, meshes copied), the demo cell's fixture table and part as environment points, the
// scenario program weld_fixture, and a ropes.json with one rope lying on the table.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "check_test_twin.h"
#include "test_paths.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/point_io.h"

namespace twin {
namespace {
namespace fs = std::filesystem;
using twin::test::readFileBytes;
using twin::test::writeCheckTwin;

int run(const std::string& args, const fs::path& err) {
  const std::string cmd = test::twinBinary().string() + " -q check " + args + " > /dev/null 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// ctest runs every case as its own process, in parallel: each writes its own twin folder.
class CheckCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::scratchDir();
    writeCheckTwin(root_ / "twin");
  }
  fs::path root_;
};

TEST_F(CheckCommand, WritesTheReportWithTheContractKeys) {
  const fs::path out = root_ / "out", err = root_ / "err1.txt";
  ASSERT_EQ(run((root_ / "twin").string() + " --program weld_fixture --tolerance 0.01 --out " + out.string(), err), 0)
      << readFileBytes(err);
  const auto j = nlohmann::json::parse(readFileBytes(out / "report.json"));
  for (const char* key : {"program", "duration_s", "samples", "sampling_tolerance_m", "safety_margin_m", "min_clearance_m",
                          "verdict", "events", "ropes"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["program"], "weld_fixture");
  EXPECT_EQ(j["sampling_tolerance_m"], 0.01);
  EXPECT_EQ(j["safety_margin_m"], 0.05);
  ASSERT_FALSE(j["events"].empty());  // the forearm comes within the margin of the part
  EXPECT_EQ(j["verdict"], "fail");
  for (const auto& e : j["events"]) {
    for (const char* key : {"kind", "start_s", "end_s", "min_clearance_m", "time_of_min_s", "a", "b", "witness_a", "witness_b"}) {
      EXPECT_TRUE(e.contains(key)) << key;
    }
    EXPECT_TRUE(e["kind"] == "collision" || e["kind"] == "near_miss");
    EXPECT_TRUE(e["a"].contains("kind") && e["a"].contains("name") && e["b"].contains("kind") && e["b"].contains("name"));
    EXPECT_LE(double(e["start_s"]), double(e["time_of_min_s"]));
    EXPECT_GE(double(e["end_s"]), double(e["time_of_min_s"]));
    EXPECT_LT(double(e["min_clearance_m"]), 0.05);
    EXPECT_GE(double(e["min_clearance_m"]), double(j["min_clearance_m"]));
  }
  // Two links of r1 are held to the self margin (0): their events are contacts only. ht_r6's
  // link_5 and tool pass 25 mm apart at every pose, within the safety margin.
  EXPECT_EQ(j["self_margin_m"], 0.0);
  for (const auto& e : j["events"]) {
    if (e["a"]["kind"] == "link" && e["b"]["kind"] == "link") EXPECT_EQ(e["kind"], "collision") << e.dump();
  }
  // clearance.csv: a comment, the header, one row per sample.
  const std::string csv = readFileBytes(out / "clearance.csv");
  std::size_t lines = std::count(csv.begin(), csv.end(), '\n');
  EXPECT_EQ(lines, std::size_t(j["samples"]) + 2);
  EXPECT_NE(csv.find("\ntime_s,min,"), std::string::npos);
  EXPECT_NE(csv.find("|environment"), std::string::npos);
  const std::string html = readFileBytes(out / "report.html");
  EXPECT_NE(html.find("id=\"verdict\" class=\"fail\""), std::string::npos);
  EXPECT_NE(html.find("class=\"margin\""), std::string::npos);
  EXPECT_NE(html.find("class=\"clearance\""), std::string::npos);
  EXPECT_NE(html.find("<table id=\"events\">"), std::string::npos);
  EXPECT_NE(html.find("<svg class=\"scene\""), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // self-contained, static
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  // The same run twice gives the same report (timing_s aside).
  const fs::path out2 = root_ / "out2";
  ASSERT_EQ(run((root_ / "twin").string() + " --program weld_fixture --tolerance 0.01 --out " + out2.string(), err), 0);
  auto j2 = nlohmann::json::parse(readFileBytes(out2 / "report.json"));
  auto j1 = j;
  j1.erase("timing_s");
  j2.erase("timing_s");
  EXPECT_EQ(j1, j2);
  EXPECT_EQ(readFileBytes(out / "clearance.csv"), readFileBytes(out2 / "clearance.csv"));
}

TEST_F(CheckCommand, SelfMarginHoldsTheRobotsOwnLinks) {
  const fs::path out = root_ / "out_self", err = root_ / "err_self.txt";
  ASSERT_EQ(run((root_ / "twin").string() + " --program weld_fixture --tolerance 0.02 --self-margin 0.03 --out " +
                    out.string(), err), 0) << readFileBytes(err);
  const auto j = nlohmann::json::parse(readFileBytes(out / "report.json"));
  EXPECT_EQ(j["self_margin_m"], 0.03);
  bool wrist = false;
  for (const auto& e : j["events"]) {
    const std::string a = e["a"]["name"], b = e["b"]["name"];
    if ((a == "link_5" && b == "tool") || (a == "tool" && b == "link_5")) {
      wrist = true;
      EXPECT_EQ(e["kind"], "near_miss");
      EXPECT_NEAR(double(e["min_clearance_m"]), 0.025, 0.003);
    }
  }
  EXPECT_TRUE(wrist);
  EXPECT_EQ(run((root_ / "twin").string() + " --program weld_fixture --self-margin -1 --out " + (root_ / "o").string(), err), 2);
  EXPECT_NE(readFileBytes(err).find("--self-margin"), std::string::npos) << readFileBytes(err);
  EXPECT_FALSE(fs::exists(root_ / "o"));
}

TEST_F(CheckCommand, FailOnInterferenceExitsOne) {
  const fs::path out = root_ / "out_fail", err = root_ / "err2.txt";
  EXPECT_EQ(run((root_ / "twin").string() + " --program weld_fixture --tolerance 0.02 --fail-on-interference --out " +
                    out.string(), err), 1);
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

TEST_F(CheckCommand, RopesFromARopesJson) {
  // One rope of 5 nodes on the table top (radius 2 cm, axis at 0.865, top face at z = 0.85), static.
  const fs::path ropes = root_ / "ropes.json", out = root_ / "out_ropes", err = root_ / "err3.txt";
  nlohmann::json pos = nlohmann::json::array();
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(2.1, 0.6, 0.865) + Eigen::Vector3d(0.1 * (i - 2), -0.3, 0.0);
    pos.push_back(p.x()), pos.push_back(p.y()), pos.push_back(p.z());
  }
  const nlohmann::json doc = {{"program", "weld_fixture"}, {"robot", "r1"}, {"times_s", {0.0, 100.0}},
                              {"bend_radius_limit_m", 0.25},
                              {"ropes", {{{"harness_id", 3}, {"name", "harness_3"}, {"clamps", {"c1", "c2"}}, {"nodes", 5},
                                          {"radius_m", {0.02, 0.02, 0.02, 0.02, 0.02}}, {"positions", {pos, pos}},
                                          {"max_strain", 0.004}, {"min_bend_radius_m", 0.3}}}}};
  std::ofstream(ropes) << doc.dump();
  ASSERT_EQ(run((root_ / "twin").string() + " --program weld_fixture --tolerance 0.02 --ropes " + ropes.string() +
                    " --out " + out.string(), err), 0) << readFileBytes(err);
  const auto j = nlohmann::json::parse(readFileBytes(out / "report.json"));
  ASSERT_EQ(j["ropes"].size(), 1u);
  EXPECT_EQ(j["ropes"][0]["id"], 3);
  EXPECT_EQ(j["ropes"][0]["max_strain"], 0.004);
  EXPECT_EQ(j["ropes"][0]["min_bend_radius_m"], 0.3);
  EXPECT_EQ(j["ropes"][0]["bend_radius_limit_m"], 0.25);
  bool rope_on_table = false;
  for (const auto& e : j["events"]) {
    if (e["a"]["kind"] == "rope" && e["b"]["kind"] == "environment") {
      rope_on_table = true;
      EXPECT_EQ(e["kind"], "collision");  // it sinks 5 mm into the table top (z = 0.85)
      EXPECT_NEAR(double(e["min_clearance_m"]), -0.005, 1e-3);
    }
  }
  EXPECT_TRUE(rope_on_table);
  // The allowed pairs: the rope and the links of its clamps c1 (link_2) and c2 (link_3), the base
  // (fixed to the world) and the environment; the rope is checked against the other links.
  auto allowed = [&](const std::string& a, const std::string& b) {
    for (const auto& p : j["allowed_pairs"]) {
      if ((p[0] == a && p[1] == b) || (p[0] == b && p[1] == a)) return true;
    }
    return false;
  };
  EXPECT_TRUE(allowed("harness_3", "link_2"));
  EXPECT_TRUE(allowed("harness_3", "link_3"));
  EXPECT_FALSE(allowed("harness_3", "link_4"));
  EXPECT_FALSE(allowed("harness_3", "environment"));
  EXPECT_TRUE(allowed("base_link", "environment"));
  for (const char* moving : {"link_1", "link_2", "link_6", "tool"}) EXPECT_FALSE(allowed(moving, "environment")) << moving;
}

TEST_F(CheckCommand, BadInputExitsTwoWithOneLine) {
  const fs::path err = root_ / "err4.txt";
  auto one_line = [&] {
    const std::string e = readFileBytes(err);
    return std::count(e.begin(), e.end(), '\n') == 1 && e.rfind("twin: error: ", 0) == 0;
  };
  EXPECT_EQ(run((root_ / "missing").string() + " --program weld_fixture --out " + (root_ / "o").string(), err), 2);
  EXPECT_TRUE(one_line()) << readFileBytes(err);
  EXPECT_EQ(run((root_ / "twin").string() + " --program no_such_program --out " + (root_ / "o").string(), err), 2);
  EXPECT_TRUE(one_line()) << readFileBytes(err);
  EXPECT_NE(readFileBytes(err).find("weld_fixture"), std::string::npos);  // lists the known programs
  std::ofstream(root_ / "broken_ropes.json") << "{\"times_s\": [0, 1], \"ropes\": [{\"harness_id\": 0, \"nodes\": 3, \"radius_m\": [0.01]";
  EXPECT_EQ(run((root_ / "twin").string() + " --program weld_fixture --ropes " + (root_ / "broken_ropes.json").string() +
                    " --out " + (root_ / "o").string(), err), 2);
  EXPECT_TRUE(one_line()) << readFileBytes(err);
  EXPECT_NE(readFileBytes(err).find("broken_ropes.json"), std::string::npos);
  EXPECT_EQ(run((root_ / "twin").string() + " --program weld_fixture --tolerance -1 --out " + (root_ / "o").string(), err), 2);
  EXPECT_TRUE(one_line()) << readFileBytes(err);
  EXPECT_FALSE(fs::exists(root_ / "o"));
}

}  // namespace
}  // namespace twin
