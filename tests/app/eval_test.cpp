// `twin eval` end to end on a run and a truth written by the test: a fit off by known angles and a
// known base pose, a segmentation whose confusion table is worked by hand, a cylinder harness
// modelled 10 % too thick with its mesh, and a truth harness nothing was found for. Then absent
// sections, and broken or inconsistent files (exit 2, one line naming the file and the place).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "test_paths.h"
#include "twin/app/eval_report.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"
#include "twin/core/point_io.h"

namespace twin {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kDeg = std::numbers::pi / 180.0;

void writeText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

Json poseJson(const Eigen::Isometry3d& T) {
  Json a = Json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(T.matrix()(r, c));
  }
  return a;
}

Json jointsJson(const std::vector<std::pair<std::string, double>>& deg) {
  Json j = Json::object();
  for (const auto& [name, d] : deg) j[name] = Json{{"rad", d * kDeg}, {"deg", d}};
  return j;
}

Eigen::Isometry3d truthBase() {
  return Eigen::Translation3d(1.0, 2.0, 0.0) * Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ());
}

Json stateJson() {
  Json r1 = {{"name", "r1"}, {"urdf", "robot.urdf"}, {"T_world_base", poseJson(truthBase())},
             {"base", {{"xyz", {1, 2, 0}}, {"rpy_deg", {0, 0, 30}}}},
             {"joints", jointsJson({{"a1", 10}, {"a2", 179}, {"a3", -170}, {"a4", 0}, {"a5", 30}, {"a6", 0}})},
             {"unobservable_joints", {"a6"}}};
  Json r2 = {{"name", "r2"}, {"urdf", "robot.urdf"}, {"T_world_base", poseJson(Eigen::Isometry3d::Identity())},
             {"base", {{"xyz", {0, 0, 0}}, {"rpy_deg", {0, 0, 0}}}},
             {"joints", jointsJson({{"a1", 0}})}, {"unobservable_joints", Json::array()}};
  return {{"cell", "test"}, {"seed", 1}, {"robots", {r1, r2}}};
}

// Off by a1 +5, a2 +2 (across 180), a3 -20 (across -180), a5 +10 (a full turn more); a4 is
// unobservable by the fit's word, a6 by the truth's. Base 5 mm and 2 degrees off.
Json fitJson() {
  Eigen::Isometry3d found = truthBase();
  found.translation() += Eigen::Vector3d(0.003, -0.004, 0.0);
  found.linear() = found.linear() * Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Json r1 = {{"name", "r1"}, {"T_world_base", poseJson(found)}, {"base", {{"xyz", {1, 2, 0}}, {"rpy_deg", {2, 0, 30}}}},
             {"joints", jointsJson({{"a1", 15}, {"a2", -179}, {"a3", 170}, {"a4", 50}, {"a5", 400}, {"a6", 77}})},
             {"unobservable_joints", {"a4"}},
             {"links", {{"link_1", {{"residual_rms_m", 0.001}, {"inliers", 1234}}}}},
             {"iterations", 12}, {"converged", true}, {"time_s", 1.25}};
  return {{"robots", {r1}}};
}

Json harnessJson(std::int64_t id, const char* kind, const Eigen::Vector3d& from, int samples, double radius,
                 const char* mesh) {
  Json line = Json::array(), radii = Json::array();
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d p = from + Eigen::Vector3d(0, 0, double(i) / (samples - 1));
    line.push_back({p.x(), p.y(), p.z()});
    radii.push_back(radius);
  }
  Json h = {{"id", id}, {"kind", kind}, {"branched", false}, {"parent_links", {"link_3"}}, {"clamps", {"c1"}},
            {"length_m", 1.0}, {"branches", {{{"centerline", line}, {"radius", radii}}}},
            {"ends", {{from.x(), from.y(), from.z()}, {from.x(), from.y(), from.z() + 1}}},
            {"junctions", Json::array()}};
  if (mesh) h["mesh"] = mesh;
  return h;
}

