// `twin build` end to end on a small cell from `twin synth` (the demo robot with its three dress
// packs, coarse stations): every file of the twin folder, twin.json read back, the twin URDF
// loaded with urdfdom and passed by check_urdf, and the elbow loop compared with the truth. A
// cell whose segments are all too small for the method still gives a whole twin, each harness
// reported not reconstructed with the reason. Bad input (a harness or reconstruction parameter, a
// URDF with a missing mesh, an output folder holding the inputs): exit 2, one line, no folder.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "small_demo_cell.h"
#include "test_paths.h"
#include "twin/app/internal/twin_json.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {
namespace fs = std::filesystem;

struct TwinRun {
  int status = -1;
  std::string out, err;
};

TwinRun runTwin(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = test::twinBinary().string() + " " + args + " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, test::readFileBytes(out), test::readFileBytes(err)};
}

// The small demo cell (small_demo_cell.h) through `twin synth`.
fs::path smallCell(const fs::path& dir) {
  const std::string yaml = test::smallDemoCellYaml();
  fs::create_directories(dir / "src");
  std::ofstream(dir / "src/cell.yaml") << yaml;
  const TwinRun r = runTwin("--quiet synth " + (dir / "src/cell.yaml").string() + " --out " + (dir / "synth").string(), dir);
  EXPECT_EQ(r.status, 0) << r.err;
  return dir / "synth";
}

fs::path variant(const fs::path& synth, const std::string& from, const std::string& to) {
  const fs::path cell = synth / "variant_cell.yaml";
  std::ofstream(cell) << test::replaceOnceInCell(test::readFileBytes(synth / "cell.yaml"), from, to);
  return cell;
}

