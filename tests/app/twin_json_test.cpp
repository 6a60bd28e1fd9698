// twin.json: a hand-made description written and read back (every field survives the round trip),
// byte-identical writes, the contract's keys in their order, and bad files rejected naming
// twin.json and the JSON path of the bad value.
#include "twin/app/internal/twin_json.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "test_paths.h"
#include "twin/core/config_node.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

TwinDescription sample() {
  TwinDescription t;
  t.cell = "demo";
  t.cell_file = "/abs/cell.yaml";
  t.seed = 42;
  t.safety_margin_m = 0.05;
  TwinRobot r;
  r.name = "r1";
  r.source_urdf = "/abs/ht_r6.urdf";
  r.urdf = "robot_twin.urdf";
  r.T_world_base = poseFromXyzRpy({0.1234567891, -0.2, 0.3}, {0.01, -0.02, 0.3});
  r.joints = {{"joint_a1", 0.3490658503988659, true}, {"slide", 0.125, false}};
  r.unobservable_joints = {"joint_a6"};
  r.converged = true;
  t.robots.push_back(r);
  TwinClamp c;
  c.name = "c1";
  c.robot = "r1";
  c.link = "link_2";
  c.model = "ring_clamp_50";
  c.T_link_clamp = poseFromXyzRpy({-0.2, -0.23, 0.95}, {0, -M_PI / 2, 0});
  c.T_world_clamp = r.T_world_base * c.T_link_clamp;
  t.clamps.push_back(c);
  TwinHarness h;
  h.id = 3;
  h.kind = "dynamic";
  h.reconstructed = true;
  h.points = 1200;
  h.robot = "r1";
  h.parent_links = {"link_2"};
  h.clamps = {"c1"};
  h.inferred_clamps = {"c1"};  // its end there hidden from the scan
  h.frame = {"r1", "link_2", c.T_world_clamp};
  h.length_m = 1.1;
  TwinBranch b;
  for (int i = 0; i < 5; ++i) {
    b.centerline.push_back({0.1 * i, 0.012345678, 1.0});
    b.radius.push_back(0.025 + 0.0001 * i);
    b.interpolated.push_back(i == 2);
    b.arc_length_m.push_back(0.1 * i);
    b.control_points_link.push_back({0.0, 0.1 * i, -0.5});
  }
  b.knots = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
  h.branches.push_back(b);
  h.interpolated_spans_m = {{0.1, 0.3}};
  h.confidence = {0.8};
  h.ends = {{0, 0.012345678, 1}, {0.4, 0.012345678, 1}};
  h.mesh = "harness/harness_3.stl";
  h.mesh_obj = "harness/harness_3.obj";
  h.mesh_link = "harness/harness_3_link.stl";
  h.material = {0.9, 0.25};
  h.sim_to_scan = TwinSimToScan{0.3, 0.9, 0.28, 1.21, 0.85};
  t.harnesses.push_back(h);
  TwinHarness f;
  f.id = 4;
  f.kind = "static";
  f.reconstructed = false;
  f.failure = "too few points (12 < 50)";
  f.points = 12;
  f.robot = "r1";
  f.parent_links = {"link_3"};
  f.frame = {"r1", "link_3", Eigen::Isometry3d::Identity()};
  t.harnesses.push_back(f);
  t.environment = {"environment.ply", 12345};
  t.programs = {{"p1", "r1", "/abs/p1.yaml"}};
  t.timing_s = {{"fit", 1.25}, {"export", 0.5}};
  return t;
}

fs::path writeTwin(const fs::path& dir, const std::string& text) {
  std::ofstream(dir / "twin.json") << text;
  return dir;
}