// Truth: harness 0 (dynamic, radius 20 mm, axis x = y = 0.5, z 0..1) and harness 1 far away.
Json truthHarnessJson() {
  Json h0 = harnessJson(0, "dynamic", {0.5, 0.5, 0}, 21, 0.020, "meshes/harness_0.stl");
  h0["name"] = "arm_pack";
  Json h1 = harnessJson(1, "static", {5, 5, 0}, 11, 0.015, nullptr);
  h1["name"] = "far_pack";
  return {{"harnesses", {h0, h1}}};
}

// Found: harness 7 with its axis 1 mm off and radius 22 mm, and harness 9 near no truth.
Json twinJson() {
  Json h7 = harnessJson(7, "dynamic", {0.501, 0.5, 0}, 11, 0.022, "harness/harness_7.stl");
  h7["confidence"] = {1.0};
  Json h9 = harnessJson(9, "dynamic", {-3, 0, 0}, 5, 0.02, nullptr);
  return {{"harnesses", {h7, h9}}, {"timing_s", {{"segmentation", 0.4}, {"reconstruction", 1.5}}}};
}

constexpr int kSegments = 32;
constexpr double kFoundRadius = 0.022;

// Truth points: scan 0 (4 x 50): 160 harness points on the 20 mm cylinder, facing the middle of
// the found mesh's faces, then 20 link and 20 environment points; scan 1 (2 x 10): 10 clamp and 5
// noise points, 5 empty cells.
PointCloud truthCloud() {
  PointCloud c;
  ScanGrid s0, s1;
  s0.rows = 4;
  s0.cols = 50;
  s1.rows = 2;
  s1.cols = 10;
  c.scans = {s0, s1};
  auto add = [&](int scan, int cell, const Eigen::Vector3f& p, int label, int instance) {
    const int cols = c.scans[std::size_t(scan)].cols;
    c.positions.push_back(p);
    c.scan_index.push_back(scan);
    c.row.push_back(cell / cols);
    c.col.push_back(cell % cols);
    c.label.push_back(label);
    c.instance.push_back(instance);
  };
  for (int i = 0; i < 160; ++i) {
    const double phi = (2.0 * (i % kSegments) + 1.0) * std::numbers::pi / kSegments;  // face middles
    const double z = 0.1 + 0.2 * (i / kSegments);
    const Eigen::Vector3d p(0.5 + 0.02 * std::cos(phi), 0.5 + 0.02 * std::sin(phi), z);
    add(0, (i / 40) * 50 + i % 40, p.cast<float>(), 3, 0);
  }
  for (int i = 0; i < 20; ++i) add(0, (i / 5) * 50 + 40 + i % 5, Eigen::Vector3f(2, 0, float(i)), 1, 2);
  for (int i = 0; i < 20; ++i) add(0, (i / 5) * 50 + 45 + i % 5, Eigen::Vector3f(3, 0, float(i)), 0, 0);
  for (int i = 0; i < 10; ++i) add(1, i, Eigen::Vector3f(4, 0, float(i)), 4, 0);
  for (int i = 0; i < 5; ++i) add(1, 10 + i, Eigen::Vector3f(4, 1, float(i)), 5, -1);
  c.rebuildGrids();
  return c;
}

// The segmentation: every truth point but the noise, with 10 dynamic harness points called static
// harness, 2 link points called environment, 2 clamp points called dynamic harness.
PointCloud segmentationCloud(const PointCloud& truth) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth.label[i] != 5) keep.push_back(i);
  }
  PointCloud s = truth.select(keep);
  s.instance.clear();
  int harness = 0, link = 0, clamp = 0;
  for (std::int32_t& l : s.label) {
    if (l == 3 && harness++ >= 150) l = 2;
    else if (l == 1 && link++ >= 18) l = 0;
    else if (l == 4 && clamp++ >= 8) l = 3;
  }
  return s;
}

struct Cell {
  fs::path out, truth;
};