int checkUrdf(const fs::path& urdf, const fs::path& dir) {
  const int rc = std::system(("/usr/bin/check_urdf " + urdf.string() + " > " + (dir / "check.txt").string() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(BuildCommand, SmallDemoCellGivesACompleteTwin) {
  const fs::path dir = test::scratchDir();
  const fs::path synth = smallCell(dir);
  const fs::path out = dir / "twin";
  const TwinRun r = runTwin("build " + (synth / "cell.yaml").string() + " --out " + out.string(), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // Progress per stage on stderr, the summary on stdout.
  for (const char* stage : {"[1/5] fit", "[2/5] segmentation", "[3/5] reconstruction", "[4/5] export", "[5/5] rope calibration"}) {
    EXPECT_NE(r.err.find(stage), std::string::npos) << r.err;
  }
  EXPECT_TRUE(std::regex_search(r.out, std::regex("1 robots \\(6 joints\\).*harness segments.*reconstructed"))) << r.out;
  for (const char* f : {"fit.json", "candidates.ply", "segmentation.ply", "segments.json", "twin.json", "robot_twin.urdf",
                        "environment.ply", "scene.glb"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  const app::TwinDescription t = app::readTwin(out);
  ASSERT_EQ(t.robots.size(), 1u);
  EXPECT_TRUE(t.robots[0].converged);
  EXPECT_EQ(t.clamps.size(), 5u);
  EXPECT_GT(t.environment.count, 1000u);
  std::size_t dynamic = 0, statics = 0, reconstructed = 0;
  for (const app::TwinHarness& h : t.harnesses) {
    (h.kind == "dynamic" ? dynamic : statics) += 1;
    if (!h.reconstructed) {
      EXPECT_FALSE(h.failure.empty());
      continue;
    }
    ++reconstructed;
    ASSERT_FALSE(h.branches.empty());
    for (const std::string& m : {h.mesh, h.mesh_obj, h.mesh_link}) EXPECT_TRUE(fs::is_regular_file(out / m)) << m;
  }
  EXPECT_GE(dynamic, 2u);
  EXPECT_GE(statics, 1u);
  EXPECT_GE(reconstructed, 3u);
  // The twin URDF: urdfdom loads it with its root at the world, ROS's checker accepts it, and each
  // reconstructed static piece hangs from its link.
  const RobotModel twin = loadRobotModel(out / "robot_twin.urdf");
  EXPECT_EQ(twin.links[std::size_t(twin.root_link)].name, "world");
  for (const app::TwinHarness& h : t.harnesses) {
    if (h.kind == "static" && h.reconstructed) EXPECT_GE(twin.linkIndex("harness_" + std::to_string(h.id)), 0) << h.id;
  }
  EXPECT_EQ(checkUrdf(out / "robot_twin.urdf", dir), 0) << test::readFileBytes(dir / "check.txt");
  // The elbow loop (clamps c1 -> c2) against the virtual scanner's truth: every reconstructed
  // centerline sample within one truth radius of the truth centerline (brute force over the
  // truth's segments), the mean within a quarter radius, and the radius within +-10 %.
  const auto truth = nlohmann::json::parse(test::readFileBytes(synth / "truth/harness.json"));
  const nlohmann::json* loop = nullptr;
  for (const auto& h : truth["harnesses"]) {
    if (h["name"] == "elbow_loop") loop = &h;
  }
  ASSERT_NE(loop, nullptr);
  std::vector<Eigen::Vector3d> line;
  for (const auto& p : (*loop)["branches"][0]["centerline"]) line.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  const double r_true = (*loop)["branches"][0]["radius"][0].get<double>();
  const app::TwinHarness* found = nullptr;
  for (const app::TwinHarness& h : t.harnesses) {
    const bool c1 = std::count(h.clamps.begin(), h.clamps.end(), "c1") > 0;
    const bool c2 = std::count(h.clamps.begin(), h.clamps.end(), "c2") > 0;
    if (c1 && c2 && h.reconstructed) found = &h;
  }
  ASSERT_NE(found, nullptr);
  ASSERT_EQ(found->branches.size(), 1u);
  double sum = 0.0, worst = 0.0, radius = 0.0;
  const app::TwinBranch& b = found->branches[0];
  for (std::size_t i = 0; i < b.centerline.size(); ++i) {
    double d = INFINITY;
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
      const Eigen::Vector3d ab = line[k + 1] - line[k];
      const double u = std::clamp((b.centerline[i] - line[k]).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
      d = std::min(d, (b.centerline[i] - (line[k] + u * ab)).norm());
    }
    sum += d;
    worst = std::max(worst, d);
    radius += b.radius[i];
  }
  const double n = double(b.centerline.size());
  EXPECT_LE(sum / n, 0.25 * r_true);
  EXPECT_LE(worst, r_true);
  EXPECT_NEAR(radius / n, r_true, 0.1 * r_true);
}

TEST(BuildCommand, SegmentsTooSmallForTheMethodAreReportedAndTheTwinIsStillWritten) {
  const fs::path dir = test::scratchDir();
  const fs::path synth = smallCell(dir);
  const fs::path cell = variant(synth, "robots:\n", "stages:\n  reconstruction: {min_points: 100000000}\nrobots:\n");
  const fs::path out = dir / "twin";
  const TwinRun r = runTwin("build " + cell.string() + " --out " + out.string(), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const app::TwinDescription t = app::readTwin(out);
  ASSERT_FALSE(t.harnesses.empty());
  // Dynamic harnesses are not reconstructed; a static piece may fall back to its convex hull
  // (reconstructed, no centerline, a mesh); every one says why.
  std::size_t dynamic = 0;
  for (const app::TwinHarness& h : t.harnesses) {
    EXPECT_FALSE(h.failure.empty()) << h.id;
    EXPECT_TRUE(h.branches.empty()) << h.id;
    if (h.kind == "dynamic") {
      ++dynamic;
      EXPECT_FALSE(h.reconstructed) << h.id;
      EXPECT_TRUE(h.mesh.empty()) << h.id;
    } else if (h.reconstructed) {
      EXPECT_TRUE(fs::is_regular_file(out / h.mesh_link)) << h.id;
    }
  }
  EXPECT_GE(dynamic, 2u);
  EXPECT_NE(r.out.find("not reconstructed"), std::string::npos) << r.out;
  for (const char* f : {"twin.json", "robot_twin.urdf", "environment.ply", "scene.glb"}) EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  EXPECT_EQ(checkUrdf(out / "robot_twin.urdf", dir), 0) << test::readFileBytes(dir / "check.txt");
}

// A cell that needs no scan: parameters are checked before anything is read.
fs::path paramCell(const fs::path& dir, const std::string& stages) {
  const fs::path cell = dir / "param_cell.yaml";
  std::ofstream(cell) << "cell: params\nscans: [missing.ply]\nrobots:\n  - name: r1\n    urdf: "
                      << (test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string() << "\nstages:\n" << stages;
  return cell;
}

void expectBadInput(const TwinRun& r, const std::string& pattern, const fs::path& out) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(pattern))) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(out.parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".twin.partial"), std::string::npos) << e.path();
  }
}

TEST(BuildCommand, NegativeHarnessMassIsBadInputAtItsLine) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = paramCell(dir, "  harness: {mass_per_m: -0.5}\n");
  const TwinRun r = runTwin("--quiet build " + cell.string() + " --out " + (dir / "twin").string(), dir);
  expectBadInput(r, "param_cell\\.yaml.*line 7.*stages\\.harness\\.mass_per_m.*-0\\.5", dir / "twin");
}

TEST(BuildCommand, UnknownReconstructionParameterIsBadInputAtItsLine) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = paramCell(dir, "  reconstruction:\n    obb_min_point: 64\n");
  const TwinRun r = runTwin("--quiet build " + cell.string() + " --out " + (dir / "twin").string(), dir);
  expectBadInput(r, "param_cell\\.yaml.*line 8.*obb_min_point", dir / "twin");
}

TEST(BuildCommand, GrowthAngleOutOfRangeIsBadInputAtItsLine) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = paramCell(dir, "  reconstruction: {growth_angle_deg: 270}\n");
  const TwinRun r = runTwin("--quiet build " + cell.string() + " --out " + (dir / "twin").string(), dir);
  expectBadInput(r, "param_cell\\.yaml.*line 7.*growth_angle_deg.*270", dir / "twin");
}