TEST(TwinJson, RoundTripKeepsEveryField) {
  const fs::path dir = test::scratchDir();
  const TwinDescription t = sample();
  const TwinDescription back = readTwin(writeTwin(dir, twinJson(t)));
  EXPECT_EQ(back.folder, dir);
  EXPECT_EQ(back.cell, "demo");
  EXPECT_EQ(back.cell_file, fs::path("/abs/cell.yaml"));
  EXPECT_EQ(back.seed, 42u);
  ASSERT_EQ(back.robots.size(), 1u);
  EXPECT_TRUE(back.robots[0].T_world_base.isApprox(t.robots[0].T_world_base, 1e-15));
  ASSERT_EQ(back.robots[0].joints.size(), 2u);
  EXPECT_EQ(back.robots[0].joints[0].value, t.robots[0].joints[0].value);
  EXPECT_TRUE(back.robots[0].joints[0].angular);
  EXPECT_FALSE(back.robots[0].joints[1].angular);
  EXPECT_EQ(back.robots[0].unobservable_joints, std::vector<std::string>{"joint_a6"});
  ASSERT_EQ(back.clamps.size(), 1u);
  EXPECT_TRUE(back.clamps[0].T_world_clamp.isApprox(t.clamps[0].T_world_clamp, 1e-15));
  EXPECT_EQ(back.clamps[0].model, "ring_clamp_50");
  ASSERT_EQ(back.harnesses.size(), 2u);
  const TwinHarness& h = back.harnesses[0];
  EXPECT_EQ(h.id, 3);
  EXPECT_EQ(h.kind, "dynamic");
  EXPECT_EQ(h.clamps, std::vector<std::string>{"c1"});
  EXPECT_EQ(h.inferred_clamps, std::vector<std::string>{"c1"});
  EXPECT_TRUE(back.harnesses[1].inferred_clamps.empty());
  ASSERT_EQ(h.branches.size(), 1u);
  for (std::size_t i = 0; i < 5; ++i) {
    // 0.1 um quantum: well below the 0.01 mm the file promises.
    EXPECT_LT((h.branches[0].centerline[i] - t.harnesses[0].branches[0].centerline[i]).norm(), 1e-7);
    EXPECT_NEAR(h.branches[0].radius[i], t.harnesses[0].branches[0].radius[i], 1e-7);
    EXPECT_EQ(h.branches[0].interpolated[i], i == 2);
  }
  EXPECT_EQ(h.branches[0].knots, t.harnesses[0].branches[0].knots);
  EXPECT_EQ(h.interpolated_spans_m.size(), 1u);
  EXPECT_EQ(h.mesh_link, "harness/harness_3_link.stl");
  EXPECT_EQ(h.material.mass_per_m, 0.9);
  ASSERT_TRUE(h.sim_to_scan.has_value());
  EXPECT_EQ(h.sim_to_scan->rest_length_m, 1.21);
  EXPECT_EQ(h.sim_to_scan->compared_fraction, 0.85);
  EXPECT_FALSE(back.harnesses[1].reconstructed);
  EXPECT_EQ(back.harnesses[1].failure, "too few points (12 < 50)");
  EXPECT_TRUE(back.harnesses[1].branches.empty());
  EXPECT_TRUE(back.harnesses[1].mesh.empty());
  EXPECT_EQ(back.environment.count, 12345u);
  ASSERT_EQ(back.programs.size(), 1u);
  EXPECT_EQ(back.programs[0].file, fs::path("/abs/p1.yaml"));
  ASSERT_EQ(back.timing_s.size(), 2u);
  EXPECT_EQ(back.timing_s[0].first, "fit");
  // Written again from what was read: the same bytes.
  EXPECT_EQ(twinJson(back), twinJson(t));
}