Cell writeCell(const fs::path& root, bool fit = true, bool segmentation = true, bool twin = true) {
  Cell c{root / "out", root / "truth"};
  fs::create_directories(c.out);
  fs::create_directories(c.truth);
  writeText(c.truth / "state.json", stateJson().dump(2));
  writeText(c.truth / "harness.json", truthHarnessJson().dump(2));
  const PointCloud truth = truthCloud();
  writePointCloud(c.truth / "labels.ply", truth);
  if (fit) writeText(c.out / "fit.json", fitJson().dump(2));
  if (segmentation) writePointCloud(c.out / "segmentation.ply", segmentationCloud(truth));
  if (twin) {
    writeText(c.out / "twin.json", twinJson().dump(2));
    Mesh tube = makeCylinder(kFoundRadius, 1.0, kSegments);
    tube.transform(Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.5, 0.5)));
    fs::create_directories(c.out / "harness");
    exportMesh(tube, c.out / "harness" / "harness_7.stl");
  }
  return c;
}

struct TwinRun {
  int status = -1;
  std::string out, err;
};

TwinRun runTwin(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  std::ostringstream cmd;
  cmd << '"' << test::twinBinary().string() << "\" " << args << " > \"" << out.string() << "\" 2> \"" << err.string() << '"';
  const int raw = std::system(cmd.str().c_str());
  TwinRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = test::readFileBytes(out);
  r.err = test::readFileBytes(err);
  return r;
}

std::string evalArgs(const Cell& c) { return "eval \"" + c.out.string() + "\" --truth \"" + c.truth.string() + "\""; }