TEST(BuildCommand, UrdfWithAMissingMeshIsBadInput) {
  const fs::path dir = test::scratchDir();
  const fs::path robot = dir / "robot";
  const fs::path src = test::sourceDir() / "assets/robots/ht_r6";
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    const fs::path rel = fs::relative(e.path(), src);
    if (e.is_directory()) fs::create_directories(robot / rel);
    else if (rel.filename() != "link_3.stl") fs::copy_file(e.path(), robot / rel);
  }
  const fs::path cell = dir / "broken.yaml";
  std::ofstream(cell) << "cell: broken\nscans: [missing.ply]\nrobots:\n  - name: r1\n    urdf: " << (robot / "ht_r6.urdf").string() << "\n";
  const TwinRun r = runTwin("--quiet build " + cell.string() + " --out " + (dir / "twin").string(), dir);
  expectBadInput(r, "broken\\.yaml.*line [0-9]+.*robots\\.r1\\.urdf.*link_3", dir / "twin");
}

TEST(BuildCommand, OutputFolderHoldingTheCellIsRefused) {
  const fs::path dir = test::scratchDir();
  const fs::path cell = paramCell(dir, "  harness: {mass_per_m: 0.5}\n");
  const TwinRun r = runTwin("--quiet build " + cell.string() + " --out " + dir.string(), dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("--out.*holds none of the inputs"))) << r.err;
  EXPECT_TRUE(fs::is_regular_file(cell));
}

}  // namespace
}  // namespace twin