TEST(TwinJson, ContractKeysInOrderAndDeterministicBytes) {
  const TwinDescription t = sample();
  const std::string a = twinJson(t), b = twinJson(sample());
  EXPECT_EQ(a, b);
  const auto doc = nlohmann::ordered_json::parse(a);
  std::vector<std::string> keys;
  for (const auto& [k, v] : doc.items()) keys.push_back(k);
  const std::vector<std::string> expected = {"format", "version", "cell", "cell_file", "seed", "safety_margin_m", "robots",
                                             "clamps", "harnesses", "environment", "programs", "timing_s"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(doc["format"], "harnesstwin-twin");
  const auto& r = doc["robots"][0];
  for (const char* k : {"name", "source_urdf", "urdf", "T_world_base", "base", "joints", "unobservable_joints", "converged"}) {
    EXPECT_TRUE(r.contains(k)) << k;
  }
  EXPECT_NEAR(r["joints"]["joint_a1"]["deg"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(r["T_world_base"].size(), 16u);
  const auto& h = doc["harnesses"][0];
  for (const char* k : {"id", "kind", "branched", "reconstructed", "robot", "parent_links", "clamps", "frame", "length_m",
                        "branches", "interpolated_spans_m", "confidence", "ends", "junctions", "mesh", "mesh_obj",
                        "mesh_link", "material", "sim_to_scan"}) {
    EXPECT_TRUE(h.contains(k)) << k;
  }
  EXPECT_FALSE(h.contains("failure"));
  EXPECT_TRUE(doc["harnesses"][1].contains("failure"));
  for (const char* k : {"centerline", "radius", "interpolated", "arc_length_m", "control_points_link", "knots"}) {
    EXPECT_TRUE(h["branches"][0].contains(k)) << k;
  }
  // A coordinate keeps its 0.1 um digits (0.012345678 -> 0.0123457).
  EXPECT_NEAR(h["branches"][0]["centerline"][0][1].get<double>(), 0.0123457, 1e-12);
}

// The sample with one value changed by `edit`; readTwin must reject it naming twin.json and `path`.
void expectBad(const std::function<void(nlohmann::ordered_json&)>& edit, const std::string& path_in_message) {
  const fs::path dir = test::scratchDir();
  auto doc = nlohmann::ordered_json::parse(twinJson(sample()));
  edit(doc);
  writeTwin(dir, doc.dump(1));
  try {
    readTwin(dir);
    ADD_FAILURE() << "accepted the edit for " << path_in_message;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("twin.json"), std::string::npos) << what;
    EXPECT_NE(what.find(path_in_message), std::string::npos) << what;
  }
}

TEST(TwinJson, NegativeRadiusNamesItsPath) {
  expectBad([](auto& d) { d["harnesses"][0]["branches"][0]["radius"][0] = -0.025; }, "harnesses[0].branches[0].radius[0]");
}

TEST(TwinJson, UnknownKindNamesItsPath) {
  expectBad([](auto& d) { d["harnesses"][1]["kind"] = "stationary"; }, "harnesses[1].kind");
}

TEST(TwinJson, NonRigidPoseNamesItsPath) {
  expectBad([](auto& d) { d["clamps"][0]["T_world_clamp"][0] = 2.5; }, "clamps[0].T_world_clamp");
}

TEST(TwinJson, HarnessOnAnUnknownClampNamesItsPath) {
  expectBad(
      [](auto& d) {
        d["harnesses"][0]["clamps"][0] = "c9";
        d["harnesses"][0].erase("inferred_clamps");
      },
      "harnesses[0].clamps[0]");
}

TEST(TwinJson, InferredClampNotAmongTheHarnessClampsNamesItsPath) {
  expectBad([](auto& d) { d["harnesses"][0]["inferred_clamps"][0] = "c2"; }, "harnesses[0].inferred_clamps");
}

TEST(TwinJson, MismatchedRadiusCountNamesItsPath) {
  expectBad([](auto& d) { d["harnesses"][0]["branches"][0]["radius"].erase(0); }, "harnesses[0].branches[0].radius");
}

TEST(TwinJson, NotReconstructedWithoutReasonIsRejected) {
  expectBad([](auto& d) { d["harnesses"][1].erase("failure"); }, "harnesses[1].reconstructed");
}

TEST(TwinJson, MissingMaterialNamesItsPath) {
  expectBad([](auto& d) { d["harnesses"][0]["material"].erase("bending_stiffness_Nm2"); }, "harnesses[0].material");
}

TEST(TwinJson, TruncatedFileNamesTheByte) {
  const fs::path dir = test::scratchDir();
  const std::string text = twinJson(sample());
  writeTwin(dir, text.substr(0, text.size() / 2));
  try {
    readTwin(dir / "twin.json");
    ADD_FAILURE() << "accepted a truncated file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("twin.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twin::app