TEST(TwinEval, FullReportHasEveryFigure) {
  const fs::path dir = test::scratchDir();
  const Cell cell = writeCell(dir);
  const TwinRun run = runTwin(evalArgs(cell) + " --json \"" + (dir / "eval.json").string() + "\"", dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(test::readFileBytes(dir / "eval.json"), run.out);
  // --json-only: the same file, nothing on stdout (what `twin demo` asks); without --json, refused.
  const TwinRun quiet = runTwin(evalArgs(cell) + " --json \"" + (dir / "eval2.json").string() + "\" --json-only", dir);
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_TRUE(quiet.out.empty());
  EXPECT_EQ(test::readFileBytes(dir / "eval2.json"), run.out);
  const TwinRun refused = runTwin(evalArgs(cell) + " --json-only", dir);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--json-only"), std::string::npos) << refused.err;
  const Json doc = Json::parse(run.out);
  std::vector<std::string> keys;
  for (auto it = doc.begin(); it != doc.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"fit", "segmentation", "harnesses", "found_harnesses_unmatched", "timing_s"}));

  // Fit.
  ASSERT_EQ(doc["fit"]["robots"].size(), 1u);
  const Json& r1 = doc["fit"]["robots"][0];
  EXPECT_EQ(r1["name"], "r1");
  const Json& per = r1["joint_error_deg"]["per_joint"];
  EXPECT_EQ(per.size(), 4u);
  EXPECT_NEAR(per["a1"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(per["a2"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(per["a3"].get<double>(), -20.0, 1e-9);
  EXPECT_NEAR(per["a5"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(r1["joint_error_deg"]["median"].get<double>(), 7.5, 1e-9);
  EXPECT_NEAR(r1["joint_error_deg"]["max"].get<double>(), 20.0, 1e-9);
  // Beyond the wrapped errors: a2 -179 for 179 and a3 170 for -170 lie a turn round the other
  // way, a5 400 for 30 a turn on.
  EXPECT_EQ(r1["joint_turns_off"], Json({{"a2", -1}, {"a3", 1}, {"a5", 1}}));
  EXPECT_EQ(r1["unobservable_joints"], Json({"a4", "a6"}));
  EXPECT_NEAR(r1["base_translation_error_mm"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(r1["base_rotation_error_deg"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(doc["fit"]["robots_not_fitted"], Json({"r2"}));

  // Segmentation, worked by hand (the noise points were not segmented).
  const Json& seg = doc["segmentation"];
  EXPECT_EQ(seg["points"], 210);
  EXPECT_EQ(seg["truth_points"], 215);
  const Json& cls = seg["classes"];
  auto expectClass = [&](const char* name, int tp, int fp, int fn, double p, double r, double f1) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(cls.contains(name));
    EXPECT_EQ(cls[name]["tp"], tp);
    EXPECT_EQ(cls[name]["fp"], fp);
    EXPECT_EQ(cls[name]["fn"], fn);
    EXPECT_NEAR(cls[name]["precision"].get<double>(), p, 1e-9);  // figures have 10 digits
    EXPECT_NEAR(cls[name]["recall"].get<double>(), r, 1e-9);
    EXPECT_NEAR(cls[name]["f1"].get<double>(), f1, 1e-9);
  };
  expectClass("link", 18, 0, 2, 1.0, 0.9, 36.0 / 38.0);
  expectClass("dynamic_harness", 150, 2, 10, 150.0 / 152.0, 150.0 / 160.0, 300.0 / 312.0);
  expectClass("clamp", 8, 0, 2, 1.0, 0.8, 16.0 / 18.0);
  expectClass("environment", 20, 2, 0, 20.0 / 22.0, 1.0, 40.0 / 42.0);
  // Predicted, never true: recall undefined (null), precision and F1 zero.
  EXPECT_EQ(cls["static_harness"]["tp"], 0);
  EXPECT_EQ(cls["static_harness"]["fp"], 10);
  EXPECT_EQ(cls["static_harness"]["precision"], 0.0);
  EXPECT_TRUE(cls["static_harness"]["recall"].is_null());
  EXPECT_EQ(cls["static_harness"]["f1"], 0.0);

  // Harnesses: 0 matched to 7, 1 unmatched, 9 left over.
  ASSERT_EQ(doc["harnesses"].size(), 2u);
  const Json& h0 = doc["harnesses"][0];
  EXPECT_EQ(h0["id"], 0);
  EXPECT_EQ(h0["kind"], "dynamic");
  EXPECT_EQ(h0["branched"], false);
  EXPECT_EQ(h0["found"]["id"], 7);
  EXPECT_NEAR(h0["found"]["mean_centerline_distance_mm"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(h0["radius_error_rel"]["mean"], 0.1);  // rounded to 10 digits: exactly 0.1
  EXPECT_EQ(h0["radius_error_rel"]["min"], 0.1);
  EXPECT_EQ(h0["radius_error_rel"]["max"], 0.1);
  // Points 20 mm from the axis, facing the middle of the 32-gon faces of the 22 mm mesh.
  const double surface_mm = (kFoundRadius * std::cos(std::numbers::pi / kSegments) - 0.020) * 1000.0;
  EXPECT_NEAR(h0["surface_distance_mm"]["mean"].get<double>(), surface_mm, 1e-4);
  EXPECT_NEAR(h0["surface_distance_mm"]["rms"].get<double>(), surface_mm, 1e-4);
  EXPECT_EQ(h0["surface_distance_mm"]["points"], 160);
  EXPECT_NEAR(h0["centerline_error_over_radius"]["mean"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(h0["centerline_error_over_radius"]["max"].get<double>(), 0.05, 1e-9);
  // The scan saw five rings of it (z = 0.1, 0.3, ... 0.9): the samples there, of 21.
  EXPECT_NEAR(h0["seen_fraction"].get<double>(), 5.0 / 21.0, 1e-9);
  EXPECT_NEAR(h0["centerline_error_over_radius_seen"]["mean"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(h0["centerline_error_over_radius_seen"]["max"].get<double>(), 0.05, 1e-9);
  EXPECT_EQ(h0["ends"], Json({{"truth", 2}, {"found", 2}}));
  EXPECT_EQ(h0["junctions"], Json({{"truth", 0}, {"found", 0}}));
  const Json& h1 = doc["harnesses"][1];
  EXPECT_EQ(h1["id"], 1);
  EXPECT_TRUE(h1["found"].is_null());
  EXPECT_FALSE(h1.contains("radius_error_rel"));
  EXPECT_EQ(doc["found_harnesses_unmatched"], Json({9}));

  // Timing: the fit from fit.json, the rest from twin.json.
  EXPECT_EQ(doc["timing_s"], Json({{"fit", 1.25}, {"segmentation", 0.4}, {"reconstruction", 1.5}}));
}

TEST(TwinEval, StagesThatDidNotRunAreAbsent) {
  const fs::path dir = test::scratchDir();
  {
    const Cell c = writeCell(dir / "fit_only", true, false, false);
    const TwinRun run = runTwin(evalArgs(c), dir);
    ASSERT_EQ(run.status, 0) << run.err;
    const Json doc = Json::parse(run.out);
    EXPECT_TRUE(doc.contains("fit"));
    EXPECT_FALSE(doc.contains("segmentation"));
    EXPECT_FALSE(doc.contains("harnesses"));
    EXPECT_EQ(doc["timing_s"], Json({{"fit", 1.25}}));
  }
  {
    const Cell c = writeCell(dir / "segmentation_only", false, true, false);
    const Json doc = Json::parse(runTwin(evalArgs(c), dir).out);
    EXPECT_FALSE(doc.contains("fit"));
    EXPECT_TRUE(doc.contains("segmentation"));
    EXPECT_FALSE(doc.contains("timing_s"));
  }
  {
    const Cell c = writeCell(dir / "nothing", false, false, false);
    const TwinRun run = runTwin(evalArgs(c), dir);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out, "{}\n");
  }
  {
    // twin.json without harnesses (reconstruction did not run): timing only.
    const Cell c = writeCell(dir / "no_harnesses", false, false, false);
    writeText(c.out / "twin.json", R"({"timing_s": {"segmentation": 0.5}})");
    const Json doc = Json::parse(runTwin(evalArgs(c), dir).out);
    EXPECT_FALSE(doc.contains("harnesses"));
    EXPECT_EQ(doc["timing_s"], Json({{"segmentation", 0.5}}));
  }
}

// The error a call of evaluateOutputs throws, for its parts.
InputError evalError(const Cell& c) {
  try {
    app::evaluateOutputs(c.out, c.truth);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "", "", "");
}

TEST(TwinEval, BrokenFitJsonExitsTwoWithOneLine) {
  const fs::path dir = test::scratchDir();
  const Cell c = writeCell(dir, true, false, false);
  const std::string text = fitJson().dump(2);
  writeText(c.out / "fit.json", text.substr(0, text.size() / 2));  // truncated
  const TwinRun run = runTwin(evalArgs(c), dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.out, "");
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;  // one line
  EXPECT_NE(run.err.find("fit.json"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("line "), std::string::npos) << run.err;
  const InputError e = evalError(c);
  EXPECT_EQ(fs::path(e.file()).filename(), "fit.json");
  // The end of the input: the last line of the truncated text.
  const std::string kept = text.substr(0, text.size() / 2);
  const long lines = 1 + long(std::count(kept.begin(), kept.end(), '\n'));
  EXPECT_EQ(e.where(), "line " + std::to_string(lines) + ", byte " + std::to_string(kept.size())) << e.what();
}

TEST(TwinEval, InconsistentFilesNameTheJsonPath) {
  const fs::path dir = test::scratchDir();
  const Cell c = writeCell(dir, true, false, false);
  Json fit = fitJson();
  fit["robots"][0]["joints"]["a3"].erase("rad");
  writeText(c.out / "fit.json", fit.dump());
  InputError e = evalError(c);
  EXPECT_EQ(e.where(), "robots[0].joints.a3") << e.what();

  fit = fitJson();
  fit["robots"][0]["joints"]["a2"]["rad"] = "fast";
  writeText(c.out / "fit.json", fit.dump());
  e = evalError(c);
  EXPECT_EQ(e.where(), "robots[0].joints.a2.rad") << e.what();

  fit = fitJson();
  fit["robots"][0]["name"] = "r9";  // a robot the truth lacks
  writeText(c.out / "fit.json", fit.dump());
  e = evalError(c);
  EXPECT_EQ(e.where(), "robots[0].name") << e.what();
  EXPECT_NE(std::string(e.what()).find("r9"), std::string::npos);

  fit = fitJson();
  fit["robots"][0]["joints"]["a7"] = {{"rad", 0.0}};  // a joint the truth lacks
  writeText(c.out / "fit.json", fit.dump());
  EXPECT_EQ(evalError(c).where(), "robots[0].joints.a7");

  fit = fitJson();
  fit["robots"][0]["joints"].erase("a1");  // an observable joint not fitted
  writeText(c.out / "fit.json", fit.dump());
  e = evalError(c);
  EXPECT_EQ(e.where(), "robots[0].joints");
  EXPECT_EQ(e.field(), "a1");

  fit = fitJson();
  fit["robots"][0].erase("T_world_base");
  writeText(c.out / "fit.json", fit.dump());
  e = evalError(c);
  EXPECT_EQ(e.where(), "robots[0]");
  EXPECT_EQ(e.field(), "T_world_base");

  fit = fitJson();
  fit["robots"][0]["T_world_base"][0] = 2.0;  // not a rotation
  writeText(c.out / "fit.json", fit.dump());
  EXPECT_EQ(evalError(c).where(), "robots[0].T_world_base");

  // A fit without its truth.
  writeText(c.out / "fit.json", fitJson().dump());
  fs::remove(c.truth / "state.json");
  e = evalError(c);
  EXPECT_EQ(fs::path(e.file()).filename(), "state.json");
}

TEST(TwinEval, SegmentationPointWithoutTruthCell) {
  const fs::path dir = test::scratchDir();
  const Cell c = writeCell(dir, false, false, false);
  PointCloud seg = segmentationCloud(truthCloud());
  // Point 3 moves to a cell of scan 1 that the truth leaves empty (row 1, col 9).
  seg.scan_index[3] = 1;
  seg.row[3] = 1;
  seg.col[3] = 9;
  seg.rebuildGrids();
  writePointCloud(c.out / "segmentation.ply", seg);
  const InputError e = evalError(c);
  EXPECT_EQ(fs::path(e.file()).filename(), "segmentation.ply");
  EXPECT_EQ(e.where(), "point 3");
  const TwinRun run = runTwin(evalArgs(c), dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("point 3"), std::string::npos) << run.err;
}

TEST(TwinEval, HarnessFileErrors) {
  const fs::path dir = test::scratchDir();
  const Cell c = writeCell(dir, false, false, true);
  Json twin = twinJson();
  twin["harnesses"][1]["branches"][0]["radius"].erase(0);  // one radius short
  writeText(c.out / "twin.json", twin.dump());
  EXPECT_EQ(evalError(c).where(), "harnesses[1].branches[0].radius");

  twin = twinJson();
  twin["harnesses"][0]["mesh"] = "harness/missing.stl";
  writeText(c.out / "twin.json", twin.dump());
  EXPECT_EQ(evalError(c).where(), "harnesses[0].mesh");

  twin = twinJson();
  twin["harnesses"][1]["id"] = 7;
  writeText(c.out / "twin.json", twin.dump());
  EXPECT_EQ(evalError(c).where(), "harnesses[1].id");

  twin = twinJson();
  twin["harnesses"][0]["kind"] = "floppy";
  writeText(c.out / "twin.json", twin.dump());
  EXPECT_EQ(evalError(c).where(), "harnesses[0].kind");
}

TEST(TwinEval, MissingFoldersAndJsonOverInput) {
  const fs::path dir = test::scratchDir();
  const Cell c = writeCell(dir, true, false, false);
  EXPECT_EQ(runTwin("eval \"" + (dir / "nope").string() + "\" --truth \"" + c.truth.string() + "\"", dir).status, 2);
  EXPECT_EQ(runTwin("eval \"" + c.out.string() + "\" --truth \"" + (dir / "nope").string() + "\"", dir).status, 2);
  const std::string before = test::readFileBytes(c.out / "fit.json");
  const TwinRun run = runTwin(evalArgs(c) + " --json \"" + (c.out / "fit.json").string() + "\"", dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(test::readFileBytes(c.out / "fit.json"), before);
}

}  // namespace
}  // namespace twin
